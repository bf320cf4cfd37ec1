//! The terminal planner (DESIGN §9), on ratatui + crossterm.
//!
//! - [`app`]: the state and `App::update(Action)`, the only place it changes.
//! - [`action`]: every user intent as an [`action::Action`].
//! - [`keymap`]: keys → actions per context, overridable from
//!   `<config>/keymap.toml`; the footer and help are generated from it.
//! - [`worker`]: one solver thread, latest request wins.
//! - [`view`]: drawing from `&App` only, one file per pane.
//! - [`forms`]: the event, vehicle, trip, places and stations forms.
//! - [`replay`]: the same app driven headless by a script (tests use it).
//! - [`dirs`]: config and data folders, recent files, sample trips.
//! - [`recovery`]: the recovery files of unsaved edits.
//!
//! [`run`] owns the real terminal: raw mode, the alternate screen and mouse
//! capture are undone on every way out — normal quit, an error, a panic
//! (the panic hook restores first, then chains the previous hook), and
//! SIGTERM, SIGHUP, SIGINT or SIGQUIT (the loop sees the signal within a
//! tick, writes unsaved edits to the recovery file, restores the terminal
//! and exits with 128 + the signal's number; a second signal exits at once).
//! A terminal that hangs up without a SIGHUP reaching the planner (a
//! shell between them took it, as under tmux) counts as SIGHUP.
//! A panic on the solver thread is caught there and shown; the hook leaves
//! the terminal alone for it.

pub mod action;
pub mod app;
pub mod dirs;
pub mod forms;
pub mod keymap;
pub mod recovery;
pub mod replay;
pub mod sliders;
pub mod view;
pub mod worker;

#[cfg(test)]
mod testutil;

use std::io::{Stdout, Write as _, stdout};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use anyhow::Context as _;
use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;
use ratatui::crossterm::cursor::Show;
use ratatui::crossterm::event::{
    self, DisableMouseCapture, EnableMouseCapture, Event, KeyEventKind, MouseButton, MouseEventKind,
};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{
    EnterAlternateScreen, LeaveAlternateScreen, disable_raw_mode, enable_raw_mode,
};

use action::Action;
use app::{App, Options, Overlay};
use dirs::Dirs;
use keymap::Keymap;

/// How long the loop waits for input while the solver runs (the live readout's refresh).
const TICK_BUSY: Duration = Duration::from_millis(50);
/// ... and while it does not.
const TICK_IDLE: Duration = Duration::from_millis(250);

/// The signals that end the planner cleanly.
const SIGNALS: [i32; 4] = [
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGHUP,
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGQUIT,
];

/// Opens the planner on `trip` (a file that does not exist yet becomes a new
/// trip saved there); with no trip, the last trip opened, or a new one.
/// `config_dir` overrides the config and data folders (else
/// `$EVPLAN_CONFIG_DIR`, else the platform's).
///
/// On SIGTERM, SIGHUP, SIGINT or SIGQUIT it restores the terminal, says on
/// standard error where unsaved edits were kept, and exits the process with
/// 128 + the signal's number.
pub fn run(trip: Option<PathBuf>, config_dir: Option<PathBuf>) -> anyhow::Result<()> {
    let dirs = Dirs::resolve(config_dir);
    let (keymap, problems) = load_keymap(dirs.as_ref());
    let opts = Options {
        mask_timings: false,
        seed: 1,
        iterations: None,
        today: chrono::Local::now().date_naive(),
        base_dir: None,
        tz: local_zone(),
    };
    let signal = Signals::register().context("cannot install the signal handlers")?;
    let mut app = App::new(opts, keymap, dirs);
    start(&mut app, trip, problems);
    let result = with_terminal(|terminal| event_loop(terminal, &mut app, &signal.got));
    let got = signal.got.load(Ordering::SeqCst);
    signal.unregister();
    if got != 0 {
        let kept = app.terminate();
        drop(app);
        let name = signal_name(got);
        // Standard error may be the terminal that hung up: not a panic.
        let mut err = std::io::stderr();
        let _ = match kept {
            Some(f) => writeln!(
                err,
                "evplan: stopped by {name}; the unsaved edits are in {} (offered when you open the trip again)",
                f.display()
            ),
            None => writeln!(
                err,
                "evplan: stopped by {name}; there were no unsaved edits"
            ),
        };
        std::process::exit(128 + got as i32);
    }
    result
}

/// The zone calendar imports convert to: `TZ` when it names an IANA zone, else Europe/Berlin.
fn local_zone() -> chrono_tz::Tz {
    std::env::var("TZ")
        .ok()
        .and_then(|v| crate::interop::tz::from_env_value(&v))
        .unwrap_or(crate::interop::tz::DEFAULT_TZ)
}

/// The signal handlers of [`run`]: the first signal sets `got` to its
/// number; a second one, while the first is being handled, exits at once.
struct Signals {
    got: Arc<AtomicUsize>,
    ids: Vec<signal_hook::SigId>,
}

impl Signals {
    fn register() -> std::io::Result<Signals> {
        let got = Arc::new(AtomicUsize::new(0));
        let seen = Arc::new(AtomicBool::new(false));
        let mut ids = Vec::new();
        for sig in SIGNALS {
            // In order: exit when one was seen before, then mark this one seen.
            ids.push(signal_hook::flag::register_conditional_shutdown(
                sig,
                128 + sig,
                Arc::clone(&seen),
            )?);
            ids.push(signal_hook::flag::register(sig, Arc::clone(&seen))?);
            ids.push(signal_hook::flag::register_usize(
                sig,
                Arc::clone(&got),
                sig as usize,
            )?);
        }
        Ok(Signals { got, ids })
    }

    fn unregister(self) {
        for id in self.ids {
            signal_hook::low_level::unregister(id);
        }
    }
}

/// Waits up to `tick` for input on the terminal; `false` when it has hung
/// up (its window or multiplexer session closed). The planner then gets
/// no SIGHUP when a process between them took it (the shell tmux runs a
/// command in: the kernel signals only a terminal's session leader), and
/// a hung-up terminal reads as ended, which crossterm's reader (0.29)
/// reads again for ever: waiting in `event::poll` the loop ran on at a
/// full core. So the loop waits here and asks crossterm only for what is
/// there (keys, and a resize within a tick).
#[cfg(unix)]
fn wait_for_input(tick: Duration) -> std::io::Result<bool> {
    use rustix::event::{PollFd, PollFlags, Timespec, poll};
    use rustix::fs::{FileType, fstat};
    let stdin = std::io::stdin();
    // Crossterm reads /dev/tty when standard input is not a terminal.
    let terminal = fstat(&stdin)
        .is_ok_and(|st| FileType::from_raw_mode(st.st_mode) == FileType::CharacterDevice);
    if !terminal {
        return event::poll(tick).map(|_| true);
    }
    let mut fds = [PollFd::new(&stdin, PollFlags::IN)];
    let wait = Timespec {
        tv_sec: tick.as_secs() as i64,
        tv_nsec: i64::from(tick.subsec_nanos()),
    };
    // An interrupted wait (a resize's signal) is a wait that ended.
    let _ = poll(&mut fds, Some(&wait));
    Ok(!fds[0].revents().contains(PollFlags::HUP))
}

#[cfg(not(unix))]
fn wait_for_input(tick: Duration) -> std::io::Result<bool> {
    event::poll(tick).map(|_| true)
}

/// `SIGTERM` for 15, and so on.
fn signal_name(sig: usize) -> String {
    signal_hook::low_level::signal_name(sig as i32)
        .map_or_else(|| format!("signal {sig}"), str::to_string)
}

/// Runs `f` on the real terminal (raw mode, alternate screen, mouse) and
/// restores it afterwards — when `f` returns, fails, or panics.
pub fn with_terminal<T>(
    f: impl FnOnce(&mut Terminal<CrosstermBackend<Stdout>>) -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    let mut terminal = init_terminal().context("cannot set up the terminal")?;
    let result = f(&mut terminal);
    // On a terminal that hung up the cursor cannot be shown, and ratatui's
    // drop would report that on standard error, the same terminal: a
    // panic. Then the terminal is left as it is (the process is ending).
    if terminal.show_cursor().is_ok() {
        drop(terminal);
    } else {
        std::mem::forget(terminal);
    }
    restore_terminal();
    result
}

/// The default keymap with the user's `keymap.toml` applied, and its problems.
pub fn load_keymap(dirs: Option<&Dirs>) -> (Keymap, Vec<String>) {
    let Some(path) = dirs.map(Dirs::keymap_file) else {
        return (Keymap::default(), Vec::new());
    };
    match std::fs::read_to_string(&path) {
        Ok(text) => Keymap::with_overrides(&text),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (Keymap::default(), Vec::new()),
        Err(e) => (
            Keymap::default(),
            vec![format!("cannot read {}: {e}", path.display())],
        ),
    }
}

/// Opens the first trip: the one asked for, else the last one, else a new one.
fn start(app: &mut App, trip: Option<PathBuf>, keymap_problems: Vec<String>) {
    match trip {
        Some(p) if !p.exists() => app.new_trip_at(&p),
        Some(p) => {
            app.open(&p);
        }
        None => match app.recent.iter().find(|p| p.exists()).cloned() {
            Some(last) => {
                app.open(&last);
            }
            None => app.check_recovery(),
        },
    }
    if !keymap_problems.is_empty() {
        app.show(Overlay::message("Problems in keymap.toml", keymap_problems));
    }
}

/// Raw mode, the alternate screen and mouse capture, with a panic hook that undoes them.
fn init_terminal() -> std::io::Result<Terminal<CrosstermBackend<Stdout>>> {
    install_panic_hook();
    let set_up = || -> std::io::Result<Terminal<CrosstermBackend<Stdout>>> {
        enable_raw_mode()?;
        execute!(stdout(), EnterAlternateScreen, EnableMouseCapture)?;
        Terminal::new(CrosstermBackend::new(stdout()))
    };
    set_up().inspect_err(|_| restore_terminal())
}

/// Undoes [`init_terminal`]; never panics, ignores what cannot be undone.
pub fn restore_terminal() {
    let _ = execute!(stdout(), DisableMouseCapture);
    let _ = disable_raw_mode();
    let _ = execute!(stdout(), LeaveAlternateScreen, Show);
}

/// Restores the terminal before the previous hook reports a panic — unless
/// the panic is on the solver thread, which catches it and keeps the UI going.
fn install_panic_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if std::thread::current().name() == Some(worker::THREAD_NAME) {
            return;
        }
        restore_terminal();
        previous(info);
    }));
}

/// The action of a terminal event, if any.
pub fn action_of(app: &App, ev: &Event) -> Option<Action> {
    match ev {
        Event::Key(k) if k.kind != KeyEventKind::Release => app.keymap.action(&app.contexts(), k),
        Event::Mouse(m) => match m.kind {
            MouseEventKind::Down(MouseButton::Left) => Some(Action::Click {
                x: m.column,
                y: m.row,
            }),
            MouseEventKind::ScrollUp => Some(Action::ScrollUp {
                x: m.column,
                y: m.row,
            }),
            MouseEventKind::ScrollDown => Some(Action::ScrollDown {
                x: m.column,
                y: m.row,
            }),
            _ => None,
        },
        Event::Resize(w, h) => Some(Action::Resize(*w, *h)),
        _ => None,
    }
}

/// Draw, wait for input or the tick, apply input, apply worker messages;
/// until quit or a signal (`signal` nonzero).
fn event_loop(
    terminal: &mut Terminal<CrosstermBackend<Stdout>>,
    app: &mut App,
    signal: &AtomicUsize,
) -> anyhow::Result<()> {
    let size = terminal.size()?;
    app.update(Action::Resize(size.width, size.height));
    while !app.ui.quit && signal.load(Ordering::SeqCst) == 0 {
        terminal.draw(|f| view::draw(f, app))?;
        let tick = if app.busy() { TICK_BUSY } else { TICK_IDLE };
        if !wait_for_input(tick)? {
            let _ = signal.compare_exchange(
                0,
                signal_hook::consts::SIGHUP as usize,
                Ordering::SeqCst,
                Ordering::SeqCst,
            );
            break;
        }
        if event::poll(Duration::ZERO)? {
            loop {
                let ev = event::read()?;
                if let Some(a) = action_of(app, &ev) {
                    app.update(a);
                }
                if app.ui.quit || !event::poll(Duration::ZERO)? {
                    break;
                }
            }
        }
        while let Some(u) = app.worker().and_then(worker::Worker::try_recv) {
            app.update(Action::Worker(Box::new(u)));
        }
        if app.busy() || app.recovery_busy() {
            app.update(Action::Tick);
        }
    }
    Ok(())
}

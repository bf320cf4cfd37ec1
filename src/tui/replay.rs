//! Headless replay (STYLE habit 5): the same [`App`] driven by a script (see
//! [`script`] and docs/tui.md) on ratatui's in-memory `TestBackend`, its
//! screens written as text. Deterministic: keys go through the same keymap
//! as in the terminal, the solver runs with a fixed seed and an iteration
//! limit, and its messages are applied only at `wait` steps (no sleeps);
//! timings are hidden and the output and working folders show as `<out>`
//! and `<cwd>`.
//!
//! The app keeps its files (recent list, keymap) in `<out>/config` unless
//! `EVPLAN_CONFIG_DIR` is set, and relative paths typed in its file dialogs
//! resolve inside `<out>`.

pub mod script;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context as _, anyhow, bail};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{Event, KeyModifiers, MouseButton, MouseEvent, MouseEventKind};

use super::action::Action;
use super::app::{App, Options};
use super::dirs::{CONFIG_ENV, Dirs};
use super::keymap::Chord;
use super::{action_of, load_keymap, view};
use crate::solve::registry;
use script::Step;

/// How long a `wait` step waits for the solver at most.
pub const WAIT_LIMIT: Duration = Duration::from_secs(120);

/// What a replay did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReplayOutcome {
    /// Steps run.
    pub steps: usize,
    /// Screens written, in order (the last one is `last.txt`).
    pub snapshots: Vec<PathBuf>,
    /// Failed `expect` steps and other problems, with their lines.
    pub failures: Vec<String>,
    /// True when the app quit.
    pub quit: bool,
}

impl ReplayOutcome {
    /// True when every expectation held.
    pub fn ok(&self) -> bool {
        self.failures.is_empty()
    }
}

/// The screen as text: one line per row, trailing spaces cut.
pub fn screen_text(buf: &Buffer) -> String {
    let area = buf.area;
    let mut out = String::new();
    for y in area.y..area.y + area.height {
        let mut line = String::new();
        for x in area.x..area.x + area.width {
            line.push_str(buf[(x, y)].symbol());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Runs `script` on a `size` screen (the script's `size` wins), starting from
/// `trip` when given, writing screens into `out`. An unreadable script, trip
/// or folder is an error; failed expectations are in the outcome.
pub fn run_script(
    script: &Path,
    trip: Option<&Path>,
    size: (u16, u16),
    out: &Path,
) -> anyhow::Result<ReplayOutcome> {
    let text = std::fs::read_to_string(script)
        .with_context(|| format!("cannot read {}", script.display()))?;
    let parsed = script::parse(&text).map_err(|e| anyhow!("{}: {e}", script.display()))?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let out = std::path::absolute(out).unwrap_or_else(|_| out.to_path_buf());
    let set = &parsed.settings;
    let dirs = match std::env::var_os(CONFIG_ENV).filter(|v| !v.is_empty()) {
        Some(d) => Dirs::single(PathBuf::from(d)),
        None => Dirs::single(out.join("config")),
    };
    let (keymap, problems) = load_keymap(Some(&dirs));
    if !problems.is_empty() {
        bail!("{}", problems.join("\n"));
    }
    let opts = Options {
        mask_timings: true,
        seed: set.seed,
        iterations: Some(set.iterations),
        today: set.date,
        base_dir: Some(out.clone()),
        tz: set.tz,
    };
    let mut app = App::new(opts, keymap, Some(dirs));
    if let Some(name) = &set.solver {
        let Some(i) = registry::position(name) else {
            bail!(
                "{}: unknown solver `{name}` (known: {})",
                script.display(),
                registry::names().join(", ")
            );
        };
        app.ui.solver.choice = i;
    }
    app.ui.solver.early_stop = set.early_stop;
    if let Some(t) = trip
        && !app.open(t)
    {
        let why = match &app.ui.overlay {
            Some(super::app::Overlay::Message { lines, .. }) => lines.join("\n"),
            _ => String::new(),
        };
        bail!("cannot open {}: {why}", t.display());
    }
    let (w, h) = set.size.unwrap_or(size);
    let mut term = Terminal::new(TestBackend::new(w, h)).context("cannot make the test screen")?;
    app.update(Action::Resize(w, h));
    let mut run = Replay {
        app,
        out,
        outcome: ReplayOutcome::default(),
    };
    let total = parsed.steps.len();
    for (k, (line, step)) in parsed.steps.into_iter().enumerate() {
        if run.app.ui.quit {
            run.outcome.failures.push(format!(
                "line {line}: the app had quit; {} step(s) skipped",
                total - k
            ));
            break;
        }
        run.step(&mut term, line, step)?;
        run.outcome.steps += 1;
        draw(&mut term, &run.app)?;
    }
    run.outcome.quit = run.app.ui.quit;
    run.snapshot(&mut term, "last")?;
    Ok(run.outcome)
}

fn draw(term: &mut Terminal<TestBackend>, app: &App) -> anyhow::Result<()> {
    term.draw(|f| view::draw(f, app))
        .map_err(|e| anyhow!("drawing failed: {e}"))?;
    Ok(())
}

/// A running replay.
struct Replay {
    app: App,
    out: PathBuf,
    outcome: ReplayOutcome,
}

impl Replay {
    fn feed(&mut self, ev: &Event) {
        if let Some(a) = action_of(&self.app, ev) {
            self.app.update(a);
        }
    }

    fn press(&mut self, chord: Chord) {
        self.feed(&Event::Key(chord.to_event()));
    }

    /// The screen as text, with the folders that vary between runs masked.
    fn masked(&self, term: &Terminal<TestBackend>) -> String {
        let mut text = screen_text(term.backend().buffer());
        text = text.replace(&self.out.display().to_string(), "<out>");
        if let Ok(cwd) = std::env::current_dir() {
            text = text.replace(&cwd.display().to_string(), "<cwd>");
        }
        text
    }

    fn snapshot(&mut self, term: &mut Terminal<TestBackend>, name: &str) -> anyhow::Result<()> {
        draw(term, &self.app)?;
        let path = self.out.join(format!("{name}.txt"));
        std::fs::write(&path, self.masked(term))
            .with_context(|| format!("cannot write {}", path.display()))?;
        self.outcome.snapshots.push(path);
        Ok(())
    }

    fn step(
        &mut self,
        term: &mut Terminal<TestBackend>,
        line: usize,
        step: Step,
    ) -> anyhow::Result<()> {
        match step {
            Step::Keys(chords) => chords.into_iter().for_each(|c| self.press(c)),
            Step::Type(text) => {
                for c in text.chars() {
                    let mods = if c.is_ascii_uppercase() {
                        KeyModifiers::SHIFT
                    } else {
                        KeyModifiers::NONE
                    };
                    self.press(Chord::new(
                        ratatui::crossterm::event::KeyCode::Char(c),
                        mods,
                    ));
                }
            }
            Step::Resize(w, h) => {
                term.backend_mut().resize(w, h);
                term.resize(ratatui::layout::Rect::new(0, 0, w, h))
                    .map_err(|e| anyhow!("resize failed: {e}"))?;
                self.feed(&Event::Resize(w, h));
            }
            Step::Click(x, y) => {
                let kind = MouseEventKind::Down(MouseButton::Left);
                self.feed(&Event::Mouse(MouseEvent {
                    kind,
                    column: x,
                    row: y,
                    modifiers: KeyModifiers::NONE,
                }));
            }
            Step::Wait => self.wait(line, false),
            Step::WaitPlan => self.wait(line, true),
            Step::Terminate => {
                self.app.terminate();
            }
            Step::Snapshot(name) => self.snapshot(term, &name)?,
            Step::Expect(text) => {
                draw(term, &self.app)?;
                let screen = self.masked(term);
                if !screen.contains(&text) {
                    self.outcome.failures.push(format!(
                        "line {line}: expected `{text}` on the screen:\n{screen}"
                    ));
                }
            }
            Step::ExpectNot(text) => {
                draw(term, &self.app)?;
                let screen = self.masked(term);
                if screen.contains(&text) {
                    self.outcome.failures.push(format!(
                        "line {line}: did not expect `{text}` on the screen:\n{screen}"
                    ));
                }
            }
        }
        Ok(())
    }

    /// Applies worker messages until our solve is done, or (`plan`) until
    /// it shows its first plan.
    fn wait(&mut self, line: usize, plan: bool) {
        let started = Instant::now();
        while self.app.busy() && !(plan && self.app.planner.live.shown()) {
            let left = WAIT_LIMIT.saturating_sub(started.elapsed());
            let Some(update) = (if left.is_zero() {
                None
            } else {
                self.app.worker().and_then(|w| w.recv_timeout(left))
            }) else {
                self.outcome.failures.push(format!(
                    "line {line}: the solver did not finish within {} s",
                    WAIT_LIMIT.as_secs()
                ));
                return;
            };
            self.app.update(Action::Worker(Box::new(update)));
        }
    }
}

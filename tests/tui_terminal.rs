//! The planner on a real pseudo-terminal: a signal or a quit leaves the
//! terminal as it was (cooked mode, main screen), and unsaved edits survive
//! SIGTERM in a recovery file (issue: reliability). Linux only: it drives the
//! real binary through `openpty`.
#![cfg(target_os = "linux")]

use std::fs::File;
use std::io::{Read, Write};
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Leaves the alternate screen.
const LEAVE_ALT: &[u8] = b"\x1b[?1049l";
/// Enters the alternate screen.
const ENTER_ALT: &[u8] = b"\x1b[?1049h";

/// How long a step may take before the test gives up (a guard against a
/// hang, not a measurement: every step normally takes milliseconds).
const GUARD: Duration = Duration::from_secs(60);

/// The planner running on a pseudo-terminal of 80 × 24.
struct Session {
    child: Child,
    master: OwnedFd,
    writer: File,
    output: Arc<Mutex<Vec<u8>>>,
    /// Stops the thread that reads the terminal's output (see [`Session::hang_up`]).
    stop: Arc<AtomicBool>,
    reader: std::thread::JoinHandle<()>,
}

impl Session {
    fn start(trip: &Path, config: &Path) -> Session {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_evplan"));
        cmd.arg(trip).env("EVPLAN_CONFIG_DIR", config);
        Session::spawn(cmd)
    }

    /// Runs `cmd` with the terminal as its standard streams and controlling
    /// terminal.
    fn spawn(mut cmd: Command) -> Session {
        let (mut m, mut s) = (0, 0);
        let size = libc::winsize {
            ws_row: 24,
            ws_col: 80,
            ws_xpixel: 0,
            ws_ypixel: 0,
        };
        // SAFETY: openpty writes two descriptors into the integers given.
        let rc = unsafe {
            libc::openpty(
                &mut m,
                &mut s,
                std::ptr::null_mut(),
                std::ptr::null(),
                &size,
            )
        };
        assert_eq!(rc, 0, "openpty: {}", std::io::Error::last_os_error());
        // Not inherited by the children other tests start meanwhile: a
        // master open in one of them would keep this terminal from hanging up.
        for fd in [m, s] {
            // SAFETY: fcntl on a descriptor just opened here.
            let rc = unsafe { libc::fcntl(fd, libc::F_SETFD, libc::FD_CLOEXEC) };
            assert_eq!(rc, 0, "fcntl: {}", std::io::Error::last_os_error());
        }
        // SAFETY: both descriptors were just opened and are owned here only.
        let (master, slave) = unsafe { (OwnedFd::from_raw_fd(m), OwnedFd::from_raw_fd(s)) };
        cmd.env("TERM", "xterm-256color")
            .stdin(Stdio::from(slave.try_clone().expect("dup")))
            .stdout(Stdio::from(slave.try_clone().expect("dup")))
            .stderr(Stdio::from(slave));
        // SAFETY: only async-signal-safe calls between fork and exec.
        unsafe {
            cmd.pre_exec(|| {
                if libc::setsid() < 0 || libc::ioctl(0, libc::TIOCSCTTY, 0) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = cmd.spawn().expect("start evplan");
        let mut reader = File::from(master.try_clone().expect("dup"));
        let writer = File::from(master.try_clone().expect("dup"));
        let output = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&output);
        let stop = Arc::new(AtomicBool::new(false));
        let stopped = Arc::clone(&stop);
        let reader = std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while !stopped.load(Ordering::SeqCst) {
                let mut fd = libc::pollfd {
                    fd: reader.as_raw_fd(),
                    events: libc::POLLIN,
                    revents: 0,
                };
                // SAFETY: one pollfd of a descriptor this thread owns.
                if unsafe { libc::poll(&mut fd, 1, 20) } <= 0 {
                    continue;
                }
                // The read fails (EIO) once the child has closed the terminal.
                match reader.read(&mut buf) {
                    Ok(0) | Err(_) => break,
                    Ok(n) => sink.lock().expect("output").extend_from_slice(&buf[..n]),
                }
            }
        });
        Session {
            child,
            master,
            writer,
            output,
            stop,
            reader,
        }
    }

    fn output(&self) -> Vec<u8> {
        self.output.lock().expect("output").clone()
    }

    /// Waits until the output after `from` bytes holds `needle`.
    fn wait_for(&self, from: usize, needle: &[u8]) {
        let t0 = std::time::Instant::now();
        loop {
            let out = self.output();
            if out.len() > from && contains(&out[from..], needle) {
                return;
            }
            assert!(
                t0.elapsed() < GUARD,
                "no {:?} on the terminal; it shows:\n{}",
                String::from_utf8_lossy(needle),
                String::from_utf8_lossy(&out)
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn send(&mut self, keys: &[u8]) {
        self.writer.write_all(keys).expect("type");
    }

    fn signal(&self, sig: i32) {
        // SAFETY: kill has no memory effects; the pid is our own child's.
        let rc = unsafe { libc::kill(self.child.id() as libc::pid_t, sig) };
        assert_eq!(rc, 0, "kill: {}", std::io::Error::last_os_error());
    }

    fn wait(&mut self) -> ExitStatus {
        let t0 = std::time::Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                return status;
            }
            if t0.elapsed() > GUARD {
                let _ = self.child.kill();
                panic!(
                    "evplan did not exit; the terminal shows:\n{}",
                    String::from_utf8_lossy(&self.output())
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Closes the terminal's every master descriptor, as a terminal window
    /// or a multiplexer session does when it closes: the terminal hangs up.
    fn hang_up(self) -> Child {
        self.stop.store(true, Ordering::SeqCst);
        self.reader.join().expect("the reader thread");
        self.child
    }

    /// The terminal's local modes: (canonical, echo).
    fn modes(&self) -> (bool, bool) {
        // SAFETY: termios is plain data; tcgetattr fills it in.
        let mut t: libc::termios = unsafe { std::mem::zeroed() };
        // On Linux the master reports the terminal's (the slave's) modes.
        let rc = unsafe { libc::tcgetattr(self.master.as_raw_fd(), &mut t) };
        assert_eq!(rc, 0, "tcgetattr: {}", std::io::Error::last_os_error());
        (t.c_lflag & libc::ICANON != 0, t.c_lflag & libc::ECHO != 0)
    }
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

/// A copy of the work-week sample in a fresh folder, and a config folder.
fn setup() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let trip = dir.path().join("week.toml");
    let sample = Path::new(env!("CARGO_MANIFEST_DIR")).join("sample-trips/work-week.toml");
    std::fs::copy(sample, &trip).expect("copy sample");
    let config = dir.path().join("config");
    (dir, trip, config)
}

/// Every file below `dir`.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files(&p));
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// The recovery files below the config folder.
fn recovery_files(config: &Path) -> Vec<PathBuf> {
    files(config)
        .into_iter()
        .filter(|p| p.components().any(|c| c.as_os_str() == "recovery"))
        .collect()
}

/// Waits until an unsaved edit is kept in a recovery file below `config`.
fn wait_for_recovery(config: &Path) {
    let t0 = std::time::Instant::now();
    while recovery_files(config).is_empty() {
        assert!(
            t0.elapsed() < GUARD,
            "the edit was not kept in a recovery file"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Starts the planner and waits until it has drawn the trip in raw mode.
fn started(trip: &Path, config: &Path) -> Session {
    let s = Session::start(trip, config);
    s.wait_for(0, ENTER_ALT);
    s.wait_for(0, b"Munich work week");
    assert_eq!(s.modes(), (false, false), "the planner runs in raw mode");
    s
}

#[test]
fn sigterm_restores_the_terminal() {
    let (_dir, trip, config) = setup();
    let mut s = started(&trip, &config);
    let before = s.output().len();
    s.signal(libc::SIGTERM);
    let status = s.wait();
    assert_eq!(status.code(), Some(128 + libc::SIGTERM), "{status:?}");
    s.wait_for(before, LEAVE_ALT);
    assert_eq!(s.modes(), (true, true), "cooked mode with echo again");
}

#[test]
fn sigterm_keeps_unsaved_edits_in_a_recovery_file() {
    let (_dir, trip, config) = setup();
    let original = std::fs::read_to_string(&trip).expect("read");
    let mut s = started(&trip, &config);
    // `d` deletes the selected event: the trip now has unsaved edits.
    s.send(b"d");
    wait_for_recovery(&config);
    let before = s.output().len();
    s.signal(libc::SIGHUP);
    let status = s.wait();
    assert_eq!(status.code(), Some(128 + libc::SIGHUP), "{status:?}");
    s.wait_for(before, LEAVE_ALT);
    assert_eq!(s.modes(), (true, true));
    assert_eq!(
        std::fs::read_to_string(&trip).expect("read"),
        original,
        "the trip file itself is untouched"
    );
    let kept = recovery_files(&config);
    assert_eq!(kept.len(), 1, "one recovery file: {kept:?}");
    let text = std::fs::read_to_string(&kept[0]).expect("read recovery");
    let recovered = evplan::io::parse_unchecked(&text, "recovery").expect("parses");
    let saved = evplan::io::load(&trip).expect("load").trip;
    assert_eq!(recovered.events.len() + 1, saved.events.len());
}

/// Under tmux the planner runs below a shell, which gets the SIGHUP when
/// the session closes (the kernel signals a terminal's session leader
/// only): the planner still notices the hang-up, keeps the unsaved edits
/// and exits as on SIGHUP, where it used to read the ended terminal for
/// ever at a full core.
#[test]
fn a_terminal_that_hangs_up_without_a_signal_keeps_unsaved_edits() {
    let (dir, trip, config) = setup();
    let status = dir.path().join("status");
    // The shell stays (no exec: a command follows) and ignores SIGHUP.
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg("trap '' HUP; \"$0\" \"$1\"; echo $? > \"$2\"")
        .arg(env!("CARGO_BIN_EXE_evplan"))
        .arg(&trip)
        .arg(&status)
        .env("EVPLAN_CONFIG_DIR", &config);
    let mut s = Session::spawn(cmd);
    s.wait_for(0, b"Munich work week");
    s.send(b"d");
    wait_for_recovery(&config);
    let mut shell = s.hang_up();
    let t0 = std::time::Instant::now();
    while shell.try_wait().expect("wait").is_none() {
        if t0.elapsed() > GUARD {
            let _ = shell.kill();
            panic!("evplan did not exit after its terminal hung up");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let code = std::fs::read_to_string(&status).expect("the shell wrote evplan's status");
    assert_eq!(
        code.trim(),
        (128 + libc::SIGHUP).to_string(),
        "exits as on SIGHUP"
    );
    assert_eq!(
        recovery_files(&config).len(),
        1,
        "the unsaved edits are kept"
    );
}

#[test]
fn quitting_restores_the_terminal() {
    let (_dir, trip, config) = setup();
    let mut s = started(&trip, &config);
    let before = s.output().len();
    s.send(b"q");
    let status = s.wait();
    assert!(status.success(), "{status:?}");
    s.wait_for(before, LEAVE_ALT);
    assert_eq!(s.modes(), (true, true));
}

/// Set for the child run of [`a_panic_restores_the_terminal`].
const PANIC_CHILD: &str = "EVPLAN_TEST_PANIC_CHILD";

#[test]
fn a_panic_restores_the_terminal() {
    let mut cmd = Command::new(std::env::current_exe().expect("test binary"));
    cmd.args([
        "--ignored",
        "--exact",
        "panics_on_the_terminal",
        "--nocapture",
    ])
    .env(PANIC_CHILD, "1");
    let mut s = Session::spawn(cmd);
    let status = s.wait();
    let out = s.output();
    assert!(!status.success(), "the child test panicked: {status:?}");
    let text = String::from_utf8_lossy(&out);
    let entered = text
        .find("\x1b[?1049h")
        .expect("the child took the terminal");
    let left = text
        .rfind("\x1b[?1049l")
        .expect("the terminal was restored");
    let message = text
        .find("deliberate panic")
        .expect("the panic is reported");
    assert!(
        entered < left && left < message,
        "restored before the report:\n{text}"
    );
    assert_eq!(s.modes(), (true, true), "cooked mode with echo again");
}

/// The child of [`a_panic_restores_the_terminal`]: panics with the planner's
/// terminal set up. Ignored: it is only meaningful on a pseudo-terminal.
#[test]
#[ignore = "run by a_panic_restores_the_terminal on a pseudo-terminal"]
fn panics_on_the_terminal() {
    if std::env::var_os(PANIC_CHILD).is_none() {
        eprintln!("skipped: only a_panic_restores_the_terminal runs this, on a pseudo-terminal");
        return;
    }
    let _ = evplan::tui::with_terminal(|_| -> anyhow::Result<()> { panic!("deliberate panic") });
}

//! The command line and a reader that goes away: `evplan solve trip | head`
//! must end quietly, never with a panic.
#![cfg(unix)]

use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Stdio};

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    let sample = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sample-trips/city-errands.toml"
    );
    for args in [
        vec!["solve", sample, "--solver", "bfd"],
        vec!["solve", sample, "--solver", "bfd", "--json"],
        vec!["check", sample],
    ] {
        // The reading end is closed before the child starts: every write fails.
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_evplan"))
            .args(&args)
            .stdout(Stdio::from(writer))
            .stderr(Stdio::piped())
            .output()
            .expect("run evplan");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            out.status.signal() == Some(libc::SIGPIPE) || out.status.success(),
            "{args:?}: {:?} {stderr}",
            out.status
        );
    }
}

fn main() {
    // Like other command-line tools, end quietly when the reader of our output
    // goes away (`evplan solve trip.toml | head`) instead of panicking on the
    // failed write: Rust ignores SIGPIPE by default, so restore its default.
    #[cfg(unix)]
    // SAFETY: called before any other thread exists; SIG_DFL is a valid handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    std::process::exit(evplan::cli::run());
}

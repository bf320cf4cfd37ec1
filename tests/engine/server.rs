//! A real Valhalla for the tests: the pyvalhalla wheel (installed by
#![allow(dead_code)] // each test crate uses a part
//! `scripts/valhalla.sh`), tiles of the Monaco extract built once per test
//! run, each server on its own free 127.0.0.1 port, stopped by its pid.
//!
//! When Valhalla cannot be installed the tests fail under `CI=true` and are
//! skipped with a loud message elsewhere.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::Duration;

/// The repository.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Config and tiles of the Monaco extract, built once (None: no Valhalla).
fn tiles() -> Option<&'static Path> {
    static TILES: OnceLock<Option<PathBuf>> = OnceLock::new();
    TILES
        .get_or_init(|| {
            let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("valhalla-monaco");
            let out = Command::new(root().join("scripts/valhalla.sh"))
                .arg("tiles")
                .arg(&dir)
                .output();
            match out {
                Ok(o) if o.status.success() => Some(dir),
                Ok(o) => unavailable(&String::from_utf8_lossy(&o.stderr)),
                Err(e) => unavailable(&e.to_string()),
            }
        })
        .as_deref()
}

fn unavailable(why: &str) -> Option<PathBuf> {
    let msg = format!("Valhalla is not available: {why}");
    if std::env::var("CI").is_ok_and(|v| v == "true" || v == "1") {
        panic!("{msg} (CI=true: the engine tests must run)");
    }
    eprintln!(
        "\n!!!!! SKIPPING the routing-engine test: {msg}\n!!!!! run `scripts/valhalla.sh install` (needs CPython >= 3.12 and PyPI)\n"
    );
    None
}

/// The valhalla_service binary (not the venv's Python wrapper).
fn service_bin() -> Option<PathBuf> {
    let out = Command::new(root().join("scripts/valhalla.sh"))
        .arg("service-bin")
        .output()
        .ok()?;
    let s = String::from_utf8_lossy(&out.stdout).trim().to_string();
    (out.status.success() && !s.is_empty()).then(|| PathBuf::from(s))
}

/// A free port on loopback (bound and released).
pub fn free_port() -> u16 {
    let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind a free port");
    l.local_addr().expect("local address").port()
}

/// A running valhalla_service.
pub struct Server {
    /// `http://127.0.0.1:PORT`.
    pub url: String,
    child: Option<Child>,
    _dir: tempfile::TempDir,
}

impl Server {
    /// A server with the default limits.
    pub fn start() -> Option<Server> {
        Server::start_with(|_| {})
    }

    /// A server whose config `tweak` may change (e.g. service limits).
    pub fn start_with(tweak: impl Fn(&mut serde_json::Value)) -> Option<Server> {
        Server::start_on(free_port(), tweak)
    }

    /// A server on this port (to restart one at the same URL).
    pub fn start_on(port: u16, tweak: impl Fn(&mut serde_json::Value)) -> Option<Server> {
        let tiles = tiles()?;
        let bin = service_bin().or_else(|| unavailable("no valhalla_service binary"))?;
        let text = std::fs::read_to_string(tiles.join("valhalla.json")).expect("config");
        let mut config: serde_json::Value = serde_json::from_str(&text).expect("config JSON");
        let dir = tempfile::tempdir().expect("temp dir");
        let service = &mut config["httpd"]["service"];
        service["listen"] = format!("tcp://127.0.0.1:{port}").into();
        service["loopback"] = format!("ipc://{}/loopback", dir.path().display()).into();
        service["interrupt"] = format!("ipc://{}/interrupt", dir.path().display()).into();
        service["drain_seconds"] = 0.into();
        service["shutdown_seconds"] = 0.into();
        tweak(&mut config);
        let cfg = dir.path().join("valhalla.json");
        std::fs::write(&cfg, config.to_string()).expect("write config");
        let log = std::fs::File::create(dir.path().join("service.log")).expect("log");
        let child = Command::new(bin)
            .arg(&cfg)
            .arg("1")
            .stdout(log.try_clone().expect("log"))
            .stderr(log)
            .stdin(Stdio::null())
            .spawn()
            .expect("start valhalla_service");
        let url = format!("http://127.0.0.1:{port}");
        let mut server = Server {
            url: url.clone(),
            child: Some(child),
            _dir: dir,
        };
        for _ in 0..200 {
            if ureq::get(&format!("{url}/status")).call().is_ok() {
                return Some(server);
            }
            if let Some(c) = server.child.as_mut()
                && let Ok(Some(status)) = c.try_wait()
            {
                panic!("valhalla_service exited: {status}");
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        panic!("valhalla_service did not answer on {url}");
    }

    /// The port it listens on.
    pub fn port(&self) -> u16 {
        self.url
            .rsplit(':')
            .next()
            .and_then(|p| p.parse().ok())
            .unwrap_or(0)
    }

    /// Stops the server by its pid (kill, then wait for it).
    pub fn stop(&mut self) {
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.stop();
    }
}

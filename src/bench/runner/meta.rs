//! `meta.toml` of a result folder: the code (commit), the machine, the
//! date and the command that made it, and the run's configuration, which a
//! `--resume` must match.
//!
//! The commit is read from the git checkout the binary was built from
//! (`git -C <source folder> rev-parse HEAD`); `dirty` says whether tracked
//! files of [`CODE_PATHS`] differed from it then (a run's own journals and
//! the docs do not count). `make experiments` builds before it runs,
//! so the two describe the code that ran. Without git the commit is
//! `unknown`.
//!
//! `code` is what decides a result: the git object of each of
//! [`CODE_PATHS`] (the solvers, the evaluator, the instance, the travel and
//! charging models, the trip model and the generator). A run may be resumed
//! or merged across commits whose `code` is the same (a later commit that
//! only changed docs or the TUI), and `evplan bench --fill-tables` says
//! which result folders were made from other code than the checkout's.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use serde::{Deserialize, Serialize};

/// The file name.
pub const META_FILE: &str = "meta.toml";

/// The source paths whose contents decide a run's results.
pub const CODE_PATHS: &[&str] = &[
    "src/solve",
    "src/solve.rs",
    "src/eval",
    "src/eval.rs",
    "src/instance",
    "src/instance.rs",
    "src/charge",
    "src/charge.rs",
    "src/travel",
    "src/travel.rs",
    "src/model",
    "src/model.rs",
    "src/bench/generate",
    "src/bench/generate.rs",
];

/// What a result folder came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// The full commit sha of the code, or `unknown`.
    pub commit: String,
    /// True when tracked files differed from that commit.
    pub dirty: bool,
    /// When the run started (UTC, RFC 3339).
    pub date: String,
    /// The command line.
    pub command: String,
    /// evplan's version.
    pub version: String,
    /// The machine.
    pub machine: Machine,
    /// The run's configuration, in words (a resumed run must have the same).
    pub config: String,
    /// The part of the trips this folder ran (`K/N`), when not all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// The git object of each of [`CODE_PATHS`] at `commit` (empty without
    /// git; `dirty` says whether the files differed from them).
    #[serde(default)]
    pub code: BTreeMap<String, String>,
    /// The commits that went on with this run (`--resume`), with the date.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub resumed: Vec<String>,
    /// The result folders whose best knowns the qualities were scored
    /// against too (`evplan bench --reference`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reference: Vec<String>,
}

/// The machine a run was made on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Machine {
    /// Its host name.
    pub host: String,
    /// The CPU model.
    pub cpu: String,
    /// Logical cores.
    pub cores: usize,
}

impl Meta {
    /// The description of a run starting now with this configuration.
    pub fn now(config: String) -> Meta {
        let (commit, dirty) = commit();
        Meta {
            code: code(&commit),
            resumed: Vec::new(),
            reference: Vec::new(),
            commit,
            dirty,
            date: chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
            command: std::env::args().collect::<Vec<_>>().join(" "),
            version: env!("CARGO_PKG_VERSION").to_string(),
            machine: Machine::this(),
            config,
            shard: None,
        }
    }

    /// The paths whose code differs between two runs (none when both have
    /// the same code; every path when either has no record of it).
    pub fn code_differs(&self, other: &Meta) -> Vec<String> {
        if self.code.is_empty() || other.code.is_empty() {
            return CODE_PATHS.iter().map(|p| p.to_string()).collect();
        }
        let mut paths: Vec<&String> = self.code.keys().chain(other.code.keys()).collect();
        paths.sort();
        paths.dedup();
        paths
            .into_iter()
            .filter(|p| self.code.get(*p) != other.code.get(*p))
            .cloned()
            .collect()
    }

    /// Reads a folder's `meta.toml` (`None` when there is none).
    pub fn read(dir: &Path) -> Result<Option<Meta>, String> {
        let path = dir.join(META_FILE);
        if !path.exists() {
            return Ok(None);
        }
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        toml::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Writes it to a folder.
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        let path = dir.join(META_FILE);
        let text = toml::to_string(self).map_err(|e| format!("{}: {e}", path.display()))?;
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    }
}

impl Machine {
    /// This machine.
    pub fn this() -> Machine {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let cpu = cpuinfo
            .lines()
            .find_map(|l| l.strip_prefix("model name"))
            .and_then(|l| l.split_once(':'))
            .map_or("unknown".to_string(), |(_, m)| m.trim().to_string());
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .map(|h| h.trim().to_string())
            .unwrap_or_else(|_| "unknown".into());
        Machine {
            host,
            cpu,
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
        }
    }
}

/// The output of `git` in the source checkout, when it succeeds.
fn git(args: &[&str]) -> Option<String> {
    Command::new("git")
        .arg("-C")
        .arg(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
}

/// The git object of each of [`CODE_PATHS`] that exists at `commit`.
fn code(commit: &str) -> BTreeMap<String, String> {
    if commit == "unknown" {
        return BTreeMap::new();
    }
    CODE_PATHS
        .iter()
        .filter_map(|p| {
            Some((
                p.to_string(),
                git(&["rev-parse", &format!("{commit}:{p}")])?,
            ))
        })
        .collect()
}

/// The commit of the source checkout and whether the files of
/// [`CODE_PATHS`] differed from it.
fn commit() -> (String, bool) {
    match git(&["rev-parse", "HEAD"]) {
        Some(sha) if !sha.is_empty() => {
            let mut args = vec!["status", "--porcelain", "--untracked-files=no", "--"];
            args.extend(CODE_PATHS);
            let dirty = git(&args).is_none_or(|s| !s.is_empty());
            (sha, dirty)
        }
        _ => ("unknown".into(), false),
    }
}

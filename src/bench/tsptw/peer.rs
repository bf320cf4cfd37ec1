//! A peer solver for the TSPTW bench: an external program run on the
//! instance file that prints its tour (PyVRP by `scripts/pyvrp-tsptw.py`).
//!
//! The peer's own cost is kept only for the record: the bench rebuilds the
//! tour as an evplan route and scores it with evplan's evaluator and verifier.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Environment variable naming the Python interpreter that has PyVRP.
pub const PYTHON_ENV: &str = "EVPLAN_PYVRP_PYTHON";

/// The interpreter looked for when [`PYTHON_ENV`] is not set (relative to the current folder).
pub const DEFAULT_PYTHON: &str = ".tools/pyvrp/bin/python";

/// The script looked for by default (relative to the current folder).
pub const DEFAULT_SCRIPT: &str = "scripts/pyvrp-tsptw.py";

/// A Python interpreter with PyVRP and the script that drives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Peer {
    /// The interpreter.
    pub python: PathBuf,
    /// The script (`scripts/pyvrp-tsptw.py`).
    pub script: PathBuf,
    /// The label in the bench's tables, e.g. `pyvrp-0.14.1`.
    pub label: String,
}

/// What the peer printed for one instance.
#[derive(Debug, Clone, PartialEq)]
pub struct PeerTour {
    /// The customers in visit order, as node indices (0 is the depot, not listed).
    pub order: Vec<usize>,
    /// Whether the peer calls its tour feasible.
    pub claimed_feasible: bool,
    /// The peer's own cost.
    pub claimed_cost: f64,
    /// Wall seconds of the peer's process.
    pub wall_s: f64,
}

impl Peer {
    /// The peer at the given paths, or at `$EVPLAN_PYVRP_PYTHON` / [`DEFAULT_PYTHON`]
    /// and [`DEFAULT_SCRIPT`]; `Err` says why none is usable (not installed, no script).
    pub fn find(python: Option<&Path>, script: Option<&Path>) -> Result<Peer, String> {
        let python = match python {
            Some(p) => p.to_path_buf(),
            None => std::env::var_os(PYTHON_ENV)
                .map(PathBuf::from)
                .unwrap_or_else(|| PathBuf::from(DEFAULT_PYTHON)),
        };
        let script = script.map_or_else(|| PathBuf::from(DEFAULT_SCRIPT), Path::to_path_buf);
        if !script.is_file() {
            return Err(format!("no peer script at {}", script.display()));
        }
        let out = Command::new(&python)
            .args([
                "-c",
                "from importlib.metadata import version; print(version('pyvrp'))",
            ])
            .output()
            .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
        if !out.status.success() {
            return Err(format!("{} has no pyvrp", python.display()));
        }
        let version = String::from_utf8_lossy(&out.stdout).trim().to_string();
        Ok(Peer {
            python,
            script,
            label: format!("pyvrp-{version}"),
        })
    }

    /// Runs the peer on one instance for `seconds` (of CPU time with `cpu`,
    /// else of wall time) with `seed`.
    pub fn run(&self, file: &Path, seconds: f64, seed: u64, cpu: bool) -> Result<PeerTour, String> {
        let started = Instant::now();
        let out = Command::new(&self.python)
            .arg(&self.script)
            .args(cpu.then_some("--cpu"))
            .arg(file)
            .arg(format!("{seconds}"))
            .arg(seed.to_string())
            .output()
            .map_err(|e| format!("cannot run {}: {e}", self.python.display()))?;
        let wall_s = started.elapsed().as_secs_f64();
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            let last = err.lines().last().unwrap_or("").trim();
            return Err(format!("peer failed ({}): {last}", out.status));
        }
        let mut tour = parse_output(&String::from_utf8_lossy(&out.stdout))?;
        tour.wall_s = wall_s;
        Ok(tour)
    }
}

/// Reads the script's output (`feasible yes|no`, `cost C`, `tour i j ...`,
/// node ids 1-based as in the file); the wall time is left 0.
pub fn parse_output(text: &str) -> Result<PeerTour, String> {
    let mut feasible = None;
    let mut cost = None;
    let mut order = None;
    for line in text.lines() {
        let (key, rest) = line.split_once(' ').unwrap_or((line, ""));
        match key {
            "feasible" => feasible = Some(rest.trim() == "yes"),
            "cost" => {
                cost = Some(
                    rest.trim()
                        .parse::<f64>()
                        .map_err(|_| format!("peer output: bad cost {rest:?}"))?,
                )
            }
            "tour" => {
                let ids: Result<Vec<usize>, String> = rest
                    .split_whitespace()
                    .map(|t| match t.parse::<usize>() {
                        Ok(k) if k >= 2 => Ok(k - 1),
                        _ => Err(format!("peer output: bad node id {t:?} in the tour")),
                    })
                    .collect();
                order = Some(ids?);
            }
            _ => {}
        }
    }
    Ok(PeerTour {
        order: order.ok_or("peer output: no `tour` line")?,
        claimed_feasible: feasible.ok_or("peer output: no `feasible` line")?,
        claimed_cost: cost.ok_or("peer output: no `cost` line")?,
        wall_s: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_scripts_output() {
        let t =
            parse_output("solver pyvrp 0.14.1\nfeasible yes\ncost 11\ntour 3 2\n").expect("parses");
        assert_eq!(t.order, vec![2, 1]);
        assert!(t.claimed_feasible);
        assert_eq!(t.claimed_cost, 11.0);
    }

    #[test]
    fn rejects_a_depot_in_the_tour_and_missing_lines() {
        assert!(parse_output("feasible yes\ncost 1\ntour 1 2\n").is_err());
        assert!(parse_output("feasible yes\ncost 1\n").is_err());
        assert!(parse_output("cost 1\ntour 2\n").is_err());
    }
}

//! Splitting a run over machines and joining the parts: a [`Shard`] runs
//! every N-th trip of each size, and [`merge`] joins the journals of the
//! shard folders (each trip whole in one of them) into one run, scored again.

use std::path::{Path, PathBuf};

use super::curves::TracePoint;
use super::journal::{self, JournalError, RUNS_JOURNAL, TRACES_JOURNAL};
use super::meta::Meta;
use super::{BenchConfig, RunRecord, TripBests, better, score, trip_bests};

/// One of `count` parts of a run: the trips whose index is `index` modulo
/// `count` (written `K/N`, K from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which part, from 0.
    pub index: usize,
    /// How many parts.
    pub count: usize,
}

impl Shard {
    /// True when trip `trip` (of any size) belongs to this part.
    pub fn has(&self, trip: usize) -> bool {
        trip % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("`{s}` is not a shard K/N with 1 ≤ K ≤ N (e.g. 2/4)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n) = (
            k.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard {
            index: k - 1,
            count: n,
        })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index + 1, self.count)
    }
}

/// The runs and traces of a benchmark.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outcome {
    /// One per solver × trip, ordered by size, trip, solver.
    pub runs: Vec<RunRecord>,
    /// The new bests of every run, in the same order.
    pub traces: Vec<TracePoint>,
}

/// The configuration in words, for `meta.toml` (a resumed run and the
/// shards of a merge must agree on it; the shard is left out).
pub fn config_words(config: &BenchConfig) -> String {
    let solvers: Vec<&str> = config.solvers.iter().map(|s| s.label.as_str()).collect();
    format!(
        "sizes {:?}, trips {}, days {}, solvers [{}], stop {:?}, seed {}, timings {}",
        config.sizes,
        config.trips,
        config.days,
        solvers.join(", "),
        config.stop,
        config.seed,
        config.timings
    )
}

/// Why shard folders cannot be joined.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// A journal does not read.
    #[error(transparent)]
    Journal(#[from] JournalError),
    /// A folder has no `meta.toml` or it does not read.
    #[error("{0}")]
    Meta(String),
    /// The folders are not parts of one run.
    #[error("{path}: {why}")]
    Mismatch {
        /// The folder that does not fit.
        path: PathBuf,
        /// How.
        why: String,
    },
}

/// Joins the journals of shard folders: the same configuration and code,
/// no trip in two of them. Returns the first folder's description and
/// every run (scored again per trip) and trace, ordered by size, trip and
/// solver (in the order of the first folder's runs).
pub fn merge(dirs: &[PathBuf]) -> Result<(Meta, Outcome), MergeError> {
    let mut first: Option<(PathBuf, Meta)> = None;
    let mut shards: Vec<Shard> = Vec::new();
    let mut out = Outcome::default();
    for dir in dirs {
        let meta = Meta::read(dir)
            .map_err(MergeError::Meta)?
            .ok_or_else(|| MergeError::Meta(format!("{}: no meta.toml", dir.display())))?;
        if let Some((p, m)) = &first {
            let differs = |what: &str, a: &str, b: &str| MergeError::Mismatch {
                path: dir.clone(),
                why: format!("its {what} `{b}` differs from {}'s `{a}`", p.display()),
            };
            if m.config != meta.config {
                return Err(differs("config", &m.config, &meta.config));
            }
            let code = m.code_differs(&meta);
            if !code.is_empty() {
                return Err(MergeError::Mismatch {
                    path: dir.join("meta.toml"),
                    why: format!(
                        "field `code`: made from other code than {} ({} differ)",
                        p.display(),
                        code.join(", ")
                    ),
                });
            }
        }
        if let Some(s) = &meta.shard {
            shards.push(s.parse().map_err(|why| MergeError::Mismatch {
                path: dir.join("meta.toml"),
                why: format!("field `shard`: {why}"),
            })?);
        }
        let runs = journal::read_runs(&dir.join(RUNS_JOURNAL))?;
        let done = journal::done_trips(&runs);
        if let Some(&(n, i)) = journal::done_trips(&out.runs).intersection(&done).next() {
            return Err(MergeError::Mismatch {
                path: dir.clone(),
                why: format!("trip {i} of size {n} is also in an earlier folder"),
            });
        }
        let traces = journal::read_traces(&dir.join(TRACES_JOURNAL))?;
        out.runs.extend(runs);
        out.traces.extend(
            traces
                .into_iter()
                .filter(|t| done.contains(&(t.size, t.trip))),
        );
        first.get_or_insert((dir.clone(), meta));
    }
    let (path, meta) = first.ok_or_else(|| MergeError::Meta("no folders to merge".into()))?;
    if let Some(count) = shards.first().map(|s| s.count) {
        let missing: Vec<String> = (0..count)
            .filter(|&k| !shards.iter().any(|s| s.index == k && s.count == count))
            .map(|k| Shard { index: k, count }.to_string())
            .collect();
        if !missing.is_empty() || shards.iter().any(|s| s.count != count) {
            return Err(MergeError::Mismatch {
                path,
                why: format!(
                    "the shards of {count} parts are not all there (missing: {})",
                    missing.join(", ")
                ),
            });
        }
    }
    order(&mut out);
    Ok((meta, out))
}

/// The best known of each trip in the result folders `dirs` (their
/// `runs.csv`, else their runs journal), to score a run of the same trips
/// against (`evplan bench --reference`): each must be made from the same
/// code as `meta`'s run, on trips of as many days.
pub fn reference_bests(dirs: &[PathBuf], meta: &Meta) -> Result<TripBests, MergeError> {
    let mut bests = TripBests::new();
    for dir in dirs {
        let other = Meta::read(dir)
            .map_err(MergeError::Meta)?
            .ok_or_else(|| MergeError::Meta(format!("{}: no meta.toml", dir.display())))?;
        let mismatch = |why: String| MergeError::Mismatch {
            path: dir.join("meta.toml"),
            why,
        };
        let code = other.code_differs(meta);
        if other.code.is_empty() && meta.code.is_empty() {
            eprintln!(
                "warning: {} and this run record no code (made outside git): \
                 they may come from other code",
                dir.display()
            );
        } else if !code.is_empty() {
            return Err(mismatch(format!(
                "field `code`: made from other code than this run ({} differ)",
                code.join(", ")
            )));
        }
        if days(&other.config) != days(&meta.config) {
            return Err(mismatch(format!(
                "field `config`: its trips have `days {}`, this run's `days {}`",
                days(&other.config),
                days(&meta.config)
            )));
        }
        let path = ["runs.csv", RUNS_JOURNAL]
            .map(|name| dir.join(name))
            .into_iter()
            .find(|p| p.exists())
            .ok_or_else(|| {
                MergeError::Meta(format!(
                    "{}: no runs.csv and no {RUNS_JOURNAL}",
                    dir.display()
                ))
            })?;
        for (trip, best) in trip_bests(&journal::read_runs(&path)?) {
            bests
                .entry(trip)
                .and_modify(|b| *b = better(*b, best))
                .or_insert(best);
        }
    }
    Ok(bests)
}

/// The `days` word of a configuration (see [`config_words`]).
fn days(config: &str) -> &str {
    config
        .split(", ")
        .find_map(|w| w.strip_prefix("days "))
        .unwrap_or("")
}

/// Sorts runs and traces by size, trip, solver (solvers in the order they
/// first appear) and scores each trip again.
pub fn order(out: &mut Outcome) {
    let mut labels: Vec<String> = Vec::new();
    for r in &out.runs {
        if !labels.contains(&r.solver) {
            labels.push(r.solver.clone());
        }
    }
    let rank = |s: &str| labels.iter().position(|l| l == s).unwrap_or(usize::MAX);
    out.runs.sort_by_key(|r| (r.size, r.trip, rank(&r.solver)));
    out.traces
        .sort_by_key(|t| (t.size, t.trip, rank(&t.solver)));
    let mut start = 0;
    while start < out.runs.len() {
        let key = (out.runs[start].size, out.runs[start].trip);
        let end = start
            + out.runs[start..]
                .iter()
                .take_while(|r| (r.size, r.trip) == key)
                .count();
        score(&mut out.runs[start..end]);
        start = end;
    }
}

/// The journals of a folder to go on with: its runs, and its traces of
/// finished trips (the traces journal is written again without the others,
/// the part a run stopped in the middle of a trip left behind).
pub fn resume(dir: &Path) -> Result<Outcome, JournalError> {
    let runs = journal::read_runs(&dir.join(RUNS_JOURNAL))?;
    let done = journal::done_trips(&runs);
    let traces: Vec<TracePoint> = journal::read_traces(&dir.join(TRACES_JOURNAL))?
        .into_iter()
        .filter(|t| done.contains(&(t.size, t.trip)))
        .collect();
    let path = dir.join(TRACES_JOURNAL);
    std::fs::write(&path, super::curves::traces_csv(&traces))
        .map_err(|source| JournalError::Io { path, source })?;
    Ok(Outcome { runs, traces })
}

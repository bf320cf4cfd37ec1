//! A run that survives an interruption: every finished trip's runs (all its
//! solvers) and their traces are appended to `runs.journal.csv` and
//! `traces.journal.csv` in the output folder at once, so `--resume` can
//! skip them; shard folders are joined by reading their journals back
//! ([`read_runs`], [`read_traces`]).

use std::collections::BTreeSet;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::RunRecord;
use super::csv::{RUNS_HEADER, runs_csv};
use super::curves::{TRACES_HEADER, TracePoint, traces_csv};
use super::tsptw_run::TSPTW_SUMMARY_HEADER;

/// The journal of runs in an output folder.
pub const RUNS_JOURNAL: &str = "runs.journal.csv";

/// The journal of traces in an output folder.
pub const TRACES_JOURNAL: &str = "traces.journal.csv";

/// Why a journal could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    /// Reading or writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// A row does not parse.
    #[error("{path}, line {line}, field `{field}`: {why}")]
    Row {
        /// The file.
        path: PathBuf,
        /// Its line (from 1).
        line: u64,
        /// The column.
        field: &'static str,
        /// What is wrong with it.
        why: String,
    },
}

/// Appends whole trips to the two journals of a folder.
#[derive(Debug)]
pub struct Journal {
    files: Mutex<(File, File)>,
    dir: PathBuf,
}

impl Journal {
    /// Opens (creating with headers, or appending to) the journals in `dir`.
    pub fn open(dir: &Path) -> Result<Journal, JournalError> {
        let open = |name: &str, header: &str| -> Result<File, JournalError> {
            let path = dir.join(name);
            let io = |source| JournalError::Io {
                path: path.clone(),
                source,
            };
            let fresh = !path.exists();
            let mut f = OpenOptions::new()
                .create(true)
                .append(true)
                .open(&path)
                .map_err(io)?;
            if fresh {
                writeln!(f, "{header}").map_err(io)?;
            }
            Ok(f)
        };
        let runs = open(RUNS_JOURNAL, RUNS_HEADER)?;
        let traces = open(TRACES_JOURNAL, TRACES_HEADER)?;
        Ok(Journal {
            files: Mutex::new((runs, traces)),
            dir: dir.to_path_buf(),
        })
    }

    /// Appends one trip: its traces first, then its runs (a trip counts as
    /// done once its runs are in), each flushed to the disk.
    pub fn append(&self, runs: &[RunRecord], traces: &[TracePoint]) -> Result<(), JournalError> {
        let Ok(mut files) = self.files.lock() else {
            return Err(self.io(RUNS_JOURNAL, std::io::Error::other("journal lock poisoned")));
        };
        let body = |text: String| text.split_once('\n').map(|(_, b)| b.to_string());
        if let Some(t) = body(traces_csv(traces)) {
            files
                .1
                .write_all(t.as_bytes())
                .and_then(|()| files.1.sync_data())
                .map_err(|e| self.io(TRACES_JOURNAL, e))?;
        }
        if let Some(r) = body(runs_csv(runs)) {
            files
                .0
                .write_all(r.as_bytes())
                .and_then(|()| files.0.sync_data())
                .map_err(|e| self.io(RUNS_JOURNAL, e))?;
        }
        Ok(())
    }

    fn io(&self, name: &str, source: std::io::Error) -> JournalError {
        JournalError::Io {
            path: self.dir.join(name),
            source,
        }
    }
}

/// The trips (size, index) whose runs are in the journal.
pub fn done_trips(runs: &[RunRecord]) -> BTreeSet<(usize, usize)> {
    runs.iter().map(|r| (r.size, r.trip)).collect()
}

/// A parsed CSV file: its rows as (line, fields by header name).
fn rows(path: &Path) -> Result<Vec<(u64, csv::StringRecord)>, JournalError> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| csv_error(path, e))?;
    let mut out = Vec::new();
    for rec in reader.records() {
        let rec = rec.map_err(|e| csv_error(path, e))?;
        let line = rec.position().map_or(0, |p| p.line());
        out.push((line, rec));
    }
    Ok(out)
}

fn csv_error(path: &Path, e: csv::Error) -> JournalError {
    let line = e.position().map_or(0, |p| p.line());
    match e.into_kind() {
        csv::ErrorKind::Io(source) => JournalError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => JournalError::Row {
            path: path.to_path_buf(),
            line,
            field: "(row)",
            why: format!("{other:?}"),
        },
    }
}

/// Reads the fields of one row by column.
struct Row<'a> {
    path: &'a Path,
    line: u64,
    rec: &'a csv::StringRecord,
    columns: &'a [&'static str],
}

impl Row<'_> {
    fn text(&self, field: &'static str) -> Result<&str, JournalError> {
        let i = self
            .columns
            .iter()
            .position(|c| *c == field)
            .unwrap_or(usize::MAX);
        self.rec
            .get(i)
            .ok_or_else(|| self.bad(field, "missing".into()))
    }

    fn parse<T: std::str::FromStr>(&self, field: &'static str) -> Result<T, JournalError>
    where
        T::Err: std::fmt::Display,
    {
        let t = self.text(field)?;
        t.parse::<T>()
            .map_err(|e| self.bad(field, format!("`{t}`: {e}")))
    }

    fn optional(&self, field: &'static str) -> Result<Option<f64>, JournalError> {
        match self.text(field)? {
            "" => Ok(None),
            t => t
                .parse::<f64>()
                .map(Some)
                .map_err(|e| self.bad(field, format!("`{t}`: {e}"))),
        }
    }

    fn bad(&self, field: &'static str, why: String) -> JournalError {
        JournalError::Row {
            path: self.path.to_path_buf(),
            line: self.line,
            field,
            why,
        }
    }
}

/// Checks that a file's header is `expected`.
fn check_header(path: &Path, expected: &str) -> Result<(), JournalError> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| csv_error(path, e))?;
    let got = reader.headers().map_err(|e| csv_error(path, e))?;
    let got: Vec<&str> = got.iter().collect();
    let want: Vec<&str> = expected.split(',').collect();
    if got != want {
        return Err(JournalError::Row {
            path: path.to_path_buf(),
            line: 1,
            field: "(header)",
            why: format!("expected `{expected}`"),
        });
    }
    Ok(())
}

/// Reads the rows of a CSV file with this header, each by `parse`; a
/// missing file has none.
fn read<T>(
    path: &Path,
    header: &'static str,
    parse: impl Fn(&Row) -> Result<T, JournalError>,
) -> Result<Vec<T>, JournalError> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    check_header(path, header)?;
    let columns: Vec<&'static str> = header.split(',').collect();
    rows(path)?
        .iter()
        .map(|(line, rec)| {
            parse(&Row {
                path,
                line: *line,
                rec,
                columns: &columns,
            })
        })
        .collect()
}

/// One row of a TSPTW run's `tsptw_summary.csv`: a set × node count × solver.
#[derive(Debug, Clone, PartialEq)]
pub struct TsptwSummaryRow {
    /// The benchmark set.
    pub set: String,
    /// Nodes, the depot included.
    pub nodes: usize,
    /// The solver's label.
    pub solver: String,
    /// Instances of this set and size.
    pub instances: usize,
    /// The share with a feasible tour.
    pub feasible_share: f64,
    /// The mean gap to the best known in %, over the feasible tours.
    pub mean_gap_pct: Option<f64>,
    /// The median gap in %, over the feasible tours.
    pub median_gap_pct: Option<f64>,
    /// The share at the best known value.
    pub at_best_share: f64,
    /// The mean wall time (absent without timings).
    pub mean_wall_s: Option<f64>,
}

/// Reads a `tsptw_summary.csv`; a missing file is empty.
pub fn read_tsptw_summary(path: &Path) -> Result<Vec<TsptwSummaryRow>, JournalError> {
    read(path, TSPTW_SUMMARY_HEADER, |r| {
        Ok(TsptwSummaryRow {
            set: r.text("set")?.to_string(),
            nodes: r.parse("nodes")?,
            solver: r.text("solver")?.to_string(),
            instances: r.parse("instances")?,
            feasible_share: r.parse("feasible_share")?,
            mean_gap_pct: r.optional("mean_gap_pct")?,
            median_gap_pct: r.optional("median_gap_pct")?,
            at_best_share: r.parse("at_best_share")?,
            mean_wall_s: r.optional("mean_wall_s")?,
        })
    })
}

/// Reads the runs of a journal (or a `runs.csv`); a missing file is empty.
pub fn read_runs(path: &Path) -> Result<Vec<RunRecord>, JournalError> {
    read(path, RUNS_HEADER, |r| {
        let error = r.text("error")?;
        Ok(RunRecord {
            size: r.parse("size")?,
            trip: r.parse("trip")?,
            trip_seed: r.parse("trip_seed")?,
            solver: r.text("solver")?.to_string(),
            status: r.text("status")?.to_string(),
            objective: r.optional("objective")?.unwrap_or(f64::NAN),
            bound: r.optional("bound")?,
            iterations: r.parse("iterations")?,
            wall_s: r.optional("wall_s")?,
            verify_violations: r.parse("verify_violations")?,
            best: r.optional("best")?,
            best_proven: r.parse("best_proven")?,
            quality: r.optional("quality")?,
            offset: r.optional("offset")?.unwrap_or(0.0),
            quality_lb: r.optional("quality_lb")?,
            error: (!error.is_empty()).then(|| error.to_string()),
        })
    })
}

/// Reads the traces of a journal (or a `traces.csv`); a missing file is empty.
pub fn read_traces(path: &Path) -> Result<Vec<TracePoint>, JournalError> {
    read(path, TRACES_HEADER, |r| {
        Ok(TracePoint {
            size: r.parse("size")?,
            trip: r.parse("trip")?,
            solver: r.text("solver")?.to_string(),
            iteration: r.parse("iteration")?,
            elapsed_s: r.optional("elapsed_s")?,
            objective: r.parse("objective")?,
        })
    })
}

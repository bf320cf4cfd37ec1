//! Tables of a markdown file filled from result folders, so that no number
//! in it is typed by hand (`evplan bench --fill-tables FILE`).
//!
//! A table is written between two marker lines:
//!
//! ```text
//! <!-- table experiments/final mean_quality_lb mean_from=15 -->
//! (replaced: one row per size, one column per solver)
//! <!-- /table -->
//! ```
//!
//! The folder is relative to the markdown file and holds the `runs.csv` of
//! a finished run; the column is one of [`COLUMNS`]; `mean_from=N` adds a
//! row with the mean over the sizes ≥ N; `solvers=a|b|c` picks and orders
//! the columns (labels as in `runs.csv`; default: all, in their order);
//! `mean_only` leaves out the rows per size (with `mean_from`);
//! `paper=x|y|z` adds a last row "the paper" with these cells, one per
//! column, as written (the published numbers beside ours; `_` for a
//! space).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::journal::{JournalError, read_runs};
use super::{Stats, summarise};

/// The columns a table can show.
pub const COLUMNS: &[&str] = &[
    "mean_quality_lb",
    "median_quality_lb",
    "mean_quality",
    "feasible_share",
    "optimal_share",
    "best_share",
    "mean_wall_s",
    "max_wall_s",
    "mean_iterations",
];

/// Why the tables could not be filled.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A marker line is wrong.
    #[error("{path}, line {line}, field `{field}`: {why}")]
    Marker {
        /// The markdown file.
        path: PathBuf,
        /// The marker's line (from 1).
        line: usize,
        /// The part of the marker.
        field: &'static str,
        /// What is wrong.
        why: String,
    },
    /// A result file does not read.
    #[error(transparent)]
    Runs(#[from] JournalError),
}

/// One table marker.
struct Marker {
    dir: String,
    column: &'static str,
    mean_from: Option<usize>,
    solvers: Option<Vec<String>>,
    paper: Option<Vec<String>>,
    mean_only: bool,
}

/// A markdown file with its tables filled.
#[derive(Debug, Clone, PartialEq)]
pub struct Filled {
    /// The new text.
    pub text: String,
    /// The result folders the tables were filled from, each once, in order.
    pub folders: Vec<PathBuf>,
}

/// The text of `doc` (the file at `path`) with every table filled.
pub fn fill(path: &Path, doc: &str) -> Result<Filled, TableError> {
    let base = path.parent().unwrap_or(Path::new("."));
    let mut out = String::new();
    let mut folders: Vec<PathBuf> = Vec::new();
    let mut lines = doc.lines().enumerate();
    while let Some((i, line)) = lines.next() {
        out.push_str(line);
        out.push('\n');
        let Some(spec) = line
            .trim()
            .strip_prefix("<!-- table ")
            .and_then(|l| l.strip_suffix("-->"))
        else {
            continue;
        };
        let bad = |field, why: String| TableError::Marker {
            path: path.to_path_buf(),
            line: i + 1,
            field,
            why,
        };
        let marker = parse(spec).map_err(|(f, w)| bad(f, w))?;
        let closed = lines.by_ref().any(|(_, l)| l.trim() == "<!-- /table -->");
        if !closed {
            return Err(bad("(end)", "no `<!-- /table -->` line after it".into()));
        }
        let dir = base.join(&marker.dir);
        if !folders.contains(&dir) {
            folders.push(dir.clone());
        }
        out.push_str(&table(&dir, &marker).map_err(|e| match e {
            TableError::Runs(JournalError::Io { path: p, source }) => {
                bad("folder", format!("{}: {source}", p.display()))
            }
            other => other,
        })?);
        out.push_str("<!-- /table -->\n");
    }
    Ok(Filled { text: out, folders })
}

/// Parses `DIR COLUMN [mean_from=N] [mean_only] [solvers=a|b] [paper=x|y]`.
fn parse(spec: &str) -> Result<Marker, (&'static str, String)> {
    let mut words = spec.split_whitespace();
    let dir = words
        .next()
        .ok_or(("folder", "missing".to_string()))?
        .to_string();
    let column_word = words.next().ok_or(("column", "missing".to_string()))?;
    let column = COLUMNS.iter().find(|c| **c == column_word).ok_or((
        "column",
        format!("`{column_word}` is not one of {}", COLUMNS.join(", ")),
    ))?;
    let mut marker = Marker {
        dir,
        column,
        mean_from: None,
        solvers: None,
        paper: None,
        mean_only: false,
    };
    for w in words {
        if w == "mean_only" {
            marker.mean_only = true;
            continue;
        }
        match w.split_once('=') {
            Some(("mean_from", n)) => {
                marker.mean_from = Some(
                    n.parse()
                        .map_err(|_| ("mean_from", format!("`{n}` is not a size")))?,
                );
            }
            Some(("solvers", list)) => {
                marker.solvers = Some(list.split('|').map(str::to_string).collect());
            }
            Some(("paper", list)) => {
                marker.paper = Some(list.split('|').map(|c| c.replace('_', " ")).collect());
            }
            _ => {
                return Err((
                    "option",
                    format!("`{w}`: expected mean_from=N, solvers=a|b, paper=x|y or mean_only"),
                ));
            }
        }
    }
    if marker.mean_only && marker.mean_from.is_none() {
        return Err(("mean_only", "needs mean_from=N".into()));
    }
    if let Some(paper) = &marker.paper {
        let columns = marker.solvers.as_ref().map_or(0, Vec::len);
        if paper.len() != columns {
            return Err((
                "paper",
                format!(
                    "{} cells for {columns} columns (name the columns with solvers=a|b)",
                    paper.len()
                ),
            ));
        }
    }
    Ok(marker)
}

/// The value of a column of one summary row.
fn value(s: &Stats, column: &str) -> Option<f64> {
    match column {
        "mean_quality_lb" => Some(s.mean_quality_lb),
        "median_quality_lb" => Some(s.median_quality_lb),
        "mean_quality" => Some(s.mean_quality),
        "feasible_share" => Some(s.feasible_share),
        "optimal_share" => Some(s.optimal_share),
        "best_share" => Some(s.best_share),
        "mean_wall_s" => s.mean_wall_s,
        "max_wall_s" => s.max_wall_s,
        "mean_iterations" => Some(s.mean_iterations),
        _ => None,
    }
    .filter(|v| v.is_finite())
}

/// A value as the table shows it: shares and qualities in %.
fn shown(column: &str, v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(v) if column.ends_with("_s") => format!("{v:.3}"),
        Some(v) if column == "mean_iterations" => format!("{v:.0}"),
        Some(v) if column.ends_with("share") => format!("{:.0} %", 100.0 * v),
        Some(v) => format!("{:.2}", 100.0 * v),
    }
}

/// The markdown table of one marker.
fn table(dir: &Path, m: &Marker) -> Result<String, TableError> {
    let runs = read_runs(&dir.join("runs.csv"))?;
    let mut sizes: Vec<usize> = runs.iter().map(|r| r.size).collect();
    sizes.sort_unstable();
    sizes.dedup();
    let mut solvers: Vec<String> = Vec::new();
    for r in &runs {
        if !solvers.contains(&r.solver) {
            solvers.push(r.solver.clone());
        }
    }
    if let Some(pick) = &m.solvers {
        solvers = pick.clone();
    }
    let stats = summarise(&runs, &sizes, &solvers);
    let cell = |n: usize, s: &str| {
        stats
            .iter()
            .find(|t| t.size == n && t.solver == s)
            .and_then(|t| value(t, m.column))
    };
    let mut out = format!("| N | {} |\n|---|", solvers.join(" | "));
    out.push_str(&"---|".repeat(solvers.len()));
    out.push('\n');
    for &n in sizes.iter().filter(|_| !m.mean_only) {
        let cells: Vec<String> = solvers
            .iter()
            .map(|s| shown(m.column, cell(n, s)))
            .collect();
        let _ = writeln!(out, "| {n} | {} |", cells.join(" | "));
    }
    if let Some(from) = m.mean_from {
        let cells: Vec<String> = solvers
            .iter()
            .map(|s| {
                let v: Vec<f64> = sizes
                    .iter()
                    .filter(|&&n| n >= from)
                    .filter_map(|&n| cell(n, s))
                    .collect();
                shown(
                    m.column,
                    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64),
                )
            })
            .collect();
        let _ = writeln!(out, "| mean N ≥ {from} | {} |", cells.join(" | "));
    }
    if let Some(paper) = &m.paper {
        let _ = writeln!(out, "| the paper | {} |", paper.join(" | "));
    }
    Ok(out)
}

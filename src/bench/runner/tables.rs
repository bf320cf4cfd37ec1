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
//!
//! `rows=solvers` turns the table round for a sweep of many settings: one
//! row per solver, one column per size and a last column with the mean
//! (over the sizes ≥ `mean_from`, or all); `best=K` then keeps the K rows of
//! the highest mean, the solvers of `keep=a|b` after them (ranked apart:
//! e.g. a reference) and the row of the lowest mean, marked "worst".
//!
//! A folder of `evplan bench --tsptw` (a `tsptw_summary.csv`, no
//! `runs.csv`) gives one row per set and node count, with the number of
//! instances, and one column per solver; its columns are [`TSPTW_COLUMNS`].

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::journal::{JournalError, TsptwSummaryRow, read_runs, read_tsptw_summary};
use super::{Stats, summarise};

/// The columns a table can show.
pub const COLUMNS: &[&str] = &[
    "mean_quality_lb",
    "median_quality_lb",
    "mean_quality",
    "feasible_share",
    "optimal_share",
    "best_share",
    "best_proven_share",
    "mean_wall_s",
    "max_wall_s",
    "mean_iterations",
];

/// The columns of a TSPTW folder's table: the mean gap to the best known
/// in % with the feasible count ("1.84 (5/5)"), the median gap, the count
/// at the best known value, the mean wall time.
pub const TSPTW_COLUMNS: &[&str] = &["mean_gap_pct", "median_gap_pct", "at_best", "mean_wall_s"];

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
    column: String,
    mean_from: Option<usize>,
    solvers: Option<Vec<String>>,
    paper: Option<Vec<String>>,
    mean_only: bool,
    /// One row per solver (`rows=solvers`).
    by_solver: bool,
    /// With `by_solver`: the rows of the K highest means (of those not in
    /// `keep`), then `keep`, then the lowest.
    best: Option<usize>,
    keep: Vec<String>,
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
        let tsptw = !dir.join("runs.csv").exists() && dir.join("tsptw_summary.csv").exists();
        let columns = if tsptw { TSPTW_COLUMNS } else { COLUMNS };
        if !columns.contains(&marker.column.as_str()) {
            let kind = if tsptw {
                "a TSPTW folder"
            } else {
                "this folder"
            };
            return Err(bad(
                "column",
                format!(
                    "`{}` is not a column of {kind} ({})",
                    marker.column,
                    columns.join(", ")
                ),
            ));
        }
        if tsptw && (marker.mean_from.is_some() || marker.by_solver || marker.paper.is_some()) {
            return Err(bad("option", "a TSPTW table takes only solvers=a|b".into()));
        }
        let made = if tsptw {
            tsptw_table(&dir, &marker)
        } else {
            table(&dir, &marker)
        };
        out.push_str(&made.map_err(|e| match e {
            TableError::Runs(JournalError::Io { path: p, source }) => {
                bad("folder", format!("{}: {source}", p.display()))
            }
            other => other,
        })?);
        out.push_str("<!-- /table -->\n");
    }
    Ok(Filled { text: out, folders })
}

/// Parses `DIR COLUMN [mean_from=N] [mean_only] [solvers=a|b] [paper=x|y]
/// [rows=solvers] [best=K] [keep=a|b]`.
fn parse(spec: &str) -> Result<Marker, (&'static str, String)> {
    let mut words = spec.split_whitespace();
    let dir = words
        .next()
        .ok_or(("folder", "missing".to_string()))?
        .to_string();
    let column = words
        .next()
        .ok_or(("column", "missing".to_string()))?
        .to_string();
    let mut marker = Marker {
        dir,
        column,
        mean_from: None,
        solvers: None,
        paper: None,
        mean_only: false,
        by_solver: false,
        best: None,
        keep: Vec::new(),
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
            Some(("rows", "solvers")) => marker.by_solver = true,
            Some(("rows", other)) => {
                return Err((
                    "rows",
                    format!("`{other}`: the only choice is rows=solvers"),
                ));
            }
            Some(("best", k)) => {
                marker.best = Some(
                    k.parse()
                        .map_err(|_| ("best", format!("`{k}` is not a number of rows")))?,
                );
            }
            Some(("keep", list)) => marker.keep = list.split('|').map(str::to_string).collect(),
            _ => {
                return Err((
                    "option",
                    format!(
                        "`{w}`: expected mean_from=N, solvers=a|b, paper=x|y, mean_only, \
                         rows=solvers, best=K or keep=a|b"
                    ),
                ));
            }
        }
    }
    if marker.mean_only && marker.mean_from.is_none() {
        return Err(("mean_only", "needs mean_from=N".into()));
    }
    if marker.by_solver && (marker.mean_only || marker.paper.is_some()) {
        return Err((
            "rows",
            "rows=solvers goes with neither mean_only nor paper=".into(),
        ));
    }
    if (marker.best.is_some() || !marker.keep.is_empty()) && !marker.by_solver {
        return Err(("best", "best=K and keep= need rows=solvers".into()));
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
        "best_proven_share" => Some(s.best_proven_share),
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
            .and_then(|t| value(t, &m.column))
    };
    if m.by_solver {
        return Ok(by_solver(m, &sizes, &solvers, cell));
    }
    let mut out = format!("| N | {} |\n|---|", solvers.join(" | "));
    out.push_str(&"---|".repeat(solvers.len()));
    out.push('\n');
    for &n in sizes.iter().filter(|_| !m.mean_only) {
        let cells: Vec<String> = solvers
            .iter()
            .map(|s| shown(&m.column, cell(n, s)))
            .collect();
        let _ = writeln!(out, "| {n} | {} |", cells.join(" | "));
    }
    if let Some(from) = m.mean_from {
        let cells: Vec<String> = solvers
            .iter()
            .map(|s| shown(&m.column, mean_from(&sizes, from, s, &cell)))
            .collect();
        let _ = writeln!(out, "| mean N ≥ {from} | {} |", cells.join(" | "));
    }
    if let Some(paper) = &m.paper {
        let _ = writeln!(out, "| the paper | {} |", paper.join(" | "));
    }
    Ok(out)
}

/// The mean of some values (none of none).
fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The mean of a solver's cells over the sizes ≥ `from` (none of none).
fn mean_from(
    sizes: &[usize],
    from: usize,
    solver: &str,
    cell: &impl Fn(usize, &str) -> Option<f64>,
) -> Option<f64> {
    let v: Vec<f64> = sizes
        .iter()
        .filter(|&&n| n >= from)
        .filter_map(|&n| cell(n, solver))
        .collect();
    mean(&v)
}

/// The table turned round: one row per solver, a column per size and the mean.
fn by_solver(
    m: &Marker,
    sizes: &[usize],
    solvers: &[String],
    cell: impl Fn(usize, &str) -> Option<f64>,
) -> String {
    let from = m.mean_from.unwrap_or(0);
    let mut rows: Vec<(&str, Option<f64>)> = solvers
        .iter()
        .map(|s| (s.as_str(), mean_from(sizes, from, s, &cell)))
        .collect();
    if let Some(k) = m.best {
        // Highest mean first; a solver without one last.
        rows.sort_by(|a, b| match (a.1, b.1) {
            (Some(x), Some(y)) => y.total_cmp(&x),
            (x, y) => y.is_some().cmp(&x.is_some()),
        });
        let ranked = || rows.iter().filter(|r| !m.keep.iter().any(|s| s == r.0));
        let worst = ranked().rfind(|r| r.1.is_some()).copied();
        let mut picked: Vec<(String, Option<f64>)> =
            ranked().take(k).map(|&(s, v)| (s.to_string(), v)).collect();
        for s in &m.keep {
            if !picked.iter().any(|p| p.0 == *s) {
                let v = rows.iter().find(|r| r.0 == s.as_str()).and_then(|r| r.1);
                picked.push((s.clone(), v));
            }
        }
        if let Some((s, v)) = worst
            && !picked.iter().any(|p| p.0 == s)
        {
            picked.push((format!("worst: {s}"), v));
        }
        return solver_rows(m, sizes, &picked, &cell);
    }
    let all: Vec<(String, Option<f64>)> = rows.iter().map(|&(s, v)| (s.to_string(), v)).collect();
    solver_rows(m, sizes, &all, &cell)
}

/// The rows of a table turned round (a row label may carry "worst: ").
fn solver_rows(
    m: &Marker,
    sizes: &[usize],
    rows: &[(String, Option<f64>)],
    cell: &impl Fn(usize, &str) -> Option<f64>,
) -> String {
    let mean_label = match m.mean_from {
        Some(n) => format!("mean N ≥ {n}"),
        None => "mean".into(),
    };
    let heads: Vec<String> = sizes.iter().map(|n| format!("N = {n}")).collect();
    let mut out = format!("| solver | {} | {mean_label} |\n|---|", heads.join(" | "));
    out.push_str(&"---|".repeat(sizes.len() + 1));
    out.push('\n');
    for (label, v) in rows {
        let solver = label.strip_prefix("worst: ").unwrap_or(label);
        let cells: Vec<String> = sizes
            .iter()
            .map(|&n| shown(&m.column, cell(n, solver)))
            .collect();
        let _ = writeln!(
            out,
            "| {label} | {} | {} |",
            cells.join(" | "),
            shown(&m.column, *v)
        );
    }
    out
}

/// The table of a TSPTW folder: a row per set and node count, a column per solver.
fn tsptw_table(dir: &Path, m: &Marker) -> Result<String, TableError> {
    let rows = read_tsptw_summary(&dir.join("tsptw_summary.csv"))?;
    let mut keys: Vec<(&str, usize)> = Vec::new();
    let mut solvers: Vec<String> = Vec::new();
    for r in &rows {
        if !keys.contains(&(r.set.as_str(), r.nodes)) {
            keys.push((r.set.as_str(), r.nodes));
        }
        if !solvers.contains(&r.solver) {
            solvers.push(r.solver.clone());
        }
    }
    if let Some(pick) = &m.solvers {
        solvers = pick.clone();
    }
    let one_set = keys.iter().all(|k| k.0 == keys[0].0);
    let mut out = format!(
        "| {} | instances | {} |\n|---|---|",
        if one_set { "nodes" } else { "set, nodes" },
        solvers.join(" | ")
    );
    out.push_str(&"---|".repeat(solvers.len()));
    out.push('\n');
    for &(set, nodes) in &keys {
        let find = |s: &str| {
            rows.iter()
                .find(|r| r.set == set && r.nodes == nodes && r.solver == s)
        };
        let instances = solvers
            .iter()
            .find_map(|s| find(s))
            .map_or(0, |r| r.instances);
        let cells: Vec<String> = solvers
            .iter()
            .map(|s| find(s).map_or("–".into(), |r| tsptw_cell(r, &m.column)))
            .collect();
        let label = if one_set {
            nodes.to_string()
        } else {
            format!("{set} {nodes}")
        };
        let _ = writeln!(out, "| {label} | {instances} | {} |", cells.join(" | "));
    }
    Ok(out)
}

/// One cell of a TSPTW table.
fn tsptw_cell(r: &TsptwSummaryRow, column: &str) -> String {
    let count = |share: f64| format!("{}/{}", (share * r.instances as f64).round(), r.instances);
    let gap = |v: Option<f64>| v.map_or("–".into(), |v| format!("{v:.2}"));
    match column {
        "mean_gap_pct" => format!("{} ({})", gap(r.mean_gap_pct), count(r.feasible_share)),
        "median_gap_pct" => gap(r.median_gap_pct),
        "at_best" => count(r.at_best_share),
        _ => r.mean_wall_s.map_or("–".into(), |v| format!("{v:.3}")),
    }
}

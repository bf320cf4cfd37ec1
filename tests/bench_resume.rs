//! `evplan bench` split and interrupted: shards merged give the same files
//! as one whole run; a run cut short and resumed gives them too; a resume
//! with another command, or a merge with a shard missing, is refused with
//! the file and field; `meta.toml` names the commit.

use std::path::Path;
use std::process::{Command, Output};

/// The same small ensemble every time (iteration budgets: deterministic).
const RUN: &[&str] = &[
    "bench",
    "--sizes",
    "6,12",
    "--trips",
    "4",
    "--iterations",
    "30",
    "--solvers",
    "bfd,tabu",
    "--no-timings",
    "--no-charts",
    "--quiet",
    "--threads",
    "2",
];

fn evplan(args: &[&str], extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_evplan"))
        .args(args)
        .args(extra)
        .output()
        .expect("evplan runs")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn out(dir: &Path) -> &str {
    dir.to_str().expect("utf-8 path")
}

#[test]
fn shards_merged_and_a_resumed_run_equal_the_whole_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let whole = tmp.path().join("whole");
    ok(&evplan(RUN, &["--out", out(&whole)]));
    let runs = read(&whole, "runs.csv");
    assert_eq!(runs.lines().count(), 1 + 2 * 4 * 2, "{runs}");
    let curves = read(&whole, "curves.csv");
    assert!(curves.lines().any(|l| l.contains(",tabu,all,")), "{curves}");

    let meta = read(&whole, "meta.toml");
    let commit = meta
        .lines()
        .find_map(|l| l.strip_prefix("commit = "))
        .expect("a commit line")
        .trim_matches('"');
    assert!(
        commit == "unknown"
            || (commit.len() == 40 && commit.chars().all(|c| c.is_ascii_hexdigit())),
        "{meta}"
    );

    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    ok(&evplan(RUN, &["--shard", "1/2", "--out", out(&a)]));
    ok(&evplan(RUN, &["--shard", "2/2", "--out", out(&b)]));
    assert!(read(&a, "meta.toml").contains("shard = \"1/2\""));
    let merged = tmp.path().join("merged");
    let both = format!("{},{}", out(&a), out(&b));
    ok(&evplan(RUN, &["--merge", &both, "--out", out(&merged)]));
    assert_eq!(read(&merged, "runs.csv"), runs);
    assert_eq!(read(&merged, "curves.csv"), curves);
    assert_eq!(read(&merged, "traces.csv"), read(&whole, "traces.csv"));

    // Cut the journal after its first trip (two solvers), as an interrupted
    // run leaves it; the traces of the later trips stay behind.
    let cut = tmp.path().join("cut");
    ok(&evplan(RUN, &["--out", out(&cut)]));
    let journal = read(&cut, "runs.journal.csv");
    let kept: Vec<&str> = journal.lines().take(3).collect();
    std::fs::write(cut.join("runs.journal.csv"), kept.join("\n") + "\n").expect("cut");
    ok(&evplan(RUN, &["--out", out(&cut), "--resume"]));
    assert_eq!(read(&cut, "runs.csv"), runs);
    assert_eq!(read(&cut, "traces.csv"), read(&whole, "traces.csv"));
}

#[test]
fn a_resume_of_another_run_and_a_merge_with_a_shard_missing_are_refused() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path().join("run");
    ok(&evplan(RUN, &["--shard", "1/2", "--out", out(&dir)]));
    let other = evplan(
        RUN,
        &[
            "--shard",
            "1/2",
            "--seed",
            "9",
            "--out",
            out(&dir),
            "--resume",
        ],
    );
    assert_eq!(other.status.code(), Some(2));
    let err = String::from_utf8_lossy(&other.stderr);
    assert!(
        err.contains("meta.toml") && err.contains("`config`"),
        "{err}"
    );

    let merged = tmp.path().join("merged");
    let o = evplan(RUN, &["--merge", out(&dir), "--out", out(&merged)]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("missing: 2/2"), "{err}");

    let fresh = tmp.path().join("fresh");
    let o = evplan(RUN, &["--out", out(&fresh), "--resume"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no run to go on with"));
}

#[test]
fn tables_are_filled_from_the_result_folders_and_bad_markers_named() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let run = tmp.path().join("res/run");
    ok(&evplan(RUN, &["--out", out(&run)]));
    let doc = tmp.path().join("doc.md");
    std::fs::write(
        &doc,
        "# Results\n\n<!-- table res/run mean_quality_lb mean_from=12 -->\nold numbers\n<!-- /table -->\nafter\n",
    )
    .expect("doc");
    ok(&evplan(&["bench", "--fill-tables", out(&doc)], &[]));
    let text = read(tmp.path(), "doc.md");
    assert!(text.contains("| N | bfd | tabu |"), "{text}");
    assert!(!text.contains("old numbers") && text.ends_with("<!-- /table -->\nafter\n"));
    // Each cell is the summary's mean q_lb in %.
    let summary = read(&run, "summary.csv");
    let q_lb = |size: &str, solver: &str| -> f64 {
        let row = summary
            .lines()
            .find(|l| l.starts_with(&format!("{size},{solver},")))
            .expect("a summary row");
        row.split(',')
            .nth(10)
            .expect("mean_quality_lb")
            .parse()
            .expect("a number")
    };
    let row12 = format!(
        "| 12 | {:.2} | {:.2} |",
        100.0 * q_lb("12", "bfd"),
        100.0 * q_lb("12", "tabu")
    );
    assert!(text.contains(&row12), "{row12}\n{text}");
    assert!(text.contains("| mean N ≥ 12 |"), "{text}");
    // Filling again changes nothing.
    ok(&evplan(&["bench", "--fill-tables", out(&doc)], &[]));
    assert_eq!(read(tmp.path(), "doc.md"), text);

    // The paper's cells, as written, in a last row; their count must match.
    std::fs::write(
        &doc,
        "<!-- table res/run mean_quality_lb mean_from=6 mean_only solvers=tabu|bfd paper=≈_99|– -->\n<!-- /table -->\n",
    )
    .expect("doc");
    ok(&evplan(&["bench", "--fill-tables", out(&doc)], &[]));
    let text = read(tmp.path(), "doc.md");
    assert!(
        text.contains("| N | tabu | bfd |\n|---|---|---|\n| mean N ≥ 6 |"),
        "{text}"
    );
    assert!(
        text.contains("| the paper | ≈ 99 | – |\n<!-- /table -->"),
        "{text}"
    );
    std::fs::write(
        &doc,
        "<!-- table res/run mean_quality_lb paper=99 -->\n<!-- /table -->\n",
    )
    .expect("doc");
    let o = evplan(&["bench", "--fill-tables", out(&doc)], &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("line 1, field `paper`"), "{err}");

    std::fs::write(&doc, "x\n<!-- table res/run mean_q -->\n<!-- /table -->\n").expect("doc");
    let o = evplan(&["bench", "--fill-tables", out(&doc)], &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("line 2, field `column`"), "{err}");
}

#[test]
fn a_settings_sweep_table_ranks_its_rows_and_a_tsptw_table_reads_its_summary() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let run = tmp.path().join("run");
    ok(&evplan(RUN, &["--out", out(&run)]));
    let summary = read(&run, "summary.csv");
    let mean = |solver: &str| -> f64 {
        let v: Vec<f64> = summary
            .lines()
            .filter(|l| l.split(',').nth(1) == Some(solver))
            .map(|l| {
                l.split(',')
                    .nth(10)
                    .expect("q_lb")
                    .parse()
                    .expect("a number")
            })
            .collect();
        100.0 * v.iter().sum::<f64>() / v.len() as f64
    };
    let (hi, lo) = if mean("tabu") >= mean("bfd") {
        ("tabu", "bfd")
    } else {
        ("bfd", "tabu")
    };
    let doc = tmp.path().join("doc.md");
    std::fs::write(
        &doc,
        "<!-- table run mean_quality_lb rows=solvers best=1 -->\n<!-- /table -->\n",
    )
    .expect("doc");
    ok(&evplan(&["bench", "--fill-tables", out(&doc)], &[]));
    let text = read(tmp.path(), "doc.md");
    let head = "| solver | N = 6 | N = 12 | mean |\n|---|---|---|---|\n";
    assert!(text.contains(head), "{text}");
    let first = format!("{head}| {hi} | ");
    assert!(text.contains(&first), "{first}\n{text}");
    let last = format!("| worst: {lo} | ");
    assert!(text.contains(&last), "{last}\n{text}");
    assert!(
        text.contains(&format!("| {:.2} |\n<!-- /table -->", mean(lo))),
        "{text}"
    );
    std::fs::write(
        &doc,
        "<!-- table run mean_quality_lb best=2 -->\n<!-- /table -->\n",
    )
    .expect("doc");
    let o = evplan(&["bench", "--fill-tables", out(&doc)], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 1, field `best`"));

    // A TSPTW folder: a row per node count, the gap with the feasible count.
    let tsptw = tmp.path().join("tsptw");
    std::fs::create_dir_all(&tsptw).expect("dir");
    std::fs::write(
        tsptw.join("tsptw_summary.csv"),
        "set,nodes,solver,instances,feasible_share,mean_gap_pct,median_gap_pct,at_best_share,mean_wall_s,verify_failures\n\
         dumas,21,bfd,5,0.8000,10.457,5.512,0.2000,0.0001,0\n\
         dumas,21,alns,5,1.0000,0.000,0.000,1.0000,0.7829,0\n",
    )
    .expect("summary");
    std::fs::write(
        &doc,
        "<!-- table tsptw mean_gap_pct solvers=alns|bfd -->\n<!-- /table -->\n<!-- table tsptw at_best -->\n<!-- /table -->\n",
    )
    .expect("doc");
    ok(&evplan(&["bench", "--fill-tables", out(&doc)], &[]));
    let text = read(tmp.path(), "doc.md");
    assert!(
        text.contains("| nodes | instances | alns | bfd |\n|---|---|---|---|\n| 21 | 5 | 0.00 (5/5) | 10.46 (4/5) |"),
        "{text}"
    );
    assert!(text.contains("| 21 | 5 | 1/5 | 5/5 |"), "{text}");
    std::fs::write(
        &doc,
        "<!-- table tsptw mean_quality_lb -->\n<!-- /table -->\n",
    )
    .expect("doc");
    let o = evplan(&["bench", "--fill-tables", out(&doc)], &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("line 1, field `column`") && err.contains("TSPTW"),
        "{err}"
    );
}

/// `meta.toml` with one line changed (the line must be there).
fn edit_meta(dir: &Path, from: &str, to: &str) {
    let meta = read(dir, "meta.toml");
    assert!(meta.contains(from), "{from} in {meta}");
    std::fs::write(dir.join("meta.toml"), meta.replacen(from, to, 1)).expect("meta.toml");
}

#[test]
fn a_resume_goes_on_across_commits_with_the_same_code_and_refuses_other_code() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let whole = tmp.path().join("whole");
    ok(&evplan(RUN, &["--out", out(&whole)]));
    let meta = read(&whole, "meta.toml");
    if meta.contains("commit = \"unknown\"") {
        // Built outside a git checkout: no code is recorded, nothing to test.
        return;
    }
    let solve = meta
        .lines()
        .find(|l| l.starts_with("\"src/solve\" = "))
        .unwrap_or_else(|| panic!("the code of src/solve in {meta}"))
        .to_string();

    // An interrupted run made at another commit of the same code goes on,
    // keeps its commit and lists the one that went on with it.
    let cut = tmp.path().join("cut");
    ok(&evplan(RUN, &["--out", out(&cut)]));
    let journal = read(&cut, "runs.journal.csv");
    let kept: Vec<&str> = journal.lines().take(3).collect();
    std::fs::write(cut.join("runs.journal.csv"), kept.join("\n") + "\n").expect("cut");
    let older = format!("commit = \"{}\"", "a".repeat(40));
    let commit_line = meta
        .lines()
        .find(|l| l.starts_with("commit = "))
        .expect("a commit line")
        .to_string();
    edit_meta(&cut, &commit_line, &older);
    ok(&evplan(RUN, &["--out", out(&cut), "--resume"]));
    assert_eq!(read(&cut, "runs.csv"), read(&whole, "runs.csv"));
    let after = read(&cut, "meta.toml");
    assert!(after.contains(&older), "{after}");
    assert!(after.contains("resumed = ["), "{after}");

    // Made from other solver code: refused naming the field and the path;
    // with --resume-if-same it starts afresh and gives the whole run.
    let other = tmp.path().join("other");
    ok(&evplan(RUN, &["--out", out(&other)]));
    edit_meta(
        &other,
        &solve,
        "\"src/solve\" = \"0000000000000000000000000000000000000000\"",
    );
    let o = evplan(RUN, &["--out", out(&other), "--resume"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("meta.toml") && err.contains("`code`") && err.contains("src/solve"),
        "{err}"
    );
    let o = evplan(RUN, &["--out", out(&other), "--resume-if-same"]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stderr).contains("starting afresh"));
    assert_eq!(read(&other, "runs.csv"), read(&whole, "runs.csv"));
    assert!(read(&other, "meta.toml").contains(&solve));

    // The tables note a folder made from other code.
    edit_meta(
        &other,
        &solve,
        "\"src/solve\" = \"0000000000000000000000000000000000000000\"",
    );
    let doc = tmp.path().join("doc.md");
    std::fs::write(
        &doc,
        "<!-- table other mean_quality_lb -->\n<!-- /table -->\n",
    )
    .expect("doc");
    let o = evplan(&["bench", "--fill-tables", out(&doc)], &[]);
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("made from other code") && err.contains("src/solve"),
        "{err}"
    );
}

/// The runs.csv rows of a folder as (size, trip, solver, objective, best,
/// best_proven, quality).
fn scored(dir: &Path) -> Vec<(String, String, String, f64, f64, String, f64)> {
    let runs = read(dir, "runs.csv");
    let mut lines = runs.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (size, trip, solver) = (col("size"), col("trip"), col("solver"));
    let (objective, best, proven, quality) = (
        col("objective"),
        col("best"),
        col("best_proven"),
        col("quality"),
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let num = |i: usize| f[i].parse::<f64>().unwrap_or_else(|_| panic!("{l}"));
            (
                f[size].to_string(),
                f[trip].to_string(),
                f[solver].to_string(),
                num(objective),
                num(best),
                f[proven].to_string(),
                num(quality),
            )
        })
        .collect()
}

#[test]
fn a_run_scored_against_reference_folders_takes_their_best_and_their_proofs() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let short = tmp.path().join("short");
    let long = tmp.path().join("long");
    let run = |solvers: &str, dir: &Path, extra: &[&str]| {
        let mut args: Vec<&str> = RUN.to_vec();
        let at = args
            .iter()
            .position(|a| *a == "--solvers")
            .expect("--solvers")
            + 1;
        args[at] = solvers;
        evplan(&args, &[&["--out", out(dir)], extra].concat())
    };
    ok(&run("bfd", &short, &[]));
    if read(&short, "meta.toml").contains("commit = \"unknown\"") {
        // Built outside a git checkout: no code to resume by, nothing to test.
        return;
    }
    ok(&run("tabu:iterations=300,mip:max_n=6", &long, &[]));
    let alone = scored(&short);
    assert!(
        alone.iter().all(|r| r.6 == 1.0),
        "bfd alone is its own best"
    );

    // Scored against the longer runs: every trip's best known is the
    // better of the two folders', proven where the MIP proved it.
    ok(&run(
        "bfd",
        &short,
        &["--resume", "--reference", out(&long)],
    ));
    let against = scored(&short);
    let reference = scored(&long);
    assert_eq!(against.len(), alone.len());
    let mut lower = 0;
    for r in &against {
        let theirs = reference
            .iter()
            .filter(|l| (&l.0, &l.1) == (&r.0, &r.1))
            .map(|l| l.3)
            .fold(f64::INFINITY, f64::min);
        let best = r.3.min(theirs);
        assert!(
            (r.4 - best).abs() <= 1e-9 * best.abs().max(1.0),
            "{r:?} vs {best}"
        );
        assert_eq!(r.5, if r.0 == "6" { "true" } else { "false" }, "{r:?}");
        if r.4 < r.3 - 1e-9 {
            lower += 1;
            assert!(r.6 < 1.0, "{r:?}");
        }
    }
    assert!(lower > 0, "tabu beats bfd on some trip: {against:?}");
    let meta = read(&short, "meta.toml");
    assert!(meta.contains("reference = ["), "{meta}");
    let summary = read(&short, "summary.csv");
    let header: Vec<&str> = summary.lines().next().expect("header").split(',').collect();
    let at = header
        .iter()
        .position(|h| *h == "best_proven_share")
        .expect("best_proven_share");
    let shares: Vec<&str> = summary
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(at).expect("a share"))
        .collect();
    assert_eq!(shares, ["1.0000", "0.0000"], "{summary}");

    // A reference of other trips (as many days) is refused naming the file
    // and the field.
    let other = tmp.path().join("other");
    ok(&run("bfd", &other, &["--days", "2"]));
    let o = run("bfd", &short, &["--reference", out(&other)]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("meta.toml") && err.contains("`config`") && err.contains("days"),
        "{err}"
    );
}

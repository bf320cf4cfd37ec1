//! A small run of `scripts/experiments.sh` (what `make experiments` runs):
//! one trip of 6 events per experiment (and the 21-node TSPTW instances), every folder gets its files and a
//! `meta.toml`, the tables of the document are filled, and running it again
//! resumes each folder (nothing is run twice, the files stay the same).

use std::path::Path;
use std::process::Command;

fn smoke(out: &Path, doc: &Path) -> String {
    let o = Command::new("bash")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/experiments.sh"))
        .env("EVPLAN", env!("CARGO_BIN_EXE_evplan"))
        .env("TRIPS", "1")
        .env("SIZES", "6")
        .env("ITERATIONS", "5")
        .env("WALL", "0.2")
        .env("THREADS", "1")
        .env("TSPTW_MAX_NODES", "21")
        .env("OUT", out)
        .env("DOC", doc)
        .output()
        .expect("bash runs");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.status.success(), "{text}");
    text
}

#[test]
fn the_experiments_script_runs_every_experiment_fills_the_tables_and_resumes() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("experiments");
    let doc = tmp.path().join("experiments.md");
    std::fs::write(
        &doc,
        "<!-- table experiments/final mean_quality_lb -->\n<!-- /table -->\n",
    )
    .expect("doc");
    smoke(&out, &doc);
    let names = [
        "tenure",
        "dod",
        "repair",
        "colony",
        "aco-grid",
        "final",
        "final-0.2s",
    ];
    for name in names {
        let dir = out.join(name);
        for file in ["meta.toml", "runs.csv", "summary.csv", "curves.csv"] {
            assert!(dir.join(file).exists(), "{name}/{file}");
        }
    }
    // The TSPTW run, where the benchmark folder is beside the checkout.
    let tsptw = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/tsptw");
    if tsptw.is_dir() {
        for file in ["meta.toml", "tsptw_runs.csv", "tsptw_summary.csv"] {
            assert!(out.join("tsptw").join(file).exists(), "tsptw/{file}");
        }
        let summary =
            std::fs::read_to_string(out.join("tsptw/tsptw_summary.csv")).expect("summary");
        assert!(
            summary.lines().any(|l| l.starts_with("dumas,21,alns,")),
            "{summary}"
        );
    }
    let table = std::fs::read_to_string(&doc).expect("doc");
    assert!(
        table.contains("| N | mip:time=15:max_n=30 | bfd |"),
        "{table}"
    );
    assert!(table.contains("| 6 | "), "{table}");
    // Each view of Fig. 5 is scored against the others too, each sweep
    // against the views.
    for (view, other) in [
        ("final", "final-0.2s"),
        ("final-0.2s", "final"),
        ("tenure", "final"),
        ("aco-grid", "final-0.2s"),
    ] {
        let meta = std::fs::read_to_string(out.join(view).join("meta.toml")).expect("meta");
        let reference = meta
            .lines()
            .find(|l| l.starts_with("reference = "))
            .unwrap_or_else(|| panic!("{view}: no reference in {meta}"));
        assert!(
            reference.contains(&format!("{other}\"")),
            "{view}: {reference}"
        );
    }
    let runs = std::fs::read_to_string(out.join("final/runs.csv")).expect("runs");

    let again = smoke(&out, &doc);
    assert!(again.contains("--resume"), "{again}");
    assert_eq!(
        std::fs::read_to_string(out.join("final/runs.csv")).expect("runs"),
        runs
    );
}

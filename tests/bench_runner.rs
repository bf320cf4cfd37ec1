//! `evplan bench`: a tiny ensemble gives the same CSV on 1 and 2 threads;
//! quality and the summary; charts are written; the TSPTW loader reads a
//! Dumas instance, its best tour is feasible in evplan with distance = the
//! best-known value, and BFD's distance equals the tour length recomputed
//! from the matrix.

use std::path::PathBuf;

use evplan::bench::chart::write_bench_charts;
use evplan::bench::runner::tsptw_run::{TsptwConfig, run_tsptw, tsptw_summary_csv};
use evplan::bench::runner::{BenchConfig, SolverSpec, run, runs_csv, summarise, summary_csv};
use evplan::bench::tsptw::{Tsptw, node_of, read_best_known};
use evplan::eval::{PlanMeta, Stop, to_plan};
use evplan::solve::{self, Context, NoProgress, StopRule};
use evplan::verify::verify;

fn tiny(threads: usize, solvers: &[&str]) -> BenchConfig {
    BenchConfig {
        sizes: vec![6, 12],
        trips: 2,
        days: 0,
        solvers: solvers
            .iter()
            .map(|s| s.parse::<SolverSpec>().expect("spec"))
            .collect(),
        stop: StopRule::iterations(20),
        seed: 7,
        threads: Some(threads),
        timings: false,
        shard: None,
    }
}

fn tsptw_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/tsptw")
}

#[test]
fn same_csv_on_one_and_two_threads() {
    let one = run(&tiny(1, &["bfd"]), &|| {}).expect("runs");
    let two = run(&tiny(2, &["bfd"]), &|| {}).expect("runs");
    assert_eq!(one.len(), 4);
    assert_eq!(runs_csv(&one), runs_csv(&two));
    let labels = vec!["bfd".to_string()];
    let (s1, s2) = (
        summarise(&one, &[6, 12], &labels),
        summarise(&two, &[6, 12], &labels),
    );
    assert_eq!(summary_csv(&s1), summary_csv(&s2));
    assert!(
        !runs_csv(&one).contains("0.0000,0,"),
        "wall times are blank without timings"
    );
}

#[test]
fn every_plan_is_verified_and_scored() {
    let runs = run(&tiny(2, &["bfd", "bfd"]), &|| {}).expect("runs");
    assert_eq!(runs.len(), 8);
    for r in &runs {
        assert_eq!(r.verify_violations, 0, "{r:?}");
        assert!(
            r.feasible(),
            "generated trips are feasible for BFD here: {r:?}"
        );
        // The same solver twice: both reach the best known.
        assert_eq!(r.quality, Some(1.0));
        assert!(r.best.is_some());
    }
    let stats = summarise(&runs, &[6, 12], &["bfd".to_string()]);
    assert_eq!(stats.len(), 2);
    assert_eq!(stats[0].runs, 4);
    assert_eq!(stats[0].feasible_share, 1.0);
    assert_eq!(stats[0].mean_quality, 1.0);
    assert!(stats[0].mean_wall_s.is_none());
}

#[test]
fn charts_are_written() {
    let mut config = tiny(1, &["bfd"]);
    config.timings = true;
    let runs = run(&config, &|| {}).expect("runs");
    let stats = summarise(&runs, &config.sizes, &["bfd".to_string()]);
    let dir = tempfile::tempdir().expect("tempdir");
    let files = write_bench_charts(dir.path(), "test", &stats).expect("charts");
    assert_eq!(files.len(), 6);
    for f in files {
        let len = std::fs::metadata(&f).expect("written").len();
        assert!(len > 1000, "{} is {len} bytes", f.display());
    }
}

#[test]
fn bad_specs_are_refused_before_running() {
    assert!(run(&tiny(1, &["nosuch"]), &|| {}).is_err());
    assert!(run(&tiny(1, &["bfd:tenure=n"]), &|| {}).is_err());
}

#[test]
fn tsptw_best_tour_is_feasible_with_the_best_known_length() {
    let dir = tsptw_dir();
    let t = Tsptw::read(&dir.join("dumas/n20w20.001.tsptw")).expect("reads");
    assert_eq!(t.nodes(), 21);
    // The LKH-3 tour of the benchmark folder (1 17 10 ... 15), length 378.
    let tour = [
        17, 10, 20, 18, 19, 11, 6, 16, 2, 12, 13, 7, 14, 8, 3, 5, 9, 21, 4, 15,
    ];
    let customers: Vec<usize> = tour.iter().map(|k| k - 1).collect();
    assert_eq!(t.tour_length(&customers), 378.0);
    let best = read_best_known(&dir.join("best_known.csv")).expect("table");
    let row = best
        .iter()
        .find(|b| b.instance == "n20w20.001")
        .expect("row");
    assert_eq!(row.best_known, 378.0);
    // As an evplan route: feasible, distance 378, and the verifier agrees.
    let trip = t.to_trip();
    let inst = solve::prepare(&trip).expect("compiles");
    let route: Vec<Stop> = customers
        .iter()
        .map(|&c| Stop::new(c - 1, inst.events[c - 1].cands[0]))
        .collect();
    let meta = PlanMeta {
        solver: "lkh3".into(),
        optimal: false,
        bound: None,
        seed: 0,
        iterations: 0,
        wall_s: 0.0,
    };
    let plan = to_plan(&inst, &route, &meta);
    assert_eq!(plan.status, "feasible", "{:?}", plan.diagnostics);
    assert!((plan.components.distance_km - 378.0).abs() < 1e-9);
    let report = verify(&trip, &plan);
    assert!(report.is_ok(), "{report}");
}

#[test]
fn tsptw_bfd_distance_is_the_tour_length() {
    let dir = tsptw_dir();
    let t = Tsptw::read(&dir.join("dumas/n20w20.001.tsptw")).expect("reads");
    let trip = t.to_trip();
    let inst = solve::prepare(&trip).expect("compiles");
    let bfd = solve::by_name("bfd").expect("bfd");
    let mut ctx = Context::new(StopRule::iterations(1), 1, &NoProgress);
    let sol = bfd.solve(&inst, &mut ctx);
    let meta = PlanMeta {
        solver: "bfd".into(),
        optimal: false,
        bound: None,
        seed: 1,
        iterations: 1,
        wall_s: 0.0,
    };
    let plan = to_plan(&inst, &sol.route, &meta);
    let order: Vec<usize> = plan
        .stops
        .iter()
        .map(|s| node_of(&s.event).expect("customer id"))
        .collect();
    assert_eq!(order.len(), 20);
    assert!((plan.components.distance_km - t.tour_length(&order)).abs() < 1e-9);
    assert!((sol.cost.distance_km - t.tour_length(&order)).abs() < 1e-9);
}

#[test]
fn tsptw_run_reports_gaps() {
    let config = TsptwConfig {
        peer: None,
        min_nodes: None,
        dir: tsptw_dir(),
        sets: vec!["dumas".into()],
        max_nodes: Some(21),
        per_class: Some(1),
        solvers: vec!["bfd".parse().expect("spec")],
        stop: StopRule::iterations(1),
        seed: 1,
        threads: Some(1),
        timings: false,
    };
    let records = run_tsptw(&config, &|| {}).expect("runs");
    // n20w20, n20w40, n20w60, n20w80, n20w100: the first instance of each.
    assert_eq!(records.len(), 5);
    for r in &records {
        assert_eq!(r.verify_violations, 0, "{r:?}");
        if let Some(g) = r.gap {
            assert!(g >= -1e-9, "no tour beats the proven optimum: {r:?}");
            assert!((r.distance - r.tour_length).abs() < 1e-9, "{r:?}");
        }
    }
    let summary = tsptw_summary_csv(&records);
    assert!(
        summary
            .lines()
            .nth(1)
            .is_some_and(|l| l.starts_with("dumas,21,bfd,5,")),
        "{summary}"
    );
}

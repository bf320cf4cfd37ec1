//! The root column generation of `exact` alone on the bench's generated
//! trips, deterministic (no upper bound, no listing, one thread, at most 60
//! rounds): rounds, labels, columns, bound and wall time per trip. A change
//! to pricing that keeps its results must print the same lines but the
//! times (docs/benchmarks.md, "Pricing by cost-ordered buckets").
//!
//! `cargo run --release --example root_pricing [SEED...]` (default: the
//! 30-event trips 1030000-1030009 and the 45-event 1045000-1045004).

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use evplan::bench::generate::{GenParams, generate};
use evplan::solve::exact::{CgOptions, root};
use evplan::solve::{bfd, prepare};

fn main() {
    let asked: Vec<u64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let seeds: Vec<u64> = if asked.is_empty() {
        (0..10)
            .map(|i| 1_030_000 + i)
            .chain((0..5).map(|i| 1_045_000 + i))
            .collect()
    } else {
        asked
    };
    let mut total = 0.0;
    for seed in seeds {
        // The bench's trips: `evplan generate --events n --seed 10^6 + n·10^3 + i`.
        let events = ((seed / 1000) % 1000) as usize;
        let inst = match prepare(&generate(&GenParams::new(events, 0, seed))) {
            Ok(inst) => inst,
            Err(e) => {
                eprintln!("{seed}: {e}");
                continue;
            }
        };
        let opts = CgOptions {
            enumerate: 0,
            max_rounds: 60,
            ..CgOptions::default()
        };
        let t = Instant::now();
        let out = root(
            &inst,
            &bfd::bfd_route(&inst),
            None,
            &opts,
            &AtomicBool::new(false),
        );
        let s = t.elapsed().as_secs_f64();
        total += s;
        let bound = out.bound.map_or("none".into(), |b| format!("{b:.9}"));
        println!(
            "{seed}: {events} events, rounds {}, labels {}, columns {}, bound {bound}, converged {}, {s:.2} s",
            out.rounds, out.labels, out.columns, out.converged
        );
    }
    println!("total {total:.2} s");
}

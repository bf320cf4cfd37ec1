//! Evaluator speed: full evaluations of a 120-event route per second, and
//! the greedy charging planner on the same route, without and with
//! charging curves (docs/benchmarks.md).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{evaluate, plan_charging, simulate};
use evplan::model::CurvePoint;
use evplan::solve::{bfd::bfd_route, prepare};

fn bench_eval(c: &mut Criterion) {
    for (n, curved) in [(30usize, false), (120, false), (30, true), (120, true)] {
        let mut trip = generate(&GenParams::new(n, 5, 1));
        if curved {
            let v = &mut trip.vehicle;
            let pt = |soc_pct, kw| CurvePoint { soc_pct, kw };
            let (dc, ac) = (v.max_dc_kw, v.max_ac_kw);
            v.curves.dc = Some(vec![
                pt(0.0, dc),
                pt(50.0, dc),
                pt(80.0, 0.5 * dc),
                pt(100.0, 0.1 * dc),
            ]);
            v.curves.ac = Some(vec![pt(0.0, ac), pt(85.0, ac), pt(100.0, 0.3 * ac)]);
        }
        let inst = prepare(&trip).expect("generated trips compile");
        let route = bfd_route(&inst);
        let tag = if curved { "curves" } else { "flat" };
        let mut group = c.benchmark_group(format!("eval/{n}/{tag}"));
        group.bench_function("evaluate", |b| {
            b.iter(|| evaluate(&inst, black_box(&route)))
        });
        let mut visits = Vec::with_capacity(n + 1);
        group.bench_function("simulate (with per-stop trace)", |b| {
            b.iter(|| simulate(&inst, black_box(&route), &mut visits))
        });
        let mut r = route.clone();
        let mut scratch = Vec::with_capacity(n + 1);
        group.bench_function("plan_charging (greedy)", |b| {
            b.iter(|| plan_charging(&inst, black_box(&mut r), &mut scratch))
        });
        group.finish();
    }
}

criterion_group!(benches, bench_eval);
criterion_main!(benches);

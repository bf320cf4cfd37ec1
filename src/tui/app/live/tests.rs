//! Live plans, re-plans that reuse the instance, and the pipeline's
//! diagnostics in planner exports.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ratatui::Terminal;
use ratatui::backend::TestBackend;

use crate::eval::evaluate;
use crate::instance::Instance;
use crate::solve::{self, Context, ProgressEvent, Solution, Solver, bfd};
use crate::tui::action::{Action, Pane};
use crate::tui::app::{App, PickerPurpose, RunState};
use crate::tui::keymap::Keymap;
use crate::tui::testutil::{options, two_days};
use crate::tui::view;

/// Released by the test: the gated solver finishes only then.
static GATE: AtomicBool = AtomicBool::new(false);
/// One gated test at a time (the gate is shared).
static SERIAL: Mutex<()> = Mutex::new(());

/// Reports the BFD plan as its first best, then waits for [`GATE`] (or a
/// cancel) before it returns: a solver still running while its plan is shown.
struct Gated;

impl Solver for Gated {
    fn name(&self) -> String {
        "gated".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        let route = bfd::bfd_route(inst);
        let cost = evaluate(inst, &route);
        ctx.progress.report(ProgressEvent::NewBest {
            iteration: 0,
            objective: cost.objective,
            feasible: cost.feasible(),
            elapsed_s: 0.0,
            route: Some(route.clone()),
        });
        while !GATE.load(Ordering::SeqCst) && !ctx.cancelled() {
            std::thread::sleep(Duration::from_millis(1));
        }
        Solution {
            route,
            cost,
            optimal: false,
            bound: None,
            iterations: 1,
            solver: self.name(),
            stats: Vec::new(),
        }
    }
}

fn lookup(name: &str) -> Option<Box<dyn Solver + Send + Sync>> {
    match name {
        "bfd" => Some(Box::new(Gated)),
        other => solve::registry::by_name(other),
    }
}

fn app_with(lookup: crate::tui::worker::Lookup) -> App {
    let mut a = App::with_solvers(options(), Keymap::default(), None, lookup);
    a.doc.trip = two_days();
    a.doc.saved = a.doc.trip.clone();
    a.revalidate();
    a
}

/// Applies worker messages until `done` holds (at most 60 s: a hang fails).
fn pump(a: &mut App, done: impl Fn(&App) -> bool) {
    let t0 = Instant::now();
    while !done(a) {
        assert!(t0.elapsed() < Duration::from_secs(60), "no progress");
        if let Some(u) = a
            .worker()
            .and_then(|w| w.recv_timeout(Duration::from_millis(200)))
        {
            a.update(Action::Worker(Box::new(u)));
        }
    }
}

fn screen(a: &App) -> String {
    let mut term = Terminal::new(TestBackend::new(120, 40)).expect("test screen");
    term.draw(|f| view::draw(f, a)).expect("draws");
    crate::tui::replay::screen_text(term.backend().buffer())
}

#[test]
fn the_first_plan_is_on_screen_while_the_solver_still_runs() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    GATE.store(false, Ordering::SeqCst);
    let mut a = app_with(lookup);
    a.ui.solver.choice = solve::registry::position("bfd").expect("bfd is registered");
    a.update(Action::Solve);
    pump(&mut a, |a| a.planner.live.shown());
    assert!(a.busy(), "the solver is still running");
    let plan = a.planner.plan.as_ref().expect("a live plan");
    assert!(plan.live);
    assert_eq!(plan.report.stops.len(), 5);
    let text = screen(&a);
    assert!(text.contains("improving…"), "{text}");
    assert!(text.contains("Dentist"), "{text}");
    GATE.store(true, Ordering::SeqCst);
    pump(&mut a, |a| !a.busy());
    assert_eq!(a.planner.run, RunState::Done);
    let plan = a.planner.plan.as_ref().expect("the final plan");
    assert!(!plan.live);
    assert!(plan.plan.is_some(), "the final plan has its plan JSON");
    assert!(!screen(&a).contains("improving…"));
}

#[test]
fn a_slider_nudge_keeps_the_normalisers_and_starts_from_the_plan() {
    let mut a = app_with(solve::registry::by_name);
    a.update(Action::Solve);
    pump(&mut a, |a| !a.busy());
    let first = a.planner.plan.as_ref().expect("a plan").inst.clone();
    a.update(Action::Focus(Pane::Prefs));
    a.update(Action::SliderUp);
    assert!(a.busy(), "a slider change re-plans");
    pump(&mut a, |a| !a.busy());
    let second = a.planner.plan.as_ref().expect("a plan");
    assert_eq!(second.inst.norm, first.norm, "normalisers kept");
    assert_ne!(second.inst.weights, first.weights, "weights changed");
    assert_eq!(second.trip, a.doc.trip);
    // Recompiled from scratch, the normalisers follow the new weights' BFD plan.
    let fresh = solve::prepare(&a.doc.trip).expect("compiles");
    assert_eq!(fresh.weights, second.inst.weights);
}

/// A trip the validator accepts and no plan can keep: the dentist is 160 km
/// away half an hour after the start.
const INFEASIBLE: &str = r#"
format = 1
name = "too far"

[vehicle]
range_km = 300
max_range_km = 300
reserve_km = 20
consumption_kwh_per_100km = 16.5
max_dc_kw = 75
max_ac_kw = 11
plugs = ["CCS", "Type2"]

[[place]]
id = "munich"
name = "Munich"
lat = 48.1374
lon = 11.5755

[[place]]
id = "nuremberg"
name = "Nuremberg"
lat = 49.4521
lon = 11.0767

[start]
place = "munich"
at = 2026-12-14T08:30:00

[[event]]
kind = "fixed"
id = "dentist"
name = "Dentist"
start = 2026-12-14T09:00:00
end = 2026-12-14T10:00:00
place = "nuremberg"
"#;

#[test]
fn a_plan_exported_from_the_planner_has_the_diagnostics() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut a = app_with(solve::registry::by_name);
    a.doc.trip = crate::io::parse(INFEASIBLE, "too-far.toml")
        .expect("loads")
        .trip;
    a.revalidate();
    assert_eq!(a.error_count(), 0, "{:?}", a.doc.issues);
    a.update(Action::Solve);
    pump(&mut a, |a| !a.busy());
    let out = dir.path().join("too-far.plan.json");
    a.export_plan(PickerPurpose::ExportPlan, &out)
        .expect("exports");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("JSON");
    assert_eq!(json["status"], "infeasible");
    let diagnostics = json["diagnostics"].as_array().expect("a list");
    let inst = solve::prepare(&a.doc.trip).expect("compiles");
    let expected = solve::diagnose::diagnose(&inst);
    assert!(!expected.is_empty());
    for reason in &expected {
        assert!(
            diagnostics.iter().any(|d| d == reason.as_str()),
            "{reason} missing from {diagnostics:?}"
        );
    }
}

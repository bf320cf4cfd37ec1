//! Times anytime planning against the full run, as a user meets it.
//!
//! For each trip: first the full run (`auto`, its whole 15 s budget, no
//! early stop) gives the reference f. Then, with the early stop on:
//! - the CLI's pipeline (`solve::plan`, as `evplan solve` runs it; its
//!   status line shows each new best; the MIP's show its own objective,
//!   which the evaluator's f of the final plan may differ from slightly):
//!   the time to the first plan, to a plan within 0.1 % of the full run's
//!   f, and to the end;
//! - the planner: its `App` with the real worker, `s` pressed, each live
//!   plan drawn on an in-memory 160×50 screen (as the replay tests drive
//!   it): the same three times and the number of redraws.
//!
//! ```text
//! cargo run --release --example first_plan -- TRIP...
//! ```

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use evplan::solve::{self, Patience, Progress, ProgressEvent, Request, StopRule};
use evplan::tui::action::Action;
use evplan::tui::app::{App, Options};
use evplan::tui::keymap::Keymap;
use evplan::tui::view;
use evplan::{io, travel};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

fn main() {
    for trip in std::env::args().skip(1) {
        if let Err(e) = time_one(Path::new(&trip)) {
            eprintln!("{trip}: {e}");
        }
    }
}

/// The times of one way of planning: each shown f with when it was shown,
/// and the end.
struct Times {
    shown: Vec<(Duration, f64)>,
    done: Duration,
    /// f of the plan at the end, as the evaluator scores it.
    last: f64,
}

impl Times {
    /// `first plan / within 0.1 % of reference / done` in seconds.
    fn line(&self, reference: f64) -> String {
        let first = self.shown.first().map_or(self.done, |&(t, _)| t);
        let close = self
            .shown
            .iter()
            .find(|&&(_, f)| f <= reference + 1e-3 * reference.abs())
            .map_or("never".to_string(), |&(t, _)| {
                format!("{:.3} s", t.as_secs_f64())
            });
        let last = self.last;
        format!(
            "first plan {:.0} ms, within 0.1 % {close}, done {:.2} s, {} plans shown, f {last:.6}",
            first.as_secs_f64() * 1e3,
            self.done.as_secs_f64(),
            self.shown.len()
        )
    }
}

fn time_one(path: &Path) -> Result<(), String> {
    let loaded = io::load(path).map_err(|e| e.to_string())?;
    let trip = travel::resolve(&loaded.trip)
        .map_err(|e| e.to_string())?
        .trip;
    let run = |early: Option<Patience>, progress: &dyn Progress| {
        let stop = StopRule {
            early,
            ..StopRule::default()
        };
        let req = Request::new("auto", stop, 1);
        solve::plan(&trip, &req, progress, Arc::new(AtomicBool::new(false)))
            .map_err(|e| e.to_string())
    };
    let full = run(None, &solve::NoProgress)?;
    let reference = full.report.cost.objective;
    let cli = Recorder::new();
    let t0 = Instant::now();
    let early = run(Some(Patience::default()), &cli)?;
    let cli = Times {
        done: t0.elapsed(),
        shown: cli.take(),
        last: early.report.cost.objective,
    };
    let tui = planner(path)?;
    println!(
        "{}: {} events; full run f {reference:.6} in {:.2} s ({:?})\n  CLI:     {} ({:?})\n  planner: {}",
        path.display(),
        full.instance.n(),
        full.wall_s,
        full.plan.status,
        cli.line(reference),
        early.plan.status,
        tui.line(reference),
    );
    Ok(())
}

/// Records each new best's objective and when it came, as the CLI's status
/// line shows it.
struct Recorder {
    t0: Instant,
    shown: Mutex<Vec<(Duration, f64)>>,
}

impl Recorder {
    fn new() -> Recorder {
        Recorder {
            t0: Instant::now(),
            shown: Mutex::new(Vec::new()),
        }
    }

    fn take(self) -> Vec<(Duration, f64)> {
        self.shown.into_inner().unwrap_or_default()
    }
}

impl Progress for Recorder {
    fn report(&self, event: ProgressEvent) {
        if let ProgressEvent::NewBest {
            objective,
            feasible: true,
            ..
        } = event
            && let Ok(mut s) = self.shown.lock()
        {
            s.push((self.t0.elapsed(), objective));
        }
    }
}

/// The planner: `s` pressed, every new live plan drawn.
fn planner(trip: &Path) -> Result<Times, String> {
    let opts = Options {
        mask_timings: false,
        seed: 1,
        iterations: None,
        today: chrono::Local::now().date_naive(),
        base_dir: None,
        tz: evplan::interop::tz::DEFAULT_TZ,
    };
    let mut app = App::new(opts, Keymap::default(), None);
    if !app.open(trip) {
        return Err("cannot open".into());
    }
    app.ui.solver.early_stop = true;
    let mut term = Terminal::new(TestBackend::new(160, 50)).map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    app.update(Action::Solve);
    let mut shown: Vec<(Duration, f64)> = Vec::new();
    let mut record = |app: &App, shown: &mut Vec<(Duration, f64)>| -> Result<(), String> {
        if let Some(p) = app.planner.plan.as_ref() {
            let f = p.report.cost.objective;
            if shown.last().is_none_or(|&(_, g)| g != f) {
                term.draw(|fr| view::draw(fr, app))
                    .map_err(|e| e.to_string())?;
                shown.push((t0.elapsed(), f));
            }
        }
        Ok(())
    };
    while app.busy() {
        if let Some(u) = app
            .worker()
            .and_then(|w| w.recv_timeout(Duration::from_millis(20)))
        {
            app.update(Action::Worker(Box::new(u)));
        }
        app.update(Action::Tick);
        record(&app, &mut shown)?;
    }
    record(&app, &mut shown)?;
    let last = app
        .planner
        .plan
        .as_ref()
        .map_or(f64::NAN, |p| p.report.cost.objective);
    Ok(Times {
        shown,
        done: t0.elapsed(),
        last,
    })
}

//! Times the planner's live plans: from pressing `s` to the first plan on
//! screen (drawn on an in-memory screen), to a plan within 0.1 % of the
//! final one, and to the end of the solve, with the default `auto` and its
//! 15 s budget (early stop on unless `--no-early-stop`).
//!
//! ```text
//! cargo run --example first_plan -- TRIP... [--no-early-stop]
//! ```

use std::path::Path;
use std::time::{Duration, Instant};

use evplan::tui::action::Action;
use evplan::tui::app::{App, Options};
use evplan::tui::keymap::Keymap;
use evplan::tui::view;
use ratatui::Terminal;
use ratatui::backend::TestBackend;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let whole = args.iter().any(|a| a == "--no-early-stop");
    for trip in args.iter().filter(|a| !a.starts_with("--")) {
        if let Err(e) = time_one(Path::new(trip), whole) {
            eprintln!("{trip}: {e}");
        }
    }
}

fn time_one(trip: &Path, whole: bool) -> Result<(), String> {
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
    app.ui.solver.early_stop = !whole;
    let mut term = Terminal::new(TestBackend::new(160, 50)).map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    app.update(Action::Solve);
    let mut first: Option<Duration> = None;
    let mut shown: Vec<(Duration, f64)> = Vec::new();
    while app.busy() {
        if let Some(u) = app
            .worker()
            .and_then(|w| w.recv_timeout(Duration::from_millis(50)))
        {
            app.update(Action::Worker(Box::new(u)));
        }
        app.update(Action::Tick);
        if let Some(p) = app.planner.plan.as_ref().filter(|p| p.live) {
            let f = p.report.cost.objective;
            if shown.last().is_none_or(|&(_, g)| g != f) {
                term.draw(|fr| view::draw(fr, &app))
                    .map_err(|e| e.to_string())?;
                let at = t0.elapsed();
                first.get_or_insert(at);
                shown.push((at, f));
            }
        }
    }
    let done = t0.elapsed();
    let plan = app.planner.plan.as_ref().ok_or("no plan")?;
    let f = plan.report.cost.objective;
    let close = shown
        .iter()
        .find(|&&(_, g)| g <= f * 1.001)
        .map_or(done, |&(t, _)| t);
    println!(
        "{}: {} events; first plan {:.0} ms; within 0.1 % of the final f {:.3} s; done {:.2} s; {} live redraws; f = {f:.6}",
        trip.display(),
        plan.inst.n(),
        first.unwrap_or(done).as_secs_f64() * 1e3,
        close.as_secs_f64(),
        done.as_secs_f64(),
        shown.len(),
    );
    Ok(())
}

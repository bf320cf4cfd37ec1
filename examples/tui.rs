//! Try the planner before the command line wires it up:
//!
//! ```text
//! cargo run --example tui -- [TRIP] [--config DIR]
//! cargo run --example tui -- replay SCRIPT [--trip FILE] [--size 120x40] [--out DIR]
//! cargo run --release --example tui -- bench TRIP|gen:EVENTS [--size 200x50] [--frames 200]
//! cargo run --example tui -- fail|panic     # the terminal is restored after an error / a panic
//! ```
//!
//! `bench` solves the trip (BFD, deterministic), then times full-frame renders
//! of every results view on an in-memory screen.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use evplan::tui::action::{Action, ResultsView};
use evplan::tui::app::{App, Options};
use evplan::tui::keymap::Keymap;
use evplan::tui::replay::{run_script, script::parse_size};
use evplan::tui::{run, view};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

fn flag(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let size = flag(&args, "--size")
        .map(|s| parse_size(&s).map_err(anyhow::Error::msg))
        .transpose()?;
    match args.first().map(String::as_str) {
        Some("replay") => {
            let script = PathBuf::from(
                args.get(1)
                    .ok_or_else(|| anyhow::anyhow!("replay SCRIPT"))?,
            );
            let trip = flag(&args, "--trip").map(PathBuf::from);
            let out =
                flag(&args, "--out").map_or_else(|| PathBuf::from("replay-out"), PathBuf::from);
            let outcome = run_script(&script, trip.as_deref(), size.unwrap_or((120, 40)), &out)?;
            for f in &outcome.failures {
                eprintln!("{f}");
            }
            println!(
                "{} steps, {} screens in {}",
                outcome.steps,
                outcome.snapshots.len(),
                out.display()
            );
            if !outcome.ok() {
                std::process::exit(1);
            }
            Ok(())
        }
        Some("bench") => bench(&args, size.unwrap_or((200, 50))),
        // Checks that the terminal is restored after an error and a panic.
        Some("fail") => {
            evplan::tui::with_terminal(|_| -> anyhow::Result<()> { anyhow::bail!("a test error") })
        }
        Some("panic") => {
            evplan::tui::with_terminal(|_| -> anyhow::Result<()> { panic!("a test panic") })
        }
        _ => {
            let trip = args
                .first()
                .filter(|a| !a.starts_with("--"))
                .map(PathBuf::from);
            run(trip, flag(&args, "--config").map(PathBuf::from))
        }
    }
}

fn bench(args: &[String], (w, h): (u16, u16)) -> anyhow::Result<()> {
    let arg = args
        .get(1)
        .ok_or_else(|| anyhow::anyhow!("bench TRIP|gen:EVENTS"))?;
    let trip = match arg.strip_prefix("gen:") {
        Some(n) => {
            let params = evplan::bench::generate::GenParams::new(n.parse()?, 5, 1);
            let path = std::env::temp_dir().join(format!("evplan-bench-{n}.toml"));
            evplan::io::save(&evplan::bench::generate::generate(&params), &path)?;
            path
        }
        None => PathBuf::from(arg),
    };
    let frames: usize = flag(args, "--frames")
        .and_then(|f| f.parse().ok())
        .unwrap_or(200);
    let opts = Options {
        mask_timings: false,
        seed: 1,
        iterations: Some(1),
        today: chrono::NaiveDate::from_ymd_opt(2026, 12, 14).unwrap_or_default(),
        base_dir: None,
        tz: evplan::interop::tz::DEFAULT_TZ,
    };
    let mut app = App::new(opts, Keymap::default(), None);
    anyhow::ensure!(app.open(&trip), "cannot open {}", trip.display());
    app.update(Action::Resize(w, h));
    app.update(Action::Solve);
    let t0 = Instant::now();
    while app.busy() && t0.elapsed() < Duration::from_secs(300) {
        if let Some(u) = app
            .worker()
            .and_then(|wk| wk.recv_timeout(Duration::from_secs(1)))
        {
            app.update(Action::Worker(Box::new(u)));
        }
    }
    anyhow::ensure!(app.planner.plan.is_some(), "no plan for {}", trip.display());
    let events = app.doc.trip.events.len();
    let mut term = Terminal::new(TestBackend::new(w, h))?;
    println!(
        "{} ({events} events), {w}x{h}, {frames} frames per view",
        trip.display()
    );
    for (view_action, v) in [
        (Action::ShowTimeline, ResultsView::Timeline),
        (Action::ShowLegs, ResultsView::Legs),
        (Action::ShowMap, ResultsView::Map),
    ] {
        app.update(Action::Focus(evplan::tui::action::Pane::Results));
        app.update(view_action);
        let mut times: Vec<f64> = Vec::with_capacity(frames);
        for _ in 0..frames {
            let t = Instant::now();
            term.draw(|f| view::draw(f, &app))?;
            times.push(t.elapsed().as_secs_f64() * 1000.0);
        }
        times.sort_by(f64::total_cmp);
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        println!(
            "{:<8} mean {:.3} ms  median {:.3} ms  p99 {:.3} ms  max {:.3} ms",
            v.title(),
            mean,
            times[times.len() / 2],
            times[(times.len() * 99 / 100).min(times.len() - 1)],
            times[times.len() - 1]
        );
    }
    Ok(())
}

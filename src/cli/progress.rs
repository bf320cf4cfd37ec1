//! Live progress on standard error for `evplan solve` on a terminal.

use std::io::Write;
use std::sync::Mutex;

use crate::solve::{Progress, ProgressEvent};

/// Writes one status line to standard error, rewritten in place.
#[derive(Debug, Default)]
pub struct StderrProgress {
    state: Mutex<State>,
}

#[derive(Debug, Default)]
struct State {
    phase: String,
    best: Option<f64>,
    bound: Option<f64>,
    iteration: u64,
    elapsed_s: f64,
    last_draw_s: f64,
}

impl StderrProgress {
    /// A fresh line.
    pub fn new() -> StderrProgress {
        StderrProgress::default()
    }

    /// Erases the status line.
    pub fn clear(&self) {
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r\x1b[2K");
        let _ = err.flush();
    }
}

impl Progress for StderrProgress {
    fn report(&self, event: ProgressEvent) {
        let Ok(mut s) = self.state.lock() else { return };
        let force = match event {
            ProgressEvent::Started { solver } => {
                s.phase = solver;
                true
            }
            ProgressEvent::Phase { name } => {
                s.phase = name;
                true
            }
            ProgressEvent::Iteration {
                iteration,
                elapsed_s,
                ..
            } => {
                s.iteration = iteration;
                s.elapsed_s = elapsed_s;
                false
            }
            ProgressEvent::NewBest {
                iteration,
                objective,
                feasible,
                elapsed_s,
                ..
            } => {
                s.iteration = iteration;
                s.elapsed_s = elapsed_s;
                if feasible {
                    s.best = Some(objective);
                }
                false
            }
            ProgressEvent::Bound { bound, elapsed_s } => {
                s.bound = Some(bound);
                s.elapsed_s = elapsed_s;
                false
            }
            ProgressEvent::Finished => return,
        };
        if !force && s.elapsed_s - s.last_draw_s < 0.1 {
            return;
        }
        s.last_draw_s = s.elapsed_s;
        let best = s.best.map_or("—".to_string(), |b| format!("{b:.6}"));
        let gap = match (s.best, s.bound) {
            (Some(b), Some(lb)) if b > 0.0 => {
                format!("  gap {:.2}%", 100.0 * (b - lb).max(0.0) / b)
            }
            _ => String::new(),
        };
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r\x1b[2K{}  iter {}  {:.1} s  best {}{}",
            s.phase, s.iteration, s.elapsed_s, best, gap
        );
        let _ = err.flush();
    }
}

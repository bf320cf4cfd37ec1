//! The independent plan checker (DESIGN §7, §10): reads a trip and a plan
//! JSON and recomputes, from the plan alone, every leg, time, range, charging
//! session and the objective, following `docs/model.md`.
//!
//! It shares no code with `travel`, `charge`, `instance` or `eval`: the
//! haversine distance, speed bands, station selection, charging rates and the
//! objective are written again here, on purpose, so that a bug in the
//! evaluator cannot hide itself. It uses only [`crate::model`],
//! [`crate::io::plan`], std and chrono.
//!
//! Checks are local: each stop is checked against the plan's own previous
//! stop (its departure, range and gain) plus the leg recomputed here, so one
//! wrong number gives one violation rather than a cascade. Every problem is
//! collected; the checker never stops at the first. The checks, tolerances and
//! codes are listed in `docs/verify.md`; the codes are the constants in
//! [`code`].
//!
//! Decisions:
//! - A plan whose status is `infeasible` is **not verifiable**: its times are
//!   time-warped and its ranges clipped by design. The report then holds one
//!   [`code::STATUS`] violation, plus [`code::DIAGNOSTICS`] when the plan
//!   lists no diagnostics (an infeasible plan must say why); the detailed
//!   checks are run but their violations are dropped, only [`Recomputed`] is
//!   kept. An unknown status is a [`code::STATUS`] violation and the plan is
//!   otherwise checked in full.
//! - The normalisers N_D, N_T are taken from the plan (they are trip-level
//!   values computed elsewhere); they must be finite and at least 1
//!   (DESIGN §5). The weights must equal the trip's preferences scaled to
//!   sum 1, and ε the trip's ε.
//! - `plan.objective` is checked against f of the plan's own components
//!   (1e-6 relative); the components are checked against the recomputed ones
//!   with their own tolerances. [`Recomputed::objective`] is f of the
//!   recomputed components.
//! - Where a value cannot be recomputed because of an earlier violation (an
//!   unknown location, an unreadable time), the checks that need it are
//!   skipped; D falls back to the plan's `leg_km` for that leg, and T to NaN
//!   (the T comparison is then skipped).

mod charging;
mod clock;
mod curve;
mod geo;
mod objective;
mod schedule;
mod sites;
mod stations;
mod stay;
mod visits;

use std::fmt;

use crate::io::plan::PlanJson;
use crate::model::Trip;

/// The violation codes, one constant per kind of problem.
pub mod code {
    /// The plan's status is `infeasible` (not verifiable) or unknown.
    pub const STATUS: &str = "status";
    /// An infeasible plan lists no diagnostics.
    pub const DIAGNOSTICS: &str = "diagnostics";
    /// The plan names another trip.
    pub const TRIP: &str = "trip";
    /// A stop names an event that is not in the trip.
    pub const UNKNOWN_EVENT: &str = "unknown-event";
    /// An event is visited more than once.
    pub const DUPLICATE: &str = "duplicate";
    /// An event is not visited.
    pub const MISSING: &str = "missing";
    /// A stop's location is not one of its event's locations.
    pub const LOCATION: &str = "location";
    /// Fixed events out of start-time order, or separators out of file order.
    pub const ORDER: &str = "order";
    /// A wrong day number.
    pub const DAY: &str = "day";
    /// The start: wrong place, departure before `start.at`, wrong range.
    pub const START: &str = "start";
    /// The end: wrong place.
    pub const END: &str = "end";
    /// A time that is not a `YYYY-MM-DDTHH:MM:SS` local date-time.
    pub const TIME_FORMAT: &str = "time-format";
    /// Travel between two locations cannot be found (explicit matrix gap).
    pub const TRAVEL: &str = "travel";
    /// `leg_km` or `leg_min` differs from the recomputed leg.
    pub const LEG: &str = "leg";
    /// `arrive` differs from the previous departure plus the leg.
    pub const ARRIVE: &str = "arrive";
    /// The driver cannot be at the event when the stay begins.
    pub const LATE: &str = "late";
    /// A fixed event's stay is not exactly at its times.
    pub const FIXED_TIME: &str = "fixed-time";
    /// A flexible event's stay does not last its duration.
    pub const DURATION: &str = "duration";
    /// A flexible event's stay begins before its earliest time.
    pub const EARLY: &str = "early";
    /// A time window is broken (flexible latest, separator latest arrival).
    pub const WINDOW: &str = "window";
    /// A separator's stay is shorter than its minimum duration.
    pub const MIN_DURATION: &str = "min-duration";
    /// The car leaves before the stay (and walk) ends, or a separator is not
    /// left at its earliest departure.
    pub const DEPART: &str = "depart";
    /// The end is reached after `end.latest`.
    pub const DEADLINE: &str = "deadline";
    /// `range_on_arrival_km` differs from the recomputed range.
    pub const RANGE: &str = "range";
    /// An arrival below the reserve.
    pub const RESERVE: &str = "reserve";
    /// Charging at a location that has no selected charger.
    pub const NO_CHARGER: &str = "no-charger";
    /// The station named is not the selected one.
    pub const STATION: &str = "station";
    /// The backups differ from the recomputed ones.
    pub const BACKUPS: &str = "backups";
    /// `walk_min` differs from the recomputed walking time.
    pub const WALK: &str = "walk";
    /// `power_kw` differs from the recomputed effective power.
    pub const POWER: &str = "power";
    /// A gain below zero or above what the charging curve allows in the plugged time.
    pub const GAIN: &str = "gain";
    /// A session's `charging_cost` (or the plan's total) differs from the recomputed price.
    pub const COST: &str = "cost";
    /// Range on arrival plus gain above the full battery.
    pub const CAPACITY: &str = "capacity";
    /// A component (D, T, K, S) differs from the recomputed one.
    pub const COMPONENT: &str = "component";
    /// The weights differ from the trip's normalised preferences.
    pub const WEIGHTS: &str = "weights";
    /// A normaliser that is not finite or below 1.
    pub const NORMALISER: &str = "normaliser";
    /// The objective differs from f of the plan's components.
    pub const OBJECTIVE: &str = "objective";
    /// The bound is above the objective.
    pub const BOUND: &str = "bound";
}

/// One problem found in a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// What kind of problem: one of the constants in [`code`].
    pub code: &'static str,
    /// The event id of the stop concerned, if it concerns one stop.
    pub stop: Option<String>,
    /// What is wrong, for people.
    pub message: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.code, self.message)
    }
}

/// The plan's totals as recomputed by the verifier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recomputed {
    /// D: driven km, from the recomputed legs.
    pub distance_km: f64,
    /// T: Σ over days of (closing arrival − reference start), minutes
    /// (NaN when a time could not be read).
    pub day_minutes: f64,
    /// K: range on arrival at the end, km.
    pub end_range_km: f64,
    /// S: number of charging sessions.
    pub charging_stops: u32,
    /// f of the recomputed components, with the trip's weights and the
    /// plan's normalisers.
    pub objective: f64,
}

/// What the verifier found: every violation, and the recomputed totals.
#[derive(Debug, Clone, PartialEq)]
pub struct VerifyReport {
    /// Every problem found, in plan order (start, stops, end, totals).
    pub violations: Vec<Violation>,
    /// The totals recomputed from the plan.
    pub recomputed: Recomputed,
}

impl VerifyReport {
    /// True when the plan has no violation.
    pub fn is_ok(&self) -> bool {
        self.violations.is_empty()
    }

    /// True when some violation has this code.
    pub fn has(&self, code: &str) -> bool {
        self.violations.iter().any(|v| v.code == code)
    }
}

impl fmt::Display for VerifyReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_ok() {
            writeln!(f, "plan verified: no violations")?;
        } else {
            writeln!(f, "{} violation(s):", self.violations.len())?;
            for v in &self.violations {
                writeln!(f, "  {v}")?;
            }
        }
        let r = &self.recomputed;
        write!(
            f,
            "recomputed: D = {:.3} km, T = {:.2} min, K = {:.3} km, S = {}, f = {:.6}",
            r.distance_km, r.day_minutes, r.end_range_km, r.charging_stops, r.objective
        )
    }
}

/// Why a plan could not be read.
#[derive(Debug, thiserror::Error)]
pub enum VerifyError {
    /// The text is not a plan JSON.
    #[error("not a plan JSON: {0}")]
    Json(#[from] serde_json::Error),
}

/// Checks a plan against its trip and reports every violation found.
pub fn verify(trip: &Trip, plan: &PlanJson) -> VerifyReport {
    let mut sink = Sink::default();
    if plan.trip != trip.name {
        sink.push(
            code::TRIP,
            None,
            format!("the plan is for trip {:?}, not {:?}", plan.trip, trip.name),
        );
    }
    visits::check(trip, plan, &mut sink);
    let pass = schedule::run(trip, plan, &mut sink);
    let recomputed = objective::check(trip, plan, &pass, &mut sink);
    let violations = match plan.status.as_str() {
        "optimal" | "feasible" => sink.violations,
        "infeasible" => infeasible(plan),
        other => {
            let mut all = vec![Violation {
                code: code::STATUS,
                stop: None,
                message: format!("unknown status {other:?} (optimal, feasible or infeasible)"),
            }];
            all.extend(sink.violations);
            all
        }
    };
    VerifyReport {
        violations,
        recomputed,
    }
}

/// Reads a plan JSON and checks it against its trip.
pub fn verify_json(trip: &Trip, json: &str) -> Result<VerifyReport, VerifyError> {
    let plan: PlanJson = serde_json::from_str(json)?;
    Ok(verify(trip, &plan))
}

/// The violations reported for a plan marked infeasible.
fn infeasible(plan: &PlanJson) -> Vec<Violation> {
    let mut out = vec![Violation {
        code: code::STATUS,
        stop: None,
        message: "the plan is marked infeasible and cannot be verified".to_string(),
    }];
    if plan.diagnostics.is_empty() {
        out.push(Violation {
            code: code::DIAGNOSTICS,
            stop: None,
            message: "an infeasible plan lists no diagnostics".to_string(),
        });
    }
    out
}

/// Collects violations.
#[derive(Debug, Default)]
struct Sink {
    violations: Vec<Violation>,
}

impl Sink {
    /// Records one violation.
    fn push(&mut self, code: &'static str, stop: Option<&str>, message: String) {
        self.violations.push(Violation {
            code,
            stop: stop.map(str::to_string),
            message,
        });
    }
}

/// A number for messages: at most 6 decimals, trailing zeros dropped.
fn num(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Tolerances (docs/verify.md).
mod tol {
    /// Slack on every comparison of instants or durations, seconds.
    pub const SECS: i64 = 1;

    /// Equal as km (or kW): 1e-6 relative + 1e-6 absolute.
    pub fn km_eq(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-6 * a.abs().max(b.abs()) + 1e-6
    }

    /// At most, as km: `a ≤ b` with the km tolerance.
    pub fn km_le(a: f64, b: f64) -> bool {
        a <= b + 1e-6 * a.abs().max(b.abs()) + 1e-6
    }

    /// A minutes field equals a whole number of seconds within [`SECS`].
    pub fn min_eq_secs(minutes: f64, secs: i64) -> bool {
        (minutes * 60.0 - secs as f64).abs() <= SECS as f64 + 1e-6
    }

    /// Equal as objective values: 1e-6 relative (+ 1e-9 absolute for 0).
    pub fn objective_eq(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-6 * a.abs().max(b.abs()) + 1e-9
    }
}

//! The plan as JSON (DESIGN §7): what `evplan solve --json` prints, what
//! `evplan verify` reads, what the TUI shows.
//!
//! Times are local date-times as `"YYYY-MM-DDTHH:MM:SS"`, distances km,
//! durations minutes. `arrive`/`depart` are at the car (the station when
//! charging), `begin`/`end` at the event.

use serde::{Deserialize, Serialize};

/// A feasible plan within this relative gap of a proven lower bound is
/// reported `"optimal"`, with its gap (0.01 %, the MIP's gap under an early stop).
pub const OPTIMAL_GAP: f64 = 1e-4;

/// Up to this relative gap a plan is optimal without qualification (the
/// MIP's own optimality tolerance).
pub const PROVEN_GAP: f64 = 1e-6;

/// The relative gap of objective `f` to a lower `bound` (never negative).
pub fn relative_gap(f: f64, bound: f64) -> f64 {
    ((f - bound) / f.abs().max(1e-9)).max(0.0)
}

/// One plan of one trip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanJson {
    /// The trip's name.
    pub trip: String,
    /// Which solver made it, e.g. `"bfd"`, `"auto/tabu"`.
    pub solver: String,
    /// `"optimal"` (proven, or within [`OPTIMAL_GAP`] of a proven bound:
    /// see `gap`), `"feasible"` or `"infeasible"`.
    pub status: String,
    /// f of DESIGN §5 (the true objective, no penalties).
    pub objective: f64,
    /// A proven lower bound on f, where a solver has one.
    pub bound: Option<f64>,
    /// The relative gap (f − bound) / |f| of a feasible plan with a bound
    /// (absent in plans written before it existed: read as none).
    #[serde(default)]
    pub gap: Option<f64>,
    /// The seed the solver used.
    pub seed: u64,
    /// Iterations the solver ran.
    pub iterations: u64,
    /// Wall-clock seconds the solver ran.
    pub wall_s: f64,
    /// The components of f.
    pub components: Components,
    /// The normalisers N_D and N_T of f.
    pub normalisers: Normalisers,
    /// The objective weights used (after normalising to sum 1).
    pub weights: Weights,
    /// Leaving the start.
    pub start: StartJson,
    /// Arriving at the end.
    pub end: EndJson,
    /// The events in visit order.
    pub stops: Vec<StopJson>,
    /// Problems found: violated constraints, warnings.
    pub diagnostics: Vec<String>,
    /// What all charging sessions cost together (Σ of each stop's `charging_cost`).
    #[serde(default)]
    pub charging_cost: f64,
}

/// D, T, K and S of DESIGN §5.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Components {
    /// D: driven km.
    pub distance_km: f64,
    /// T: Σ over days of (arrival at the day's closing node − the day's reference start), minutes.
    pub day_minutes: f64,
    /// K: range on arrival at the end, km.
    pub end_range_km: f64,
    /// S: number of charging sessions.
    pub charging_stops: u32,
}

/// N_D, N_T (DESIGN §5) and N_M (docs/normalisers.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Normalisers {
    /// N_D, km.
    pub distance_km: f64,
    /// N_T, minutes.
    pub day_minutes: f64,
    /// N_M, currency units (absent in plans written before money was planned: 1).
    #[serde(default = "one")]
    pub money: f64,
}

/// The default of a normaliser that older plans do not carry.
fn one() -> f64 {
    1.0
}

/// The weights w_d, w_t, w_c, ε and w_m used in f.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    /// w_d.
    pub distance: f64,
    /// w_t.
    pub time: f64,
    /// w_c.
    pub charge: f64,
    /// ε.
    pub epsilon: f64,
    /// w_m, the weight on what charging costs (absent in older plans: 0).
    #[serde(default)]
    pub cost: f64,
}

/// Leaving the start node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartJson {
    /// Place id.
    pub place: String,
    /// Departure.
    pub depart: String,
    /// Range at departure, km.
    pub range_km: f64,
}

/// Arriving at the end node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EndJson {
    /// Place id.
    pub place: String,
    /// Arrival.
    pub arrive: String,
    /// The drive into the end, km.
    pub leg_km: f64,
    /// The drive into the end, minutes.
    pub leg_min: f64,
    /// Range on arrival, km.
    pub range_on_arrival_km: f64,
    /// Day number (1-based).
    pub day: u32,
}

/// One visited event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StopJson {
    /// Event id.
    pub event: String,
    /// Location id: the event id, a place id, or `event#k` for candidate k.
    pub location: String,
    /// Day number (1-based); a separator belongs to the day it closes.
    pub day: u32,
    /// The car arrives (at the station when charging).
    pub arrive: String,
    /// The driver's stay at the event begins.
    pub begin: String,
    /// The driver's stay at the event ends.
    pub end: String,
    /// The car leaves.
    pub depart: String,
    /// The drive into this stop, km.
    pub leg_km: f64,
    /// The drive into this stop, minutes.
    pub leg_min: f64,
    /// Range on arrival, km.
    pub range_on_arrival_km: f64,
    /// The charging session, if the car charges here (with its cost).
    pub charge: Option<ChargeJson>,
}

/// A charging session parallel to an event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChargeJson {
    /// Station id, or `"place:<id>"` for a private charger.
    pub station: String,
    /// Walk from the station to the event (and back), minutes one way.
    pub walk_min: f64,
    /// Range gained, km.
    pub gain_km: f64,
    /// Charging power used, kW (after the car's AC/DC cap).
    pub power_kw: f64,
    /// Backup stations, best first.
    pub backups: Vec<String>,
    /// What the session costs: energy charged (gain × consumption) × the
    /// charger's `price_per_kwh` + its `session_fee` (0 where free).
    #[serde(default)]
    pub charging_cost: f64,
}

impl PlanJson {
    /// The status in words: `"optimal (gap ≤ 0.01 %)"` for a plan that is
    /// optimal only within [`OPTIMAL_GAP`] of its bound, else the status.
    pub fn status_text(&self) -> String {
        match self.gap {
            Some(g) if self.status == "optimal" && g > PROVEN_GAP => {
                format!("optimal (gap ≤ {} %)", OPTIMAL_GAP * 100.0)
            }
            _ => self.status.clone(),
        }
    }
}

//! The [`Report`] of a route: every stop's schedule with names, the
//! violations in the user's terms, and the plan JSON of DESIGN §7.

use std::fmt;

use super::{Cost, KM_EPS, Stop, Visit, simulate};
use crate::instance::{Instance, Kind, Secs};
use crate::io::plan::{
    ChargeJson, Components, EndJson, Normalisers, OPTIMAL_GAP, PlanJson, StartJson, StopJson,
    Weights, relative_gap,
};

/// One stop of a report.
#[derive(Debug, Clone, PartialEq)]
pub struct StopReport {
    /// The stop as routed.
    pub stop: Stop,
    /// Its schedule.
    pub visit: Visit,
}

/// A violated constraint, in the user's terms.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// Arrives late for an event (or the end).
    Late {
        /// Event name, or "the end".
        at: String,
        /// When the driver is due.
        due: Secs,
        /// By how much, seconds.
        by_s: Secs,
    },
    /// The range falls below the reserve on arrival.
    RangeShort {
        /// Where the car arrives.
        at: String,
        /// Where it came from.
        from: String,
        /// By how much, km.
        by_km: f64,
    },
    /// A broken rule: order of fixed events or separators, charging without a charger, a wrong location.
    Rule(String),
}

/// A route evaluated in full.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The stops in visit order.
    pub stops: Vec<StopReport>,
    /// The arrival at the end.
    pub end: Visit,
    /// When the car leaves the start (delayed by the first stop's wait, see docs/model.md).
    pub start_depart: Secs,
    /// The totals.
    pub cost: Cost,
    /// What is violated.
    pub violations: Vec<Violation>,
}

/// Formats a compiled time as the plan JSON does.
fn stamp(inst: &Instance, s: Secs) -> String {
    inst.at(s).format("%Y-%m-%dT%H:%M:%S").to_string()
}

impl Report {
    /// Evaluates a route in full.
    pub fn new(inst: &Instance, route: &[Stop]) -> Report {
        let mut visits = Vec::with_capacity(route.len() + 1);
        let cost = simulate(inst, route, &mut visits);
        let end = visits.pop().unwrap_or_default();
        let mut violations = structure_violations(inst, route);
        let mut prev_name = inst.start_place.clone();
        for (s, v) in route.iter().zip(&visits) {
            let ev = &inst.events[s.ev as usize];
            let w = &inst.windows[s.ev as usize];
            if v.late_s > 0 {
                let due = if w.kind == Kind::Flexible {
                    w.close + w.dur
                } else {
                    w.close
                };
                violations.push(Violation::Late {
                    at: ev.name.clone(),
                    due,
                    by_s: v.late_s,
                });
            }
            if v.short_km > KM_EPS {
                violations.push(Violation::RangeShort {
                    at: ev.name.clone(),
                    from: prev_name.clone(),
                    by_km: v.short_km,
                });
            }
            if s.charge && !inst.can_charge(s.loc as usize) {
                violations.push(Violation::Rule(format!(
                    "charges at {} where no charger is in walking distance",
                    ev.name
                )));
            }
            prev_name = ev.name.clone();
        }
        if end.late_s > 0 {
            violations.push(Violation::Late {
                at: "the end".into(),
                due: inst.end_latest,
                by_s: end.late_s,
            });
        }
        if end.short_km > KM_EPS {
            violations.push(Violation::RangeShort {
                at: "the end".into(),
                from: prev_name,
                by_km: end.short_km,
            });
        }
        let start_depart = match (route.first(), visits.first()) {
            (Some(s), Some(v))
                if !s.charge && inst.windows[s.ev as usize].kind != Kind::Separator =>
            {
                (v.begin - v.arrive).max(0)
            }
            _ => 0,
        };
        let stops = route
            .iter()
            .zip(visits)
            .map(|(&stop, visit)| StopReport { stop, visit })
            .collect();
        let mut report = Report {
            stops,
            end,
            start_depart,
            cost,
            violations,
        };
        if let Some(first) = report.stops.first_mut() {
            first.visit.arrive += start_depart;
        }
        report
    }

    /// Describes a violation in the user's terms.
    pub fn describe(inst: &Instance, v: &Violation) -> String {
        match v {
            Violation::Late { at, due, by_s } => format!(
                "arrives {} min late at {} ({})",
                (*by_s as f64 / 60.0).ceil(),
                at,
                inst.at(*due).format("%a %H:%M")
            ),
            Violation::RangeShort { at, from, by_km } => format!(
                "range short by {:.1} km between {} and {} even with the charging planned",
                by_km, from, at
            ),
            Violation::Rule(s) => s.clone(),
        }
    }
}

/// Every event once, at one of its candidates.
fn structure_violations(inst: &Instance, route: &[Stop]) -> Vec<Violation> {
    let mut out = Vec::new();
    let mut seen = vec![0u32; inst.n()];
    for s in route {
        let Some(ev) = inst.events.get(s.ev as usize) else {
            out.push(Violation::Rule(format!("unknown event index {}", s.ev)));
            continue;
        };
        seen[s.ev as usize] += 1;
        if !ev.cands.contains(&(s.loc as usize)) {
            out.push(Violation::Rule(format!(
                "{} is routed to a location it cannot take place at",
                ev.name
            )));
        }
    }
    for (i, &c) in seen.iter().enumerate() {
        if c != 1 {
            out.push(Violation::Rule(format!(
                "{} is visited {} times",
                inst.events[i].name, c
            )));
        }
    }
    out
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::Late { at, by_s, .. } => write!(f, "late at {at} by {by_s} s"),
            Violation::RangeShort { at, by_km, .. } => {
                write!(f, "range short at {at} by {by_km:.3} km")
            }
            Violation::Rule(s) => f.write_str(s),
        }
    }
}

/// Who made a plan and how.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanMeta {
    /// Solver name, e.g. `"bfd"`, `"auto/tabu"`.
    pub solver: String,
    /// True when the solver proved optimality.
    pub optimal: bool,
    /// A proven lower bound on f.
    pub bound: Option<f64>,
    /// Seed used.
    pub seed: u64,
    /// Iterations run.
    pub iterations: u64,
    /// Wall-clock seconds.
    pub wall_s: f64,
}

/// The plan JSON of a route (DESIGN §7).
pub fn to_plan(inst: &Instance, route: &[Stop], meta: &PlanMeta) -> PlanJson {
    let r = Report::new(inst, route);
    let feasible = r.violations.is_empty();
    let gap = meta
        .bound
        .filter(|_| feasible)
        .map(|b| relative_gap(r.cost.objective, b));
    let status = if !feasible {
        "infeasible"
    } else if meta.optimal || gap.is_some_and(|g| g <= OPTIMAL_GAP) {
        "optimal"
    } else {
        "feasible"
    };
    let stops: Vec<StopJson> = r
        .stops
        .iter()
        .map(|sr| {
            let (s, v) = (&sr.stop, &sr.visit);
            let loc = &inst.locs[s.loc as usize];
            let charge = (s.charge && inst.can_charge(s.loc as usize))
                .then_some(loc.charge.as_ref())
                .flatten()
                .map(|c| ChargeJson {
                    station: c.station.clone(),
                    walk_min: c.walk_s as f64 / 60.0,
                    gain_km: v.gain_km,
                    power_kw: c.power_kw,
                    backups: c.backups.clone(),
                    charging_cost: inst.session_cost(s.loc as usize, v.gain_km),
                });
            StopJson {
                event: inst.events[s.ev as usize].id.clone(),
                location: loc.id.clone(),
                day: v.day,
                arrive: stamp(inst, v.arrive),
                begin: stamp(inst, v.begin),
                end: stamp(inst, v.end),
                depart: stamp(inst, v.depart),
                leg_km: v.leg_km,
                leg_min: v.leg_s as f64 / 60.0,
                range_on_arrival_km: v.range_km,
                charge,
            }
        })
        .collect();
    let w = &inst.weights;
    let charging_cost = stops
        .iter()
        .filter_map(|s: &StopJson| s.charge.as_ref().map(|c| c.charging_cost))
        .sum();
    PlanJson {
        charging_cost,
        trip: inst.name.clone(),
        solver: meta.solver.clone(),
        status: status.to_string(),
        objective: r.cost.objective,
        bound: meta.bound,
        gap,
        seed: meta.seed,
        iterations: meta.iterations,
        wall_s: meta.wall_s,
        components: Components {
            distance_km: r.cost.distance_km,
            day_minutes: r.cost.day_minutes(),
            end_range_km: r.cost.end_range_km,
            charging_stops: r.cost.charges,
        },
        normalisers: Normalisers {
            distance_km: inst.norm.distance_km,
            day_minutes: inst.norm.day_minutes,
            money: inst.norm.money,
        },
        weights: Weights {
            distance: w.distance,
            time: w.time,
            charge: w.charge,
            epsilon: w.epsilon,
            cost: w.cost,
        },
        start: StartJson {
            place: inst.start_place.clone(),
            depart: stamp(inst, r.start_depart),
            range_km: inst.k0,
        },
        end: EndJson {
            place: inst.end_place.clone(),
            arrive: stamp(inst, r.end.arrive),
            leg_km: r.end.leg_km,
            leg_min: r.end.leg_s as f64 / 60.0,
            range_on_arrival_km: r.end.range_km,
            day: r.end.day,
        },
        stops,
        diagnostics: r
            .violations
            .iter()
            .map(|v| Report::describe(inst, v))
            .collect(),
    }
}

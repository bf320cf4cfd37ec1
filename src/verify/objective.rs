//! The components D, T, K, S and the objective f (`docs/model.md`, "Days and
//! the objective"; DESIGN §5), recomputed and compared with the plan.

use super::schedule::Pass;
use super::tol::{km_eq, objective_eq};
use super::{Recomputed, Sink, code, num};
use crate::io::plan::{Components, Normalisers, PlanJson};
use crate::model::Trip;

/// Checks weights, normalisers, components, objective and bound; returns the
/// recomputed totals.
pub(super) fn check(trip: &Trip, plan: &PlanJson, pass: &Pass, sink: &mut Sink) -> Recomputed {
    weights(trip, plan, sink);
    normalisers(&plan.normalisers, sink);
    let days = 1 + pass
        .stops
        .iter()
        .filter(|s| s.separator_departure.is_some())
        .count();
    let comps = Components {
        distance_km: pass.stops.iter().map(|s| s.leg_km).sum::<f64>() + pass.end.leg_km,
        day_minutes: day_minutes(pass),
        end_range_km: pass.end_range_km,
        charging_stops: pass.stops.iter().filter(|s| s.charges).count() as u32,
    };
    let stated = &plan.components;
    let mut wrong = |what: &str, stated: String, recomputed: String| {
        let msg = format!("{what} is {stated}, recomputed {recomputed}");
        sink.push(code::COMPONENT, None, msg);
    };
    if !km_eq(stated.distance_km, comps.distance_km) {
        let (s, r) = (stated.distance_km, comps.distance_km);
        wrong(
            "D (distance_km)",
            format!("{} km", num(s)),
            format!("{} km", num(r)),
        );
    }
    // Each closing arrival may be off by a second.
    let t_tol = days as f64 / 60.0;
    let t_ok = (stated.day_minutes - comps.day_minutes).abs()
        <= t_tol + 1e-6 * stated.day_minutes.abs().max(comps.day_minutes.abs()) + 1e-6;
    if comps.day_minutes.is_finite() && !t_ok {
        let (s, r) = (stated.day_minutes, comps.day_minutes);
        wrong(
            "T (day_minutes)",
            format!("{} min", num(s)),
            format!("{} min", num(r)),
        );
    }
    if !km_eq(stated.end_range_km, comps.end_range_km) {
        let (s, r) = (stated.end_range_km, comps.end_range_km);
        wrong(
            "K (end_range_km)",
            format!("{} km", num(s)),
            format!("{} km", num(r)),
        );
    }
    if stated.charging_stops != comps.charging_stops {
        let (s, r) = (stated.charging_stops, comps.charging_stops);
        wrong("S (charging_stops)", s.to_string(), r.to_string());
    }
    // M: the total charging cost, which is checked stop by stop (each
    // session's price recomputed from its gain and tariff) and as the sum.
    let money = plan.charging_cost;
    let f_stated = f(trip, &plan.normalisers, stated, money);
    if !objective_eq(plan.objective, f_stated) {
        let msg = format!(
            "the objective is {}, but f of the plan's components is {f_stated}",
            plan.objective
        );
        sink.push(code::OBJECTIVE, None, msg);
    }
    let total: f64 = plan
        .stops
        .iter()
        .filter_map(|s| s.charge.as_ref().map(|c| c.charging_cost))
        .sum();
    let off = (plan.charging_cost - total).abs();
    if off.is_nan() || off > 1e-6 * total.abs().max(1.0) {
        let msg = format!(
            "charging_cost is {}, but the sessions cost {} together",
            num(plan.charging_cost),
            num(total)
        );
        sink.push(code::COST, None, msg);
    }
    if let Some(b) = plan.bound
        && !(b <= plan.objective || objective_eq(b, plan.objective))
    {
        let msg = format!("the bound {b} is above the objective {}", plan.objective);
        sink.push(code::BOUND, None, msg);
    }
    Recomputed {
        distance_km: comps.distance_km,
        day_minutes: comps.day_minutes,
        end_range_km: comps.end_range_km,
        charging_stops: comps.charging_stops,
        objective: f(trip, &plan.normalisers, &comps, money),
    }
}

/// T: Σ over days of (closing arrival − reference start), minutes; NaN when
/// a closing arrival is unknown.
fn day_minutes(pass: &Pass) -> f64 {
    let mut total = 0i64;
    let mut reference = 0i64;
    let closings = pass
        .stops
        .iter()
        .filter(|s| s.separator_departure.is_some())
        .chain(std::iter::once(&pass.end));
    for closing in closings {
        let Some(arrive) = closing.arrive else {
            return f64::NAN;
        };
        total += arrive - reference;
        if let Some(next) = closing.separator_departure {
            reference = next;
        }
    }
    total as f64 / 60.0
}

/// f = w_d·D/N_D + w_t·T/N_T + w_c·(k_max − K)/(k_max − k_min) + ε·S +
/// w_m·M/N_M with the trip's weights (the first three scaled to sum 1); the
/// charge term is 0 when k_max ≤ k_min, the money term when w_m = 0.
pub(super) fn f(trip: &Trip, n: &Normalisers, c: &Components, money: f64) -> f64 {
    let (wd, wt, wc) = trip.preferences.normalised_weights();
    let v = &trip.vehicle;
    let span = v.max_range_km - v.reserve_km;
    let charge = if span > 0.0 {
        wc * (v.max_range_km - c.end_range_km) / span
    } else {
        0.0
    };
    wd * c.distance_km / n.distance_km
        + wt * c.day_minutes / n.day_minutes
        + charge
        + trip.preferences.epsilon * f64::from(c.charging_stops)
        + if trip.preferences.cost > 0.0 {
            trip.preferences.cost * money / n.money
        } else {
            0.0
        }
}

/// The plan's weights are the trip's, scaled to sum 1.
fn weights(trip: &Trip, plan: &PlanJson, sink: &mut Sink) {
    let (wd, wt, wc) = trip.preferences.normalised_weights();
    let w = &plan.weights;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9;
    if !(close(w.distance, wd) && close(w.time, wt) && close(w.charge, wc)) {
        let msg = format!(
            "weights are ({}, {}, {}), the trip's are ({wd}, {wt}, {wc})",
            w.distance, w.time, w.charge
        );
        sink.push(code::WEIGHTS, None, msg);
    }
    let eps = trip.preferences.epsilon;
    if !close(w.epsilon, eps) {
        let msg = format!("epsilon is {}, the trip's is {eps}", w.epsilon);
        sink.push(code::WEIGHTS, None, msg);
    }
    let cost = trip.preferences.cost;
    if !close(w.cost, cost) {
        let msg = format!("the cost weight is {}, the trip's is {cost}", w.cost);
        sink.push(code::WEIGHTS, None, msg);
    }
}

/// N_D and N_T are finite and at least 1 (DESIGN §5), N_M finite and > 0.
fn normalisers(n: &Normalisers, sink: &mut Sink) {
    if !(n.money.is_finite() && n.money > 0.0) {
        let msg = format!("N_M is {}; it is finite and above 0", n.money);
        sink.push(code::NORMALISER, None, msg);
    }
    for (what, v) in [("N_D", n.distance_km), ("N_T", n.day_minutes)] {
        if !(v.is_finite() && v >= 1.0 - 1e-9) {
            let msg = format!("{what} is {v}; normalisers are finite and at least 1");
            sink.push(code::NORMALISER, None, msg);
        }
    }
}

//! One charging session (`docs/model.md`, step 4): the selected station, its
//! backups, the walk, the power and the gain.

use super::curve::max_gain_km;
use super::stations::Choice;
use super::stay::Times;
use super::tol::{km_eq, km_le, min_eq_secs};
use super::{Sink, code, num};
use crate::io::plan::ChargeJson;
use crate::model::Trip;

/// What the stop's location offers, as far as the verifier knows it.
pub(super) enum Offer<'c, T = Choice> {
    /// The location is unknown (already reported): nothing to compare with.
    Unknown,
    /// The location has no selected charger.
    None,
    /// The selected charger.
    Charger(&'c T),
}

/// Checks a charging session and returns the one-way walk to use for the
/// stay: the recomputed one when the location has a charger, the plan's
/// otherwise (so that one wrong charge does not also make the stay wrong).
pub(super) fn check(
    trip: &Trip,
    (id, name): (&str, &str),
    charge: &ChargeJson,
    offer: Offer,
    t: &Times,
    range_on_arrival: f64,
    sink: &mut Sink,
) -> i64 {
    let stop = Some(id);
    let plan_walk = (charge.walk_min * 60.0).round();
    let mut walk = if plan_walk.is_finite() {
        plan_walk as i64
    } else {
        0
    };
    let mut charger = None;
    let offer_tariff = match &offer {
        Offer::Charger(c) => Offer::Charger(&c.tariff),
        _ => Offer::None,
    };
    match offer {
        Offer::Unknown => {}
        Offer::None => {
            let msg = format!("charges at {name}, where no charger is selected");
            sink.push(code::NO_CHARGER, stop, msg);
        }
        Offer::Charger(c) => {
            walk = c.walk_secs;
            charger = Some((c.station_kw, c.power_kw));
            if charge.station != c.id {
                let msg = format!(
                    "charges at {name} at {:?}, but the selected charger is {:?}",
                    charge.station, c.id
                );
                sink.push(code::STATION, stop, msg);
            }
            if charge.backups != c.backups {
                let msg = format!(
                    "backups at {name} are {:?}, expected {:?}",
                    charge.backups, c.backups
                );
                sink.push(code::BACKUPS, stop, msg);
            }
            if !min_eq_secs(charge.walk_min, c.walk_secs) {
                let msg = format!(
                    "walk at {name} is {} min, expected {} min",
                    num(charge.walk_min),
                    num(c.walk_secs as f64 / 60.0)
                );
                sink.push(code::WALK, stop, msg);
            }
            if !km_eq(charge.power_kw, c.power_kw) {
                let msg = format!(
                    "charging power at {name} is {} kW, expected {} kW",
                    num(charge.power_kw),
                    num(c.power_kw)
                );
                sink.push(code::POWER, stop, msg);
            }
        }
    }
    let gain = charge.gain_km;
    if !km_le(0.0, gain) {
        sink.push(
            code::GAIN,
            stop,
            format!("negative gain {} km at {name}", num(gain)),
        );
    }
    if let (Some((station_kw, kw)), Some(a), Some(g)) = (charger, t.arrive, t.depart) {
        let plugged = (g - a).max(0);
        let v = &trip.vehicle;
        let from = range_on_arrival.max(v.reserve_km);
        let cap = max_gain_km(v, station_kw, kw, from, plugged as f64);
        if !km_le(gain, cap) {
            let msg = format!(
                "gains {} km at {name}, more than {} km in {} min plugged in",
                num(gain),
                num(cap),
                num(plugged as f64 / 60.0)
            );
            sink.push(code::GAIN, stop, msg);
        }
    }
    if let Offer::Charger(c) = offer_tariff {
        let kwh = gain * trip.vehicle.consumption_kwh_per_100km / 100.0;
        let want = c.price_per_kwh.unwrap_or(0.0) * kwh + c.session_fee.unwrap_or(0.0);
        let off = (charge.charging_cost - want).abs();
        if off.is_nan() || off > 1e-6 * want.abs().max(1.0) {
            let msg = format!(
                "charging at {name} costs {}, recomputed {} ({} kWh)",
                num(charge.charging_cost),
                num(want),
                num(kwh)
            );
            sink.push(code::COST, stop, msg);
        }
    }
    let max = trip.vehicle.max_range_km;
    if !km_le(range_on_arrival + gain, max) {
        let msg = format!(
            "leaves {name} with {} km, more than the full battery ({} km)",
            num(range_on_arrival + gain),
            num(max)
        );
        sink.push(code::CAPACITY, stop, msg);
    }
    walk
}

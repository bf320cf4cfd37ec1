//! Charging curves and tariffs: curve points sorted by SoC from 0 to 100 %,
//! powers ≥ 0; prices and fees ≥ 0.

use super::{Found, num};
use crate::model::{CurvePoint, Tariff, Trip};

/// Checks one curve (`path` is e.g. `vehicle.dc_curve`).
pub(super) fn curve(points: &[CurvePoint], path: &str, found: &mut Found) {
    let mut bad_point = false;
    for (i, p) in points.iter().enumerate() {
        let at = format!("{path}[{i}]");
        if !(p.soc_pct.is_finite() && (0.0..=100.0).contains(&p.soc_pct)) {
            bad_point = true;
            found.error(
                &at,
                "E048",
                format!("state of charge {} % is outside 0–100 %", num(p.soc_pct)),
                "write each point as [soc_pct, kw] with 0 ≤ soc_pct ≤ 100",
            );
        }
        if !(p.kw.is_finite() && p.kw >= 0.0) {
            bad_point = true;
            found.error(
                &at,
                "E048",
                format!("power {} kW is not a power ≥ 0", num(p.kw)),
                "write each point as [soc_pct, kw] with kw ≥ 0",
            );
        }
    }
    if bad_point {
        return;
    }
    if let Some(i) = (1..points.len()).find(|&i| points[i].soc_pct <= points[i - 1].soc_pct) {
        found.error(
            &format!("{path}[{i}]"),
            "E047",
            format!(
                "the points are not sorted by state of charge: {} % comes after {} %",
                num(points[i].soc_pct),
                num(points[i - 1].soc_pct)
            ),
            "list the points by increasing soc_pct, each SoC once",
        );
        return;
    }
    let first = points.first().map(|p| p.soc_pct);
    let last = points.last().map(|p| p.soc_pct);
    if first != Some(0.0) || last != Some(100.0) {
        found.error(
            path,
            "E047",
            "a charging curve must start at 0 % and end at 100 %",
            "add the points [0, kw] and [100, kw]",
        );
    }
}

/// Checks the tariffs of every station and private charger.
pub(super) fn tariffs(trip: &Trip, found: &mut Found) {
    for (i, s) in trip.stations.iter().enumerate() {
        tariff(&s.tariff, &format!("station[{i}]"), found);
    }
    for (i, p) in trip.places.iter().enumerate() {
        if let Some(c) = &p.charger {
            tariff(&c.tariff, &format!("place[{i}].charger"), found);
        }
    }
}

fn tariff(t: &Tariff, path: &str, found: &mut Found) {
    for (name, value) in [
        ("price_per_kwh", t.price_per_kwh),
        ("session_fee", t.session_fee),
    ] {
        if let Some(x) = value
            && !(x.is_finite() && x >= 0.0)
        {
            found.error(
                &format!("{path}.{name}"),
                "E049",
                format!("{name} = {} is not a price ≥ 0", num(x)),
                "write a number ≥ 0 (in the currency you use for every price)",
            );
        }
    }
}

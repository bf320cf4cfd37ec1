//! The most range a charging session can gain, re-derived for the verifier
//! from the trip's vehicle (`docs/model.md`, "Charging"): in the battery's
//! own terms — state of charge s ∈ [0, 1] and usable energy E kWh — the car
//! takes p(s) = min(charger kW, curve(s)) and ds/dt = p(s) / E. Where p is
//! affine in s, p(s(t)) grows or decays exponentially, so the time from s_a
//! to s_b is E / q · ln(p(s_b) / p(s_a)) (slope q ≠ 0, kW per unit of
//! SoC) or E · (s_b − s_a) / p (q = 0). The curve's pieces are walked one
//! by one, each cut where it crosses the charger's power.

use crate::model::{CurvePoint, Vehicle};

/// AC up to this power (inclusive), DC above it, kW.
const AC_LIMIT_KW: f64 = 22.0;

/// The curve the car follows on a charger of nominal `station_kw`: DC
/// above 22 kW, AC otherwise; flat when the trip gives none.
fn curve_for(v: &Vehicle, station_kw: f64) -> Vec<(f64, f64)> {
    let (curve, flat_kw) = if station_kw <= AC_LIMIT_KW {
        (v.curves.ac.as_deref(), v.max_ac_kw)
    } else {
        (v.curves.dc.as_deref(), v.max_dc_kw)
    };
    match curve {
        Some(c) if c.len() >= 2 => c
            .iter()
            .map(|&CurvePoint { soc_pct, kw }| (soc_pct / 100.0, kw))
            .collect(),
        _ => vec![(0.0, flat_kw), (1.0, flat_kw)],
    }
}

/// The most range (km) the car gains from `range_km` on arrival in `secs`
/// seconds plugged into a charger of nominal `station_kw` whose effective
/// power is `power_kw`. The battery's size is not a limit here (the
/// `capacity` check is separate): time left at 100 % counts at the power
/// the curve gives there, so without a curve this is power × time.
pub(super) fn max_gain_km(
    v: &Vehicle,
    station_kw: f64,
    power_kw: f64,
    range_km: f64,
    secs: f64,
) -> f64 {
    let full = v.max_range_km;
    if full <= 0.0 || secs <= 0.0 {
        return 0.0;
    }
    let energy = full * v.consumption_kwh_per_100km / 100.0;
    let s0 = (range_km / full).clamp(0.0, 1.0);
    let mut s = s0;
    let mut hours = secs / 3600.0;
    let pts = curve_for(v, station_kw);
    // Pieces of the curve, cut where they cross the charger's power.
    let mut pieces: Vec<(f64, f64, f64, f64)> = Vec::new();
    for w in pts.windows(2) {
        let ((sa, pa), (sb, pb)) = (w[0], w[1]);
        if sb <= sa {
            continue;
        }
        let crosses = (pa - power_kw) * (pb - power_kw) < 0.0;
        if crosses {
            let sc = sa + (power_kw - pa) / (pb - pa) * (sb - sa);
            pieces.push((sa, pa.min(power_kw), sc, power_kw));
            pieces.push((sc, power_kw, sb, pb.min(power_kw)));
        } else {
            pieces.push((sa, pa.min(power_kw), sb, pb.min(power_kw)));
        }
    }
    let p_full = pieces.last().map_or(0.0, |p| p.3);
    for (sa, pa, sb, pb) in pieces {
        if sb <= s {
            continue;
        }
        let q = (pb - pa) / (sb - sa);
        let p_here = pa + q * (s - sa);
        if p_here <= 0.0 {
            break;
        }
        // Hours to reach the end of this piece.
        let to_end = if q.abs() < 1e-12 {
            energy * (sb - s) / p_here
        } else if pb <= 0.0 {
            f64::INFINITY
        } else {
            energy / q * (pb / p_here).ln()
        };
        if to_end >= hours {
            s = if q.abs() < 1e-12 {
                s + p_here * hours / energy
            } else {
                sa + (p_here * (q * hours / energy).exp() - pa) / q
            };
            s = s.min(sb);
            hours = 0.0;
            break;
        }
        hours -= to_end;
        s = sb;
    }
    // Time left at a full battery, at the power the curve gives there.
    let beyond = if hours > 0.0 && s >= 1.0 {
        p_full * hours / energy
    } else {
        0.0
    };
    ((s - s0 + beyond) * full).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car(dc: Option<Vec<CurvePoint>>) -> Vehicle {
        Vehicle {
            range_km: 100.0,
            max_range_km: 400.0,
            reserve_km: 20.0,
            consumption_kwh_per_100km: 20.0,
            max_dc_kw: 100.0,
            max_ac_kw: 11.0,
            plugs: vec!["CCS".into()],
            consumption_factor: 1.0,
            curves: crate::model::Curves { dc, ac: None },
            preset: None,
        }
    }

    #[test]
    fn flat_is_power_times_time_up_to_full() {
        let v = car(None);
        // 50 kW at 20 kWh/100 km for 30 min: 125 km.
        assert!((max_gain_km(&v, 50.0, 50.0, 100.0, 1800.0) - 125.0).abs() < 1e-9);
        // The battery's size is the capacity check's business, not this one's.
        assert!((max_gain_km(&v, 50.0, 50.0, 390.0, 1800.0) - 125.0).abs() < 1e-9);
    }

    #[test]
    fn taper_above_half() {
        let pt = |soc_pct, kw| CurvePoint { soc_pct, kw };
        let v = car(Some(vec![pt(0.0, 100.0), pt(50.0, 100.0), pt(100.0, 20.0)]));
        // 60 kW station: 60 kW up to 75 % (300 km), 1 h from 0 reaches exactly 300 km.
        assert!((max_gain_km(&v, 60.0, 60.0, 0.0, 3600.0) - 300.0).abs() < 1e-9);
        // From 75 %: 60 → 20 kW over 20 kWh takes 80 / 160 · ln 3 = 0.549 h.
        let g = max_gain_km(&v, 60.0, 60.0, 300.0, 1200.0);
        assert!(g > 0.0 && g < 60.0 / 20.0 * 100.0 / 3.0);
        // 0.55 h reaches full (0.549 h) and the rest runs at 20 kW: 100 km + a little.
        let g = max_gain_km(&v, 60.0, 60.0, 300.0, 0.55 * 3600.0);
        assert!(g > 100.0 && g < 100.5, "{g}");
        assert!(max_gain_km(&v, 60.0, 60.0, 300.0, 0.54 * 3600.0) < 100.0);
    }
}

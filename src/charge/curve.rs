//! Charging with a curve (docs/model.md, "Charging"): the rate at which range
//! is gained as a piecewise linear function of the range on board, and the
//! exact gain over a plugged time.
//!
//! The power at any moment is min(station power, car's maximum, curve(SoC)),
//! SoC = range / `max_range_km`. Range gained per second is power divided by
//! the consumption, so the rate is piecewise linear in the range too. On a
//! piece where the rate is `r(k) = r0 + m·(k − k0)`, `dk/dt = r(k)` gives
//! `r(k(t)) = r(k(0))·e^{m t}`: the range after `t` seconds is
//! `k + r(k)·(e^{m t} − 1)/m` (`k + r·t` when `m = 0`), and the time to the
//! piece's end is `ln(r(k1)/r(k))/m`. The gain walks the pieces from the
//! arrival range until the plugged time is used up or the battery is full.
//! The cap by the station is folded in when the profile is built: the curve
//! is split where it crosses the cap.

use crate::model::CurvePoint;

/// A charging profile at one charger: knots `(range km, rate km/s)` from
/// range 0 to `k_max`, rate linear between knots.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Knots, range strictly increasing, first 0 and last `k_max`.
    knots: Vec<(f64, f64)>,
}

impl Profile {
    /// The profile of a charger whose power (already capped by the car's
    /// maximum) is `cap_kw`, for a car with this curve, full range `kmax`
    /// km and `consumption` kWh per 100 km. `curve` must be valid (sorted,
    /// from 0 to 100 %, powers ≥ 0; `model::validate` checks it).
    pub fn new(curve: &[CurvePoint], cap_kw: f64, kmax: f64, consumption: f64) -> Profile {
        let per_kw = 100.0 / consumption / 3600.0;
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(curve.len() + 4);
        let push = |soc: f64, kw: f64, pts: &mut Vec<(f64, f64)>| {
            let k = soc / 100.0 * kmax;
            if pts.last().is_some_and(|&(k0, _)| k <= k0) {
                // A step in the curve (two points at one SoC): keep the later power.
                if let Some(last) = pts.last_mut() {
                    last.1 = kw.min(cap_kw) * per_kw;
                }
                return;
            }
            pts.push((k, kw.min(cap_kw) * per_kw));
        };
        for w in curve.windows(2) {
            let (a, b) = (w[0], w[1]);
            push(a.soc_pct, a.kw, &mut pts);
            // Split where the curve crosses the cap inside the piece.
            if (a.kw - cap_kw) * (b.kw - cap_kw) < 0.0 && b.soc_pct > a.soc_pct {
                let s = a.soc_pct + (cap_kw - a.kw) / (b.kw - a.kw) * (b.soc_pct - a.soc_pct);
                if s > a.soc_pct && s < b.soc_pct {
                    push(s, cap_kw, &mut pts);
                }
            }
        }
        if let Some(last) = curve.last() {
            push(last.soc_pct, last.kw, &mut pts);
        }
        if pts.len() < 2 {
            pts = vec![(0.0, cap_kw * per_kw), (kmax, cap_kw * per_kw)];
        }
        Profile { knots: pts }
    }

    /// Knots `(range km, rate km/s)`.
    pub fn knots(&self) -> &[(f64, f64)] {
        &self.knots
    }

    /// True when the rate is the same everywhere.
    pub fn is_flat(&self) -> bool {
        let r = self.knots[0].1;
        self.knots.iter().all(|k| k.1 == r)
    }

    /// The highest rate, km/s.
    pub fn max_rate(&self) -> f64 {
        self.knots.iter().map(|k| k.1).fold(0.0, f64::max)
    }

    /// The rate at range `k`, km/s.
    pub fn rate_at(&self, k: f64) -> f64 {
        let i = self.piece(k);
        let ((k0, r0), (k1, r1)) = (self.knots[i], self.knots[i + 1]);
        r0 + (r1 - r0) / (k1 - k0) * (k.clamp(k0, k1) - k0)
    }

    /// The piece holding `k`: `knots[i].0 ≤ k < knots[i + 1].0` (clamped).
    fn piece(&self, k: f64) -> usize {
        let last = self.knots.len() - 2;
        self.knots[1..=last]
            .iter()
            .position(|&(k1, _)| k < k1)
            .unwrap_or(last)
    }

    /// Range gained from range `k` over `secs` plugged seconds, km (exact).
    pub fn gain(&self, k: f64, secs: f64) -> f64 {
        let kmax = self.knots[self.knots.len() - 1].0;
        if k >= kmax || secs <= 0.0 {
            return 0.0;
        }
        let mut i = self.piece(k);
        let mut x = k.max(0.0);
        let mut left = secs;
        loop {
            let ((k0, r0), (k1, r1)) = (self.knots[i], self.knots[i + 1]);
            let m = (r1 - r0) / (k1 - k0);
            let rx = r0 + m * (x - k0);
            if rx <= 0.0 {
                return (x - k).max(0.0);
            }
            let need = if m == 0.0 {
                (k1 - x) / rx
            } else {
                (m * (k1 - x) / rx).ln_1p() / m
            };
            if need >= left {
                let end = if m == 0.0 {
                    x + rx * left
                } else {
                    x + rx * (m * left).exp_m1() / m
                };
                return (end.min(k1) - k).max(0.0);
            }
            left -= need;
            x = k1;
            i += 1;
            if i + 1 == self.knots.len() {
                return kmax - k;
            }
        }
    }

    /// Seconds to charge from range `a` to range `b` (∞ when the rate
    /// reaches 0 first; 0 when `b ≤ a`).
    pub fn time_between(&self, a: f64, b: f64) -> f64 {
        if b <= a {
            return 0.0;
        }
        let mut t = 0.0;
        let mut x = a;
        let mut i = self.piece(a);
        while x < b && i + 1 < self.knots.len() {
            let ((k0, r0), (k1, r1)) = (self.knots[i], self.knots[i + 1]);
            let m = (r1 - r0) / (k1 - k0);
            let rx = r0 + m * (x - k0);
            let to = b.min(k1);
            if rx <= 0.0 {
                return f64::INFINITY;
            }
            t += if m == 0.0 {
                (to - x) / rx
            } else {
                (m * (to - x) / rx).ln_1p() / m
            };
            x = to;
            i += 1;
        }
        t
    }
}

#[cfg(test)]
mod tests;

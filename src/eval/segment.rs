//! Summaries of sub-sequences of a route that concatenate in O(1)
//! (STYLE habit 8, after PyVRP's duration segments), so that a move is judged
//! without replaying the whole route.
//!
//! Both the clock and the battery of docs/model.md are chains of *clamps*:
//! a stop turns the car's arrival time `a` into its departure
//! `clamp(a + walk, open, close) + dur + walk` with time warp
//! `max(0, a + walk − close)`, and turns the range on arrival `k` into the
//! range on departure `min(k_max, max(k, k_min) + G)` with shortfall
//! `max(0, k_min − k)`. A composition of such maps is again one clamp plus
//! one one-sided penalty ([`Seg`]), so any sub-sequence is summarised by a
//! handful of numbers and two summaries merge in O(1) ([`Summary::concat`]).
//! The range is handled as `x = −k`, so that both penalties sit above the
//! clamp's upper end.
//!
//! Exactness: the clock and the distance are exact. The range is exact for a
//! route whose charging stops keep the plugged time they had when their
//! potential gain `G = rate × (depart − arrive)` was taken (a charging stop
//! that waits longer or less after a move gains a little more or less than
//! the summary says). Search uses these summaries to rank moves and
//! [`super::evaluate`] to confirm the chosen ones.

use super::{Cost, Stop, objective};
use crate::instance::{Instance, Kind, NEVER_AFTER, NEVER_BEFORE, Secs};

/// Far below any range expressed as `x = −k`, km.
const FAR_KM: f64 = 1e15;

/// The two number types the summaries use: seconds and km.
pub trait Scalar:
    Copy + PartialOrd + std::ops::Add<Output = Self> + std::ops::Sub<Output = Self>
{
    /// Zero.
    const ZERO: Self;
}

impl Scalar for i64 {
    const ZERO: Self = 0;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
}

/// The map `x ↦ clamp(x, lo, hi) + d` (with `lo ≤ hi`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clamp<T> {
    /// Lower end.
    pub lo: T,
    /// Upper end.
    pub hi: T,
    /// Offset added after clamping.
    pub d: T,
}

impl<T: Scalar> Clamp<T> {
    /// The constant map `x ↦ c`.
    pub fn constant(c: T) -> Self {
        Clamp {
            lo: c,
            hi: c,
            d: T::ZERO,
        }
    }

    /// The value at `x`.
    #[inline]
    pub fn at(&self, x: T) -> T {
        let v = if x < self.lo {
            self.lo
        } else if x > self.hi {
            self.hi
        } else {
            x
        };
        v + self.d
    }

    /// `outer(self(x) + t)` as one clamp, and the extra penalty
    /// `max(0, self(x) + t − outer.hi)` expressed as `extra + max(0, x − hi)`
    /// of the result (the penalty's threshold is always the result's `hi`).
    #[inline]
    pub fn then(&self, t: T, outer: &Clamp<T>) -> (Clamp<T>, T) {
        let s = self.d + t;
        let lo2 = outer.lo - s;
        let hi2 = outer.hi - s;
        if self.hi < lo2 {
            (
                Clamp {
                    lo: self.hi,
                    hi: self.hi,
                    d: lo2 - self.hi + s + outer.d,
                },
                T::ZERO,
            )
        } else if self.lo > hi2 {
            (
                Clamp {
                    lo: self.lo,
                    hi: self.lo,
                    d: hi2 - self.lo + s + outer.d,
                },
                self.lo - hi2,
            )
        } else {
            let lo = if self.lo > lo2 { self.lo } else { lo2 };
            let hi = if self.hi < hi2 { self.hi } else { hi2 };
            (
                Clamp {
                    lo,
                    hi,
                    d: s + outer.d,
                },
                T::ZERO,
            )
        }
    }
}

/// A clamp with a one-sided penalty: `out(x) = f(x)`,
/// `penalty(x) = pen + max(0, x − f.hi)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seg<T> {
    /// The map.
    pub f: Clamp<T>,
    /// The penalty below the threshold.
    pub pen: T,
}

impl<T: Scalar> Seg<T> {
    /// The penalty at `x`.
    #[inline]
    pub fn penalty(&self, x: T) -> T {
        if x > self.f.hi {
            self.pen + (x - self.f.hi)
        } else {
            self.pen
        }
    }

    /// `self`, then a shift by `t`, then `next`.
    #[inline]
    pub fn then(&self, t: T, next: &Seg<T>) -> Seg<T> {
        let (f, extra) = self.f.then(t, &next.f);
        Seg {
            f,
            pen: self.pen + next.pen + extra,
        }
    }
}

/// The summary of a contiguous part of a route (possibly with the start at
/// its front and the end at its back).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Car's arrival at the first stop ↦ departure from the last; time warp.
    pub time: Seg<Secs>,
    /// Arrival at the first stop ↦ Σ (closing arrival − reference) of the
    /// days closed inside, when a day closes inside.
    pub close: Option<Clamp<Secs>>,
    /// `−k` on arrival at the first stop ↦ `−k` on departure from the last; shortfall.
    pub range: Seg<f64>,
    /// Road km driven inside.
    pub km: f64,
    /// Charging sessions inside.
    pub charges: u32,
    /// What they cost, from the potential gains (an estimate: a session
    /// that fills the battery pays for less).
    pub money: f64,
    /// Location of the first stop.
    pub first: u32,
    /// Location of the last stop.
    pub last: u32,
}

impl Summary {
    /// The start node: departs at second 0 with `k0`.
    pub fn start(inst: &Instance) -> Summary {
        let loc = inst.start_loc as u32;
        Summary {
            time: Seg {
                f: Clamp::constant(0),
                pen: 0,
            },
            close: None,
            range: Seg {
                f: Clamp::constant(-inst.k0),
                pen: 0.0,
            },
            km: 0.0,
            charges: 0,
            money: 0.0,
            first: loc,
            last: loc,
        }
    }

    /// The end node: late after `end_latest`, closes the last day at
    /// `min(arrival, end_latest)`, short below the reserve. Nothing may
    /// follow it.
    pub fn end(inst: &Instance) -> Summary {
        let loc = inst.end_loc as u32;
        let upto = Clamp {
            lo: NEVER_BEFORE,
            hi: inst.end_latest,
            d: 0,
        };
        Summary {
            time: Seg { f: upto, pen: 0 },
            close: Some(upto),
            range: Seg {
                f: Clamp {
                    lo: -FAR_KM,
                    hi: -inst.kmin,
                    d: 0.0,
                },
                pen: 0.0,
            },
            km: 0.0,
            charges: 0,
            money: 0.0,
            first: loc,
            last: loc,
        }
    }

    /// One stop. `gain` is the range it could gain when charging (rate ×
    /// plugged seconds, before the cap at `k_max`); ignored when it does not charge.
    pub fn stop(inst: &Instance, s: &Stop, gain: f64) -> Summary {
        let loc = s.loc as usize;
        let w = &inst.windows[s.ev as usize];
        let charging = s.charge && inst.can_charge(loc);
        let walk = if charging { inst.walk_s[loc] } else { 0 };
        let (time, close) = match w.kind {
            Kind::Separator => {
                let latest = w.close.min(w.depart - w.dur - walk) - walk;
                let f = Clamp {
                    lo: latest,
                    hi: latest,
                    d: w.depart - latest,
                };
                (
                    Seg { f, pen: 0 },
                    Some(Clamp {
                        lo: NEVER_BEFORE,
                        hi: NEVER_AFTER,
                        d: -w.depart,
                    }),
                )
            }
            Kind::Fixed | Kind::Flexible => {
                let (lo, hi) = (w.open - walk, w.close - walk);
                let seg = if lo <= hi {
                    Seg {
                        f: Clamp {
                            lo,
                            hi,
                            d: w.dur + 2 * walk,
                        },
                        pen: 0,
                    }
                } else {
                    Seg {
                        f: Clamp {
                            lo,
                            hi: lo,
                            d: w.close + w.dur + walk - lo,
                        },
                        pen: w.open - w.close,
                    }
                };
                (seg, None)
            }
        };
        let g = if charging { gain.max(0.0) } else { 0.0 };
        Summary {
            time,
            close,
            range: Seg::gaining(inst, g),
            km: 0.0,
            charges: u32::from(charging),
            money: if charging {
                inst.session_cost(loc, g.min(inst.kmax - inst.kmin))
            } else {
                0.0
            },
            first: s.loc,
            last: s.loc,
        }
    }

    /// `a` followed by `b`, with the drive between them (O(1)).
    #[inline]
    pub fn concat(inst: &Instance, a: &Summary, b: &Summary) -> Summary {
        let (from, to) = (a.last as usize, b.first as usize);
        let leg_s = inst.matrix.secs(from, to);
        let leg_km = inst.matrix.km(from, to);
        let close = match (a.close, b.close) {
            (Some(ca), Some(cb)) => {
                // A day closed inside `a`: `a` departs at a constant time.
                let arrive = a.time.f.at(a.time.f.lo) + leg_s;
                Some(Clamp {
                    d: ca.d + cb.at(arrive),
                    ..ca
                })
            }
            (Some(ca), None) => Some(ca),
            (None, Some(cb)) => Some(a.time.f.then(leg_s, &cb).0),
            (None, None) => None,
        };
        Summary {
            time: a.time.then(leg_s, &b.time),
            close,
            range: a.range.then(leg_km * inst.factor, &b.range),
            km: a.km + leg_km + b.km,
            charges: a.charges + b.charges,
            money: a.money + b.money,
            first: a.first,
            last: b.last,
        }
    }

    /// The cost of a complete route summary (start first, end last).
    pub fn cost(&self, inst: &Instance) -> Cost {
        let day_s = self.close.map_or(0, |c| c.at(0));
        let end_range_km = -self.range.f.at(-inst.k0);
        let mut c = Cost {
            distance_km: self.km,
            day_s,
            end_range_km,
            charges: self.charges,
            money: self.money,
            late_s: self.time.penalty(0),
            short_km: self.range.penalty(-inst.k0),
            breaks: 0,
            objective: 0.0,
        };
        c.objective = objective(inst, &c);
        c
    }
}

impl Seg<f64> {
    /// The range map (on −k) of a stop that gains `g` km: up by `g`, capped
    /// at a full battery, no shortfall.
    pub(crate) fn gaining(inst: &Instance, g: f64) -> Seg<f64> {
        let (kmin, kmax) = (inst.kmin, inst.kmax);
        let f = if kmax - g >= kmin {
            Clamp {
                lo: g - kmax,
                hi: -kmin,
                d: -g,
            }
        } else {
            Clamp {
                lo: -kmin,
                hi: -kmin,
                d: kmin - kmax,
            }
        };
        Seg { f, pen: 0.0 }
    }
}

#[cfg(test)]
mod tests;

//! Exact incremental evaluation for BFD, so that it stays fast on the
//! longest trips the validator accepts (2,000 events; docs/benchmarks.md,
//! "Scale").
//!
//! A [`Cache`] holds the forward pass of `eval::evaluate` for one route:
//! the state after every stop, the legs, and for every position the range
//! summary of the rest of the route ([`Seg`], `eval::segment`). A changed
//! route (one stop inserted, removed or its charge flag flipped) is then
//! judged by resuming the forward pass just before the change and walking
//! only until the clock agrees again with the cached route — at the latest
//! at the next fixed event or night, whose times are fixed. From there on
//! every time, wait and lateness is the cached one, so the rest is the cached
//! totals, and the range (which may still differ) goes through the summary of
//! the rest, which is exact because every later charging stop keeps its
//! plugged time. The result equals `evaluate` up to the rounding of sums;
//! decisions whose two sides are that close are confirmed with `evaluate`.
//!
//! [`plan_charging`] is `eval::plan_charging` on top of the cache: the same
//! rules in the same order (a unit test checks they agree).

use crate::eval::{Cost, KM_EPS, Pass, Seg, Stop, Summary, Visit, charging, evaluate, objective};
use crate::instance::{Instance, Kind, Secs};

/// Two penalised costs closer than this (relative) are compared exactly.
const CONFIRM_REL: f64 = 1e-9;

/// What the charging planner needs to know of one stop's schedule.
#[derive(Debug, Clone, Copy, Default)]
struct Seen {
    arrive: Secs,
    depart: Secs,
    range_km: f64,
    short_km: f64,
}

/// The cached forward pass of one route (see the module docs).
#[derive(Debug, Clone, Default)]
pub struct Cache {
    /// `states[0]`: before the first stop; `states[i + 1]`: after stop i.
    states: Vec<Pass>,
    /// Per stop, then the end.
    seen: Vec<Seen>,
    /// Leg into stop i (i = n: into the end), km and seconds.
    legs: Vec<(f64, Secs)>,
    /// `segs[i]`: −k on arrival at stop i (i = n: the end) ↦ −k at the end, with the shortfall.
    segs: Vec<Seg<f64>>,
    /// The route's cost, equal to `evaluate`.
    pub cost: Cost,
}

impl From<Visit> for Seen {
    #[inline(always)]
    fn from(v: Visit) -> Seen {
        Seen {
            arrive: v.arrive,
            depart: v.depart,
            range_km: v.range_km,
            short_km: v.short_km,
        }
    }
}

/// One stop of the forward pass (`eval`'s own step).
#[inline(always)]
fn step(inst: &Instance, st: &Pass, s: &Stop, leg: (f64, Secs)) -> (Pass, Seen) {
    let mut next = *st;
    let seen = next.step(inst, s, leg).into();
    (next, seen)
}

/// The drive to the end and the cost of the whole route.
#[inline(always)]
fn finish(inst: &Instance, st: &Pass, leg: (f64, Secs)) -> (Cost, Seen) {
    let (cost, end) = st.finish(inst, leg);
    (cost, end.into())
}

/// The leg between two locations.
#[inline]
fn leg(inst: &Instance, from: usize, to: usize) -> (f64, Secs) {
    (inst.matrix.km(from, to), inst.matrix.secs(from, to))
}

impl Cache {
    /// The cache of `route`.
    pub fn new(inst: &Instance, route: &[Stop]) -> Cache {
        let mut c = Cache::default();
        c.build(inst, route);
        c
    }

    /// Rebuilds the cache for `route` (O(n)).
    pub fn build(&mut self, inst: &Instance, route: &[Stop]) {
        self.legs.clear();
        let mut prev = inst.start_loc;
        for s in route {
            self.legs.push(leg(inst, prev, s.loc as usize));
            prev = s.loc as usize;
        }
        self.legs.push(leg(inst, prev, inst.end_loc));
        self.rebuild(inst, route);
    }

    /// Recomputes everything but the legs (the order is unchanged, only
    /// charge flags changed).
    fn rebuild(&mut self, inst: &Instance, route: &[Stop]) {
        let n = route.len();
        self.states.clear();
        self.seen.clear();
        self.states.push(Pass::start(inst));
        self.seen.resize(n + 1, Seen::default());
        self.states.resize(n + 1, Pass::default());
        self.segs.clear();
        self.segs.resize(n + 1, Summary::end(inst).range);
        self.refresh(inst, route, 0, true);
    }

    /// Recomputes the cache after the charge flag of stop `j` changed: the
    /// states from `j` on, and the range summaries up to the last stop whose
    /// times changed (later ones depend only on unchanged times and flags).
    fn refresh(&mut self, inst: &Instance, route: &[Stop], j: usize, all: bool) {
        let n = route.len();
        let mut st = self.states[j];
        let mut last_changed = j;
        for (i, s) in route.iter().enumerate().skip(j) {
            let (next, seen) = step(inst, &st, s, self.legs[i]);
            let old = &self.seen[i];
            if all || old.arrive != seen.arrive || old.depart != seen.depart {
                last_changed = i;
            }
            st = next;
            self.states[i + 1] = st;
            self.seen[i] = seen;
        }
        let (cost, seen) = finish(inst, &st, self.legs[n]);
        self.seen[n] = seen;
        self.cost = cost;
        // With curves the summaries are not used (see `join`).
        let upto = if inst.curved() {
            0
        } else if all {
            n
        } else {
            last_changed + 1
        };
        for i in (0..upto.min(n)).rev() {
            let here = self.range_seg(inst, &route[i], &self.seen[i]);
            self.segs[i] = here.then(self.legs[i + 1].0 * inst.factor, &self.segs[i + 1]);
        }
    }

    /// The range map of one stop as `Summary::stop` makes it, with the gain
    /// its cached schedule allows.
    #[inline]
    fn range_seg(&self, inst: &Instance, s: &Stop, v: &Seen) -> Seg<f64> {
        let loc = s.loc as usize;
        let g = if s.charge && inst.can_charge(loc) {
            inst.potential_gain(loc, v.range_km, v.depart - v.arrive)
                .max(0.0)
        } else {
            0.0
        };
        Seg::gaining(inst, g)
    }

    /// The cost of `route[..p] ++ head ++ route[resume..]`, where `route` is
    /// the route this cache was built for (charge flags of `route[resume..]`
    /// as built). Equal to `evaluate` of that route up to rounding.
    pub fn eval_with(
        &self,
        inst: &Instance,
        route: &[Stop],
        p: usize,
        head: &[Stop],
        resume: usize,
    ) -> Cost {
        let mut st = self.states[p];
        for s in head {
            st = step(inst, &st, s, st.leg_to(inst, s.loc as usize)).0;
        }
        for (j, s) in route.iter().enumerate().skip(resume) {
            let l = if j == resume {
                st.leg_to(inst, s.loc as usize)
            } else {
                self.legs[j]
            };
            st = step(inst, &st, s, l).0;
            let o = &self.states[j + 1];
            if st.t == o.t
                && st.reference == o.reference
                && st.last_fixed == o.last_fixed
                && st.last_sep == o.last_sep
            {
                return self.join(inst, route, &st, j + 1);
            }
        }
        finish(inst, &st, st.leg_to(inst, inst.end_loc)).0
    }

    /// A lower bound on the penalised cost of any route that keeps
    /// `route[..p]` and visits `ev` next: the penalties already incurred,
    /// the lateness of `ev` even if it were reached at once, and `floor`
    /// for the objective ([`objective_floor`]). Never decreases with `p`.
    pub fn insertion_floor(&self, inst: &Instance, p: usize, ev: usize, floor: f64) -> f64 {
        let st = &self.states[p];
        let w = &inst.windows[ev];
        let late = st.tot.late_s + (st.t.max(w.open) - w.close).max(0);
        floor
            + crate::eval::PENALTY_PER_LATE_MIN * late as f64 / 60.0
            + crate::eval::PENALTY_PER_SHORT_KM * st.tot.short_km
            + crate::eval::PENALTY_PER_BREAK * f64::from(st.tot.breaks)
    }

    /// The cost when the state `st` after stop i − 1 agrees in time with
    /// the cached one: the cached totals of the rest, the range through the
    /// summary of the rest.
    fn join(&self, inst: &Instance, route: &[Stop], st: &Pass, i: usize) -> Cost {
        let o = &self.states[i];
        let tot = &self.cost;
        let (now, was) = (&st.tot, &o.tot);
        let money_rest = now.money + (tot.money - was.money);
        // The summaries carry the range, not the price of each session's
        // gain: with prices, a different range on arrival is replayed.
        let (end_range_km, short_km, money) = if !inst.curved() && !inst.has_prices {
            let x = -st.k + self.legs[i].0 * inst.factor;
            let seg = &self.segs[i];
            (-seg.f.at(x), now.short_km + seg.penalty(x), money_rest)
        } else if st.k.to_bits() == o.k.to_bits() {
            (
                tot.end_range_km,
                now.short_km + (tot.short_km - was.short_km),
                money_rest,
            )
        } else {
            self.replay_range(inst, route, (st.k, now.short_km, now.money), i)
        };
        let mut c = Cost {
            distance_km: now.distance_km + (tot.distance_km - was.distance_km),
            day_s: now.day_s + (tot.day_s - was.day_s),
            end_range_km,
            charges: now.charges + (tot.charges - was.charges),
            late_s: now.late_s + (tot.late_s - was.late_s),
            short_km,
            breaks: now.breaks + (tot.breaks - was.breaks),
            money,
            objective: 0.0,
        };
        c.objective = objective(inst, &c);
        c
    }
}

impl Cache {
    /// With charging curves the gain depends on the range on arrival, and
    /// with prices so does what a session costs, so the range summaries are
    /// not exact: the range from stop `i` on is replayed
    /// with the cached times (the forward pass's own arithmetic, in its order).
    /// Starts from the range, shortfall and money so far; returns the range
    /// at the end, the total shortfall and the total money.
    fn replay_range(
        &self,
        inst: &Instance,
        route: &[Stop],
        (mut k, mut short, mut money): (f64, f64, f64),
        i: usize,
    ) -> (f64, f64, f64) {
        let n = route.len();
        for (j, leg) in self.legs.iter().enumerate().take(n + 1).skip(i) {
            k -= leg.0 * inst.factor;
            if k < inst.kmin - KM_EPS {
                short += inst.kmin - k;
                k = inst.kmin;
            }
            if j < n {
                let (s, v) = (&route[j], &self.seen[j]);
                let loc = s.loc as usize;
                if s.charge && inst.rate[loc] > 0.0 {
                    let gain = inst.gain(loc, k, v.depart - v.arrive);
                    money += inst.session_cost(loc, gain);
                    k += gain;
                }
            }
        }
        (k, short, money)
    }
}

/// A lower bound on f of any route: every term is at least 0 except the
/// day time, whose last day can close before its reference start when the
/// end deadline lies before a night's departure.
pub fn objective_floor(inst: &Instance) -> f64 {
    let earliest_close = inst
        .windows
        .iter()
        .filter(|w| w.kind == Kind::Separator)
        .map(|w| inst.end_latest - w.depart)
        .min()
        .unwrap_or(0)
        .min(0);
    inst.weights.time * (earliest_close as f64 / 60.0) / inst.norm.day_minutes
}

/// `approx` when it is clearly apart from `other`, else `exact()`.
fn settle(approx: Cost, other: f64, exact: impl FnOnce() -> Cost) -> Cost {
    if (approx.penalised() - other).abs() <= CONFIRM_REL * other.abs().max(1.0) {
        exact()
    } else {
        approx
    }
}

impl From<&Seen> for charging::Seen {
    fn from(v: &Seen) -> charging::Seen {
        charging::Seen {
            stay_s: v.depart - v.arrive,
            range_km: v.range_km,
        }
    }
}

/// BFD's judge: each flag by the cache, close calls confirmed by `evaluate`.
struct Cached<'a> {
    cache: &'a mut Cache,
}

impl charging::Judge for Cached<'_> {
    fn start(&mut self, inst: &Instance, route: &[Stop]) -> Cost {
        self.cache.build(inst, route);
        self.cache.cost
    }

    fn seen(&self, j: usize) -> charging::Seen {
        (&self.cache.seen[j]).into()
    }

    fn first_short(&self, from: usize, n: usize) -> usize {
        from + self.cache.seen[from..n]
            .iter()
            .position(|v| v.short_km > KM_EPS)
            .unwrap_or(n - from)
    }

    fn judge(&mut self, inst: &Instance, route: &[Stop], j: usize, other: f64) -> Cost {
        let approx = self.cache.eval_with(inst, route, j, &route[j..=j], j + 1);
        settle(approx, other, || evaluate(inst, route))
    }

    fn accept(&mut self, inst: &Instance, route: &[Stop], j: usize, _: Cost, _: bool) -> Cost {
        self.cache.refresh(inst, route, j, false);
        self.cache.cost
    }
}

/// The greedy charging planner of DESIGN §6 (`eval::plan_charging`'s rules,
/// written once in `eval::charging`), judging each flag by the cache.
/// Leaves `cache` built for the planned route and returns its cost.
pub fn plan_charging(inst: &Instance, route: &mut [Stop], cache: &mut Cache) -> Cost {
    charging::greedy(inst, route, &mut Cached { cache })
}

#[cfg(test)]
mod tests;

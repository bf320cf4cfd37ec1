//! The master problem over segment routes (docs/mip.md, "Day routes"):
//!
//! - one route per segment (convexity rows), every flexible event covered
//!   once (one candidate), the exits at each skeleton event agreeing between
//!   the segment that closes there and the one that opens there;
//! - the battery between segments: `Q_s` ∈ [k_min, k_max], the range on
//!   leaving the closer of segment s (`Q_last` = K at the end), with
//!   `Q_s ≤ Q_{s−1} − factor·km + potential gain` and the arrival at each
//!   closer `Q_{s−1} − factor·km + gain before it ≥ k_min` (Q_{−1} = k0);
//! - the cap rows `Q_s ≤ Σ_r cap_r·x_r` over segment s's routes: a route
//!   never leaves with more than it would from a full battery, its gains
//!   capped at `k_max` stop by stop (the potential alone would let a charge
//!   early in a segment count in full however full the battery was);
//! - subset-row cuts over three flexible events S (Jepsen et al.):
//!   `Σ_r ⌊|r ∩ S| / 2⌋·x_r ≤ 1`, valid because the routes of a plan share
//!   no event, so at most one of them visits two of S (`cuts.rs` separates
//!   them; pricing pays their duals).
//!
//! Every plan is a point of it with the same f or less (the potential
//! gain is at least the true gain), so its LP — and the Lagrangian bound
//! computed from any duals of the right sign — is a lower bound on f.

use highs::{Col, ColProblem, HighsModelStatus, HighsSolutionStatus, Row, Sense};

use super::column::Column;
use super::options::Duals;
use super::pricing::Prices;
use super::segments::Segment;
use crate::instance::{Instance, Kind};

/// Cost of the artificial columns that keep the restricted master feasible.
const BIG: f64 = 100.0;

/// The rows of the master.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    segs: usize,
    cover: Vec<Option<usize>>,
    link: Vec<Vec<usize>>,
    up: Vec<usize>,
    arr: Vec<usize>,
    /// The cap rows, when used.
    cap: Option<Vec<usize>>,
    /// The subset-row cuts: their events (bit set) and rows.
    cuts: Vec<(u128, usize)>,
    /// Sense (−1 ≤, 0 =, +1 ≥) and right-hand side per row.
    sense: Vec<(i8, f64)>,
}

impl Layout {
    /// The rows for these segments (`caps`: with the cap rows).
    pub fn new(inst: &Instance, segs: &[Segment], caps: bool) -> Layout {
        let mut sense: Vec<(i8, f64)> = Vec::new();
        let mut add = |s: i8, rhs: f64| {
            sense.push((s, rhs));
            sense.len() - 1
        };
        for _ in segs {
            add(0, 1.0);
        }
        let cover = inst
            .windows
            .iter()
            .map(|w| (w.kind == Kind::Flexible).then(|| add(0, 1.0)))
            .collect();
        let link = segs
            .iter()
            .filter_map(|s| s.closer)
            .map(|ev| {
                (0..super::segments::exits(inst, ev).len())
                    .map(|_| add(0, 0.0))
                    .collect()
            })
            .collect();
        let up = (0..segs.len())
            .map(|s| add(-1, if s == 0 { inst.k0 } else { 0.0 }))
            .collect();
        let arr = (0..segs.len())
            .map(|s| {
                add(
                    1,
                    if s == 0 {
                        inst.kmin - inst.k0
                    } else {
                        inst.kmin
                    },
                )
            })
            .collect();
        let cap = caps.then(|| (0..segs.len()).map(|_| add(-1, 0.0)).collect());
        Layout {
            segs: segs.len(),
            cover,
            link,
            up,
            arr,
            cap,
            cuts: Vec::new(),
            sense,
        }
    }

    /// A column's coefficients (row, value).
    pub fn coefficients(&self, inst: &Instance, c: &Column) -> Vec<(usize, f64)> {
        let mut out = vec![(c.seg, 1.0)];
        for st in &c.stops {
            if let Some(Some(r)) = self.cover.get(st.ev as usize) {
                out.push((*r, 1.0));
            }
        }
        if c.seg > 0 {
            out.push((self.link[c.seg - 1][c.entry], -1.0));
        }
        if let Some(k) = c.exit {
            out.push((self.link[c.seg][k], 1.0));
        }
        let used = inst.factor * c.km;
        out.push((self.up[c.seg], used - c.gain_pre - c.gain_close));
        out.push((self.arr[c.seg], c.gain_pre - used));
        if let Some(cap) = &self.cap {
            out.push((cap[c.seg], -c.cap));
        }
        for &(set, row) in &self.cuts {
            let hits = c.stops.iter().filter(|st| set >> st.ev & 1 == 1).count();
            if hits >= 2 {
                out.push((row, (hits / 2) as f64));
            }
        }
        // An ng-route may visit an event twice: one entry per row.
        out.sort_by_key(|&(r, _)| r);
        out.dedup_by(|b, a| {
            if a.0 == b.0 {
                a.1 += b.1;
                true
            } else {
                false
            }
        });
        out
    }

    /// A column's reduced cost under clamped duals `y`, without its
    /// segment's convexity dual (as pricing finds it).
    pub fn reduced(&self, inst: &Instance, c: &Column, y: &[f64]) -> f64 {
        let priced: f64 = self
            .coefficients(inst, c)
            .into_iter()
            .filter(|&(r, _)| r != c.seg)
            .map(|(r, a)| a * y.get(r).copied().unwrap_or(0.0))
            .sum();
        c.cost - priced
    }

    /// Whether a plan of f at most `ub` can use column `c`: a plan through
    /// it is bounded by the Lagrangian bound of `d` with `c`'s reduced cost
    /// in place of its segment's least one (without duals, any column may).
    pub fn may_use(&self, inst: &Instance, d: Option<&Duals>, c: &Column, ub: f64) -> bool {
        let tol = 1e-9 * ub.abs().max(1.0);
        d.is_none_or(|d| d.bound - d.mins[c.seg] + self.reduced(inst, c, &d.y) <= ub + tol)
    }

    /// Adds the subset-row cut over the events of `set`.
    pub fn add_cut(&mut self, set: u128) {
        self.sense.push((-1, 1.0));
        self.cuts.push((set, self.sense.len() - 1));
    }

    /// The cuts' event sets.
    pub fn cut_sets(&self) -> impl Iterator<Item = u128> + '_ {
        self.cuts.iter().map(|&(s, _)| s)
    }

    /// The range columns Q_s: cost and coefficients.
    fn range_columns(&self, inst: &Instance) -> Vec<(f64, Vec<(usize, f64)>)> {
        let span = inst.kmax - inst.kmin;
        (0..self.segs)
            .map(|s| {
                let mut co = vec![(self.up[s], 1.0)];
                if let Some(cap) = &self.cap {
                    co.push((cap[s], 1.0));
                }
                if s + 1 < self.segs {
                    co.push((self.up[s + 1], -1.0));
                    co.push((self.arr[s + 1], 1.0));
                }
                let cost = if s + 1 == self.segs {
                    -inst.weights.charge / span
                } else {
                    0.0
                };
                (cost, co)
            })
            .collect()
    }

    /// The constant of f the master leaves out: w_c·k_max / span.
    pub fn offset(inst: &Instance) -> f64 {
        inst.weights.charge * inst.kmax / (inst.kmax - inst.kmin)
    }

    /// The duals clamped to the sign each row allows.
    fn clamp(&self, y: &[f64]) -> Vec<f64> {
        y.iter()
            .zip(&self.sense)
            .map(|(&v, &(s, _))| match s {
                -1 => v.min(0.0),
                1 => v.max(0.0),
                _ => v,
            })
            .collect()
    }

    /// The pricing coefficients of segment `s` under clamped duals `y`.
    pub fn prices(&self, inst: &Instance, segs: &[Segment], s: usize, y: &[f64]) -> Prices {
        let f = inst.factor;
        let (yu, ya) = (y[self.up[s]], y[self.arr[s]]);
        let per_visit = self
            .cover
            .iter()
            .map(|r| r.map_or(0.0, |r| -y[r]))
            .collect();
        let per_entry = if s > 0 {
            self.link[s - 1].iter().map(|&r| y[r]).collect()
        } else {
            vec![0.0; segs[s].entries.len()]
        };
        let per_exit = self
            .link
            .get(s)
            .map_or(Vec::new(), |l| l.iter().map(|&r| -y[r]).collect());
        Prices {
            per_km: inst.weights.distance / inst.norm.distance_km - f * yu + f * ya,
            per_gain_pre: yu - ya,
            per_gain_close: yu,
            per_cap: self.cap.as_ref().map_or(0.0, |c| y[c[s]]),
            cuts: self
                .cuts
                .iter()
                .filter_map(|&(set, r)| {
                    // Duals from before a cut was added price it at 0.
                    let v = y.get(r).copied().unwrap_or(0.0);
                    (v < -1e-12).then_some((set, -v))
                })
                .collect(),
            per_visit,
            per_entry,
            per_exit,
        }
    }

    /// The Lagrangian bound of clamped duals `y` given each segment's least
    /// reduced cost (without its convexity dual): a lower bound on f.
    pub fn lagrangian(&self, inst: &Instance, y: &[f64], mins: &[f64]) -> f64 {
        let mut b = Layout::offset(inst);
        for (r, &(_, rhs)) in self.sense.iter().enumerate().skip(self.segs) {
            b += y.get(r).copied().unwrap_or(0.0) * rhs;
        }
        for (cost, co) in self.range_columns(inst) {
            let d = cost - co.iter().map(|&(r, a)| y[r] * a).sum::<f64>();
            b += (d * inst.kmin).min(d * inst.kmax);
        }
        b + mins.iter().sum::<f64>()
    }
}

/// One solve of the restricted master.
#[derive(Debug, Clone)]
pub(crate) struct Solved {
    /// Its objective (f, offset included; integer: HiGHS's dual bound).
    pub value: f64,
    /// Clamped row duals (LP only).
    pub duals: Vec<f64>,
    /// Column values of the route columns.
    pub x: Vec<f64>,
    /// Some artificial column is used.
    pub artificial: bool,
}

/// Solves the master over `cols` (as an LP, or with integer routes and
/// the no-good rows `nogoods`: not all of these columns together), within
/// `time_limit` seconds.
pub(crate) fn solve(
    inst: &Instance,
    lay: &Layout,
    cols: &[Column],
    integer: bool,
    time_limit: f64,
    nogoods: &[Vec<usize>],
) -> Option<Solved> {
    let (pb, _) = problem(inst, lay, cols, integer, nogoods);
    let first_art = cols.len() + lay.segs;
    let mut m = pb.try_optimise(Sense::Minimise).ok()?;
    m.make_quiet();
    m.set_option("threads", 1);
    m.set_option("time_limit", time_limit.max(1e-3));
    if integer {
        m.set_option("mip_rel_gap", 1e-9);
    }
    let solved = m.try_solve().ok()?;
    // An integer master stopped at its time limit still gives its best
    // plan, with HiGHS's bound as its value (a lower bound either way).
    let stopped = matches!(
        solved.status(),
        HighsModelStatus::ReachedTimeLimit | HighsModelStatus::ReachedInterrupt
    );
    let has_plan = solved.primal_solution_status() == HighsSolutionStatus::Feasible;
    if solved.status() != HighsModelStatus::Optimal && !(integer && stopped && has_plan) {
        return None;
    }
    let sol = solved.get_solution();
    let all = sol.columns();
    let artificial = all[first_art..].iter().any(|&v| v > 1e-7);
    let value = if integer {
        solved
            .double_info_value(c"mip_dual_bound")
            .ok()
            .filter(|b| b.is_finite())
            .unwrap_or(f64::NEG_INFINITY)
            .min(solved.objective_value())
    } else {
        solved.objective_value()
    };
    Some(Solved {
        value: value + Layout::offset(inst),
        duals: if integer {
            Vec::new()
        } else {
            lay.clamp(sol.dual_rows())
        },
        x: all[..cols.len()].to_vec(),
        artificial,
    })
}

/// The master's problem over `cols` (integer routes: with the no-good rows
/// `nogoods`): the route columns, then the range columns, then the
/// artificial ones; and its rows.
fn problem(
    inst: &Instance,
    lay: &Layout,
    cols: &[Column],
    integer: bool,
    nogoods: &[Vec<usize>],
) -> (ColProblem, Vec<Row>) {
    let mut pb = ColProblem::default();
    let rows: Vec<Row> = lay
        .sense
        .iter()
        .map(|&(s, rhs)| match s {
            -1 => pb.add_row(..=rhs),
            1 => pb.add_row(rhs..),
            _ => pb.add_row(rhs..=rhs),
        })
        .collect();
    let cuts: Vec<Row> = nogoods
        .iter()
        .map(|g| pb.add_row(..=(g.len() as f64 - 1.0)))
        .collect();
    for (j, c) in cols.iter().enumerate() {
        let mut co: Vec<(Row, f64)> = lay
            .coefficients(inst, c)
            .into_iter()
            .map(|(r, a)| (rows[r], a))
            .collect();
        for (g, &row) in nogoods.iter().zip(&cuts) {
            if g.contains(&j) {
                co.push((row, 1.0));
            }
        }
        if integer {
            pb.add_integer_column(c.cost, 0.0..=1.0, co);
        } else {
            pb.add_column(c.cost, 0.0.., co);
        }
    }
    for (cost, co) in lay.range_columns(inst) {
        let co: Vec<(Row, f64)> = co.into_iter().map(|(r, a)| (rows[r], a)).collect();
        pb.add_column(cost, inst.kmin..=inst.kmax, co);
    }
    for (r, &(s, _)) in lay.sense.iter().enumerate() {
        let signs: &[f64] = match s {
            -1 => &[-1.0],
            1 => &[1.0],
            _ if r < lay.segs || lay.cover.contains(&Some(r)) => &[1.0],
            _ => &[1.0, -1.0],
        };
        for &a in signs {
            pb.add_column(BIG, 0.0.., [(rows[r], a)]);
        }
    }
    (pb, rows)
}

/// The restricted master's LP kept between solves: routes added since the
/// last solve are appended to it, and each solve starts from the last basis
/// (HiGHS's hot start), which makes the many small re-solves of column
/// generation and strong branching cheap. The values are those of
/// [`solve`] over the same columns (the same LP; another optimal basis
/// may give other duals).
#[derive(Default)]
pub(crate) struct Lp {
    /// The model, its rows, the count of rows of the layout it was built
    /// for, and the route columns in it, in order.
    model: Option<(highs::Model, Vec<Row>, usize, Vec<Col>)>,
}

impl Lp {
    /// Solves the LP over `cols`, whose first columns must be those of the
    /// earlier solves (the model is built afresh when the layout has rows it
    /// lacks, or after a failed solve).
    pub fn solve(
        &mut self,
        inst: &Instance,
        lay: &Layout,
        cols: &[Column],
        time_limit: f64,
    ) -> Option<Solved> {
        let rows_now = lay.sense.len();
        let (mut m, rows, _, mut routes) = match self.model.take() {
            Some(built) if built.2 == rows_now && built.3.len() <= cols.len() => built,
            _ => {
                let (pb, rows) = problem(inst, lay, &[], false, &[]);
                let mut m = pb.try_optimise(Sense::Minimise).ok()?;
                m.make_quiet();
                m.set_option("threads", 1);
                (m, rows, rows_now, Vec::new())
            }
        };
        for c in &cols[routes.len()..] {
            let co = lay
                .coefficients(inst, c)
                .into_iter()
                .map(|(r, a)| (rows[r], a));
            routes.push(m.try_add_column(c.cost, 0.0.., co).ok()?);
        }
        m.set_option("time_limit", time_limit.max(1e-3));
        let solved = m.try_solve().ok()?;
        let out = (solved.status() == HighsModelStatus::Optimal).then(|| {
            let sol = solved.get_solution();
            let all = sol.columns();
            let art = lay.segs..all.len() - routes.len();
            Solved {
                value: solved.objective_value() + Layout::offset(inst),
                duals: lay.clamp(sol.dual_rows()),
                x: all[all.len() - routes.len()..].to_vec(),
                artificial: all[art].iter().any(|&v| v > 1e-7),
            }
        });
        self.model = Some((solved.into(), rows, rows_now, routes));
        out
    }

    /// The LP's value with the route columns `zero` (indices into the
    /// columns solved over) fixed at 0, from the last solve's basis; the LP
    /// is as before afterwards. `None` before a solve or when HiGHS stops.
    pub fn value_without(
        &mut self,
        inst: &Instance,
        zero: &[usize],
        time_limit: f64,
    ) -> Option<f64> {
        let (mut m, rows, n, routes) = self.model.take()?;
        for &j in zero {
            m.change_column_bounds(routes[j], 0.0..=0.0);
        }
        m.set_option("time_limit", time_limit.max(1e-3));
        let solved = m.try_solve().ok()?;
        let value = (solved.status() == HighsModelStatus::Optimal)
            .then(|| solved.objective_value() + Layout::offset(inst));
        let mut m: highs::Model = solved.into();
        for &j in zero {
            m.change_column_bounds(routes[j], 0.0..);
        }
        self.model = Some((m, rows, n, routes));
        value
    }
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::AtomicBool;

    use super::*;
    use crate::bench::generate::{GenParams, generate};
    use crate::instance::Instance;
    use crate::solve::{bfd, exact::cg, exact::segments, prepare};

    /// The generated 14-event trip of `seed`, its segments and the routes
    /// of its root column generation from the BFD plan (`max_rounds`
    /// rounds at most, no listing).
    fn root_pool(seed: u64, max_rounds: usize) -> (Instance, Vec<Segment>, Vec<Column>) {
        let inst = prepare(&generate(&GenParams::new(14, 0, seed))).expect("compiles");
        let segs = segments::segments(&inst);
        let opts = cg::CgOptions {
            enumerate: 0,
            max_rounds,
            ..cg::CgOptions::default()
        };
        let warm = bfd::bfd_route(&inst);
        let out = cg::root(&inst, &warm, None, &opts, &AtomicBool::new(false));
        (inst, segs, out.pool)
    }

    /// Pricing's reduced cost of every route it returns is the master's
    /// reduced cost of the route's column, charging stops included: what
    /// pricing adds up stop by stop is what the master's rows see.
    #[test]
    fn pricing_finds_the_reduced_costs_of_the_masters_columns() {
        use crate::instance::NEVER_AFTER;
        use crate::solve::exact::column;
        use crate::solve::exact::pricing::{neighbourhoods, price};
        let (mut routes, mut charging) = (0, 0);
        for seed in 0..6u64 {
            let (inst, segs, pool) = root_pool(820 + seed, 3);
            let lay = Layout::new(&inst, &segs, true);
            let lp = solve(&inst, &lay, &pool, false, 10.0, &[]).expect("the LP solves");
            let ng = neighbourhoods(&inst, 128);
            for (s, seg) in segs.iter().enumerate() {
                let p = lay.prices(&inst, &segs, s, &lp.duals);
                let priced = price(
                    &inst,
                    seg,
                    &p,
                    &ng,
                    NEVER_AFTER,
                    40,
                    200_000,
                    None,
                    false,
                    None,
                );
                for (rc, entry, flex, close) in priced.routes {
                    let col = column::build(&inst, &segs, s, entry, &flex, close)
                        .expect("a priced route is a column");
                    let master = lay.reduced(&inst, &col, &lp.duals);
                    assert!(
                        (rc - master).abs() <= 1e-9 * master.abs().max(1.0),
                        "seed {seed} segment {s}: pricing {rc}, master {master}"
                    );
                    routes += 1;
                    charging += usize::from(col.stops.iter().any(|st| st.charge));
                }
            }
        }
        assert!(
            routes >= 100 && charging >= 10,
            "{routes} routes, {charging} charging"
        );
    }

    /// The hot-started LP with routes at 0 has the value of the LP built
    /// afresh without them, and is the same LP again afterwards.
    #[test]
    fn the_hot_started_lp_without_some_routes_is_the_lp_without_them() {
        let mut compared = 0;
        for seed in 0..4u64 {
            let max_rounds = cg::CgOptions::default().max_rounds;
            let (inst, segs, cols) = root_pool(800 + seed, max_rounds);
            let lay = Layout::new(&inst, &segs, true);
            let mut lp = Lp::default();
            let all = lp.solve(&inst, &lay, &cols, 10.0).expect("the LP solves");
            let cold = solve(&inst, &lay, &cols, false, 10.0, &[]).expect("the LP solves");
            assert!((all.value - cold.value).abs() <= 1e-7, "seed {seed}");
            // Every third route, every second one, the routes of one segment.
            let sets: Vec<Vec<usize>> = vec![
                (0..cols.len()).step_by(3).collect(),
                (1..cols.len()).step_by(2).collect(),
                (0..cols.len()).filter(|&j| cols[j].seg == 0).collect(),
            ];
            for zero in sets {
                let hot = lp.value_without(&inst, &zero, 10.0).expect("re-solves");
                let kept: Vec<Column> = (0..cols.len())
                    .filter(|j| !zero.contains(j))
                    .map(|j| cols[j].clone())
                    .collect();
                let cold = solve(&inst, &lay, &kept, false, 10.0, &[]).expect("solves");
                assert!(
                    (hot - cold.value).abs() <= 1e-7 * cold.value.abs().max(1.0),
                    "seed {seed}: hot {hot} cold {}",
                    cold.value
                );
                compared += 1;
            }
            let again = lp.value_without(&inst, &[], 10.0).expect("re-solves");
            assert!(
                (again - all.value).abs() <= 1e-7,
                "seed {seed}: not restored"
            );
        }
        assert_eq!(compared, 12);
    }
}

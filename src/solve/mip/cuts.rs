//! Root cutting planes: subtour elimination constraints separated from the
//! LP relaxation by minimum cuts. The time constraints already forbid
//! subtours in integer solutions, but their big-M relaxation is weak; these
//! cuts give the LP the strength of the assignment + subtour bound. They
//! are valid for every route, so the optimum is unchanged.
//!
//! Two families, both "every set S not holding the start is entered as
//! often as its members are visited" (and "… not holding the end is left"):
//!
//! - on events (all nodes of an event together, visited once):
//!   `x(δ⁻(S)) ≥ 1` for S holding all nodes of some event;
//! - on nodes (a candidate in a segment, visited `y_v` = its in-flow times):
//!   `x(δ⁻(S)) ≥ y_v` for v ∈ S (the generalised TSP's cut).

use std::collections::{HashSet, VecDeque};
use std::time::Instant;

use super::ffi::{self, Watch};
use super::model::{Model, Row, Sense, Tag};
use super::prep::Prep;

/// Rounds of separation at most.
const MAX_ROUNDS: usize = 60;

/// Rounds over which the bound must move ...
const STALL_ROUNDS: usize = 3;

/// ... by this share of the gap (or, without an upper bound, of the bound).
const STALL_SHARE: f64 = 0.02;

/// A cut must be violated by this much to be added.
const MIN_VIOLATION: f64 = 0.02;

/// At most this many cuts per round.
const MAX_PER_ROUND: usize = 100;

/// A cut whose slack at the last LP point is at most this is kept.
const BINDING: f64 = 1e-6;

/// Capacities below this carry no flow.
const EPS: f64 = 1e-9;

/// Adds subtour cuts to `m` until none is violated, the bound stalls (the
/// last [`STALL_ROUNDS`] rounds closed less than [`STALL_SHARE`] of the gap
/// to `upper`, the warm start's objective without the offset), the rounds
/// run out, the deadline (if any) passes or `watch` is cancelled; returns
/// how many were kept (those binding at the last LP point) and how many
/// binaries were then fixed by reduced cost against `warm` (the point whose
/// objective is `upper`; see [`fixing`](super::fixing)).
pub(crate) fn add_subtour_cuts(
    m: &mut Model,
    p: &Prep,
    watch: &Watch,
    deadline: Option<Instant>,
    upper: Option<f64>,
    warm: Option<&[f64]>,
) -> (usize, usize) {
    let mut relaxed = m.clone();
    for c in &mut relaxed.cols {
        c.integer = false;
    }
    let Ok(mut lp) = super::run::to_highs(&relaxed) else {
        return (0, 0);
    };
    lp.set_option("threads", 1);
    let mut seen: HashSet<(Vec<bool>, Option<usize>, bool)> = HashSet::new();
    let mut pool: Vec<Row> = Vec::new();
    let mut last: Option<Vec<f64>> = None;
    // Row duals of the last LP and how many cuts it had.
    let mut duals: Option<(Vec<f64>, usize)> = None;
    let mut bounds: Vec<f64> = Vec::new();
    for _ in 0..MAX_ROUNDS {
        let left = deadline.map(|d| d.saturating_duration_since(Instant::now()));
        if left.is_some_and(|l| l.is_zero()) || watch.cancelled() {
            break;
        }
        if let Some(l) = left {
            lp.set_option("time_limit", l.as_secs_f64());
        }
        let Ok(solved) = ffi::solve(lp, watch) else {
            break;
        };
        if solved.status() != highs::HighsModelStatus::Optimal {
            break;
        }
        let solution = solved.get_solution();
        let x = solution.columns().to_vec();
        duals = Some((solution.dual_rows().to_vec(), pool.len()));
        let bound = solved.objective_value();
        if let Some(&before) = bounds
            .len()
            .checked_sub(STALL_ROUNDS)
            .and_then(|k| bounds.get(k))
        {
            let scale = upper.map_or(bound.abs() * 1e-2, |u| u - bound).max(1e-9);
            if bound - before < STALL_SHARE * scale {
                last = Some(x);
                break;
            }
        }
        bounds.push(bound);
        let cuts = separate(m, p, &x, &mut seen);
        last = Some(x);
        lp = highs::Model::from(solved);
        if cuts.is_empty() {
            break;
        }
        for row in cuts {
            if !ffi::add_row(&mut lp, &row) {
                break;
            }
            pool.push(row);
        }
    }
    // Keep the cuts that bind at the last LP point: the rest only cost HiGHS time.
    let Some(x) = last else { return (0, 0) };
    let fixed = match (duals, upper, warm) {
        (Some((y, in_lp)), Some(upper), Some(warm)) => {
            let mut rows: Vec<Row> = m.rows.clone();
            rows.extend(pool[..in_lp].iter().cloned());
            let refs: Vec<&Row> = rows.iter().collect();
            super::fixing::fix_by_reduced_cost(m, &refs, &y, upper, warm)
        }
        _ => 0,
    };
    let before = m.rows.len();
    m.rows.extend(
        pool.into_iter()
            .filter(|r| r.terms.iter().map(|&(j, a)| a * x[j]).sum::<f64>() <= r.rhs + BINDING),
    );
    (m.rows.len() - before, fixed)
}

/// A sparse flow network with residual capacities.
struct Net {
    adj: Vec<Vec<usize>>,
    to: Vec<usize>,
    cap: Vec<f64>,
}

impl Net {
    fn new(vertices: usize, edges: &[(usize, usize, f64)]) -> Net {
        let mut net = Net {
            adj: vec![Vec::new(); vertices],
            to: Vec::new(),
            cap: Vec::new(),
        };
        for &(a, b, c) in edges {
            for (u, v, c) in [(a, b, c), (b, a, 0.0)] {
                net.adj[u].push(net.to.len());
                net.to.push(v);
                net.cap.push(c);
            }
        }
        net
    }

    /// Maximum flow from `s` to `t` up to `want` (Edmonds–Karp) and the
    /// vertices reachable from `s` in the residual network.
    fn max_flow(&self, s: usize, t: usize, want: f64) -> (f64, Vec<bool>) {
        let mut cap = self.cap.clone();
        let mut total = 0.0;
        loop {
            let mut via = vec![usize::MAX; self.adj.len()];
            let mut seen = vec![false; self.adj.len()];
            seen[s] = true;
            let mut queue = VecDeque::from([s]);
            while let Some(u) = queue.pop_front() {
                for &e in &self.adj[u] {
                    let v = self.to[e];
                    if !seen[v] && cap[e] > EPS {
                        seen[v] = true;
                        via[v] = e;
                        queue.push_back(v);
                    }
                }
            }
            if !seen[t] || total >= want {
                return (total, seen);
            }
            let mut push = f64::INFINITY;
            let mut v = t;
            while v != s {
                let e = via[v];
                push = push.min(cap[e]);
                v = self.to[e ^ 1];
            }
            let mut v = t;
            while v != s {
                let e = via[v];
                cap[e] -= push;
                cap[e ^ 1] += push;
                v = self.to[e ^ 1];
            }
            total += push;
        }
    }
}

/// The violated cuts at an LP point, most violated first, skipping sets
/// already cut.
fn separate(
    m: &Model,
    p: &Prep,
    x: &[f64],
    seen: &mut HashSet<(Vec<bool>, Option<usize>, bool)>,
) -> Vec<Row> {
    let nn = p.nodes.len();
    let flows: Vec<f64> = p
        .arcs
        .iter()
        .enumerate()
        .map(|(a, _)| x[m.idx.x[a]].max(0.0))
        .collect();
    let mut inflow = vec![0.0; nn];
    for (arc, f) in p.arcs.iter().zip(&flows) {
        inflow[arc.to] += f;
    }
    // Node network, plus one vertex per event joined to its nodes (for the event cuts).
    let mut edges: Vec<(usize, usize, f64)> = p
        .arcs
        .iter()
        .zip(&flows)
        .filter(|(_, f)| **f > EPS)
        .map(|(a, f)| (a.from, a.to, *f))
        .collect();
    let forward = Net::new(nn + p.n, &edges_with_events(p, &edges));
    for e in &mut edges {
        *e = (e.1, e.0, e.2);
    }
    let backward = Net::new(nn + p.n, &edges_with_events(p, &edges));
    let mut found: Vec<(f64, Vec<bool>, Option<usize>, bool)> = Vec::new();
    let mut targets: Vec<(usize, Option<usize>, f64)> =
        (0..p.n).map(|i| (nn + i, None, 1.0)).collect();
    targets.extend(
        (1..nn)
            .filter(|&v| v != p.end && inflow[v] > MIN_VIOLATION)
            .map(|v| (v, Some(v), inflow[v])),
    );
    for (t, node, need) in targets {
        for (entering, net, source) in [(true, &forward, 0), (false, &backward, p.end)] {
            let (flow, reach) = net.max_flow(source, t, need);
            if flow < need - MIN_VIOLATION {
                // S: the vertices cut off from the start (or from the end, backwards).
                let set: Vec<bool> = (0..nn).map(|v| !reach[v]).collect();
                if seen.insert((set.clone(), node, entering)) {
                    found.push((need - flow, set, node, entering));
                }
            }
        }
    }
    found.sort_by(|a, b| b.0.total_cmp(&a.0));
    found.truncate(MAX_PER_ROUND);
    found
        .into_iter()
        .map(|(_, set, node, entering)| row(m, p, &set, node, entering))
        .collect()
}

/// The node network's edges plus, per event, an uncapacitated edge from
/// each of its nodes to the event's vertex (the sink of the event cuts, in
/// both directions of search).
fn edges_with_events(p: &Prep, edges: &[(usize, usize, f64)]) -> Vec<(usize, usize, f64)> {
    let nn = p.nodes.len();
    let mut out = edges.to_vec();
    for (i, nodes) in p.ev_nodes.iter().enumerate() {
        out.extend(nodes.iter().map(|&v| (v, nn + i, f64::INFINITY)));
    }
    out
}

/// `x(δ⁻(S)) ≥ 1` (event cut) or `x(δ⁻(S)) − y_v ≥ 0` (node cut); leaving S
/// when not `entering`.
fn row(m: &Model, p: &Prep, set: &[bool], node: Option<usize>, entering: bool) -> Row {
    let mut terms: Vec<(usize, f64)> = Vec::new();
    let mut add = |col: usize, a: f64| match terms.iter_mut().find(|t| t.0 == col) {
        Some(t) => t.1 += a,
        None => terms.push((col, a)),
    };
    for (a, arc) in p.arcs.iter().enumerate() {
        let crosses = if entering {
            !set[arc.from] && set[arc.to]
        } else {
            set[arc.from] && !set[arc.to]
        };
        if crosses {
            add(m.idx.x[a], 1.0);
        }
        let at_node = node.is_some_and(|v| if entering { arc.to == v } else { arc.from == v });
        if at_node {
            add(m.idx.x[a], -1.0);
        }
    }
    terms.retain(|t| t.1 != 0.0);
    let rhs = if node.is_some() { 0.0 } else { 1.0 };
    Row {
        terms,
        sense: Sense::Ge,
        rhs,
        tag: Tag::Subtour,
    }
}

//! Branch-and-price over segment routes (docs/mip.md, "Branching"): when
//! the root's column generation and listing leave a gap, the plans are
//! split by where an event is done, at which place, whether it charges
//! there, and how a segment closes; each part is a restriction of the
//! segments that pricing and listing respect, solved by [`cg::node`] in
//! best-first order. A part whose bound reaches the best plan is closed;
//! the bound of the whole is the least over the parts left open.

use std::cmp::Ordering as Order;
use std::collections::{BTreeMap, BinaryHeap, HashSet};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex, PoisonError};
use std::time::Instant;

use super::cg::{self, CgOptions, CgOutcome, Hot};
use super::column::{self, Column, Key};
use super::master::{self, Layout};
use super::options::Duals;
use super::segments::{self, Segment};
use crate::eval::{Cost, Stop};
use crate::instance::Instance;

/// Search steps per segment at most when listing a part's gap.
const PART_LIST_STEPS: u64 = 50_000;

/// The parts' listings that may not fit per one that fits (and before the
/// first), after which the parts stop listing ([`Tree::lists`]).
const LIST_MISSES: usize = 8;

/// Parts solved before the integer master over the pool first runs (then
/// at three times as many parts each time; runs with a deadline and
/// threads to spare only).
const PRIMAL_EVERY: usize = 16;

/// Seconds the integer master over the pool may take at most.
const PRIMAL_S: f64 = 1.0;

/// A share of a route's LP value below which it counts as zero.
const EPS: f64 = 1e-6;

/// An open part of the plans: the segments as restricted, and the bound
/// of the part it was split from.
struct Open {
    bound: f64,
    order: usize,
    segs: Vec<Segment>,
    /// The duals of the part it was split from.
    duals: Option<Arc<Duals>>,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Order::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Order> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    /// The least bound first (a max-heap of the reverse), then the oldest.
    fn cmp(&self, o: &Self) -> Order {
        o.bound
            .total_cmp(&self.bound)
            .then_with(|| o.order.cmp(&self.order))
    }
}

/// The root, then branch-and-price while a gap is left, within
/// `opts.deadline` and `opts.max_nodes` nodes after the root. The outcome
/// is the root's, with the best plan, the bound of the whole tree and
/// `tree` filled in.
pub fn solve(
    inst: &Instance,
    warm: &[Stop],
    upper: Option<f64>,
    opts: &CgOptions,
    cancel: &AtomicBool,
) -> CgOutcome {
    if let Some(why) = segments::decline(inst) {
        return cg::declined(&why);
    }
    let segs = segments::segments(inst);
    let (mut root, mut tail) = cg::columns(inst, &segs, Vec::new(), warm, upper, opts, cancel);
    let deadline = opts.tree_deadline.or(opts.deadline);
    // With a deadline and threads to spare, the root's gap is closed (its
    // integer master and listing) beside the tree; else first, as a node's.
    let beside = opts.threads > 1 && opts.max_nodes > 0 && deadline.is_some();
    let close = |root: CgOutcome, tail: Option<cg::Tail>| match tail {
        Some(t) => t.close(root),
        None => root,
    };
    if !beside {
        root = close(root, tail.take());
    }
    if opts.max_nodes == 0 {
        return root;
    }
    // Only a feasible plan bounds the tree (the integer master of a root
    // that did not converge may use artificial columns).
    let best: Option<(Vec<Stop>, Cost)> = root.plan.clone().filter(|p| p.1.feasible());
    let mut u = upper
        .into_iter()
        .chain(best.as_ref().map(|b| b.1.objective));
    let Some(mut ub) = u.next() else {
        return close(root, tail);
    };
    ub = u.fold(ub, f64::min);
    let Some(root_bound) = node_bound(&root) else {
        return close(root, tail);
    };
    if root.proven || root.infeasible || super::proves(ub, root_bound) {
        root.proven |= super::proves(ub, root_bound);
        return close(root, tail);
    }
    let full = narrowed(segs.clone(), &root);
    // Below the root a listing only where it is cheap (`part_list`).
    // Nodes are solved side by side, each pricing on one thread.
    let child = CgOptions {
        enumerate: opts.part_list,
        part: true,
        list_steps: PART_LIST_STEPS,
        cut_rounds: opts.part_cuts,
        threads: 1,
        // The tree's LPs are hot unless they are hot nowhere.
        hot: if opts.hot == Hot::Off {
            Hot::Off
        } else {
            Hot::All
        },
        deadline,
        ..*opts
    };
    let mut tree = Tree::new(best, ub);
    let pool = std::mem::take(&mut root.pool);
    tree.add(pool.clone());
    let root_lp = root.lp;
    // The split is chosen with the best plan at the time: strong
    // branching caps each part's rise at it, and a loose cap ranks the
    // splits by rises no plan needs.
    let (root_x, root_cg_duals) = (&root.x, &root.duals);
    let root_split = |ub: f64| {
        let (cols, x) = usable(inst, &full, (&pool, root_x, root_cg_duals), ub, opts);
        split(inst, &full, &cols, &x, root_lp, ub, opts, cancel)
    };
    let root_duals = root.duals.clone().map(Arc::new);
    let run = Run {
        inst,
        warm,
        child: &child,
        opts,
        cancel,
        full: &full,
        root_duals: root.duals.as_ref(),
    };
    if beside {
        let first = tail.map(|t| (t, root.clone()));
        let (grown, closed) =
            run.as_workers_free_up(tree, (root_split, root_bound, root_duals), first);
        tree = grown;
        if let Some(closed) = closed {
            root = closed;
        }
    } else {
        tree.file_split(root_split(tree.ub), root_bound, root_duals);
        tree = run.in_batches(tree);
    }
    let open: Vec<f64> = tree
        .heap
        .iter()
        .map(|o| o.bound)
        .chain(tree.stuck.iter().copied())
        .filter(|&b| !super::proves(tree.ub, b))
        .collect();
    let lower = open.iter().copied().fold(tree.ub, f64::min);
    root.tree = (tree.solved, open.len());
    root.listed_parts = tree.listed;
    root.labels += tree.labels;
    root.cuts += tree.cuts;
    root.columns = tree.pool.len();
    if tree.best.as_ref().is_some_and(|b| {
        root.plan
            .as_ref()
            .is_none_or(|p| super::replaces(&b.1, &p.1))
    }) {
        root.plan = tree.best;
    }
    root.bound = Some(root.bound.map_or(lower, |r| r.max(lower)));
    root.proven |= open.is_empty();
    root
}

/// The open parts of the tree and what it found so far.
struct Tree {
    heap: BinaryHeap<Open>,
    /// Parts opened so far (the order of the next one).
    order: usize,
    /// Bounds of parts left open with no branching candidate.
    stuck: Vec<f64>,
    /// The routes found so far, each once.
    pool: Vec<Arc<Column>>,
    seen: HashSet<Key>,
    /// The best feasible plan found and the objective that bounds the tree.
    best: Option<(Vec<Stop>, Cost)>,
    ub: f64,
    /// Parts taken to be solved.
    solved: usize,
    labels: usize,
    /// Parts whose gap was listed whole, and those whose listing did not fit.
    listed: usize,
    unlisted: usize,
    /// Subset-row cuts the parts added.
    cuts: usize,
}

/// A solved part: its outcome and, unless it closed, its split with the
/// routes found while choosing it.
type Solved = (CgOutcome, Option<(Vec<Vec<Segment>>, Vec<Column>)>);

impl Tree {
    /// A tree with nothing open yet, the best plan `best` and the objective
    /// `ub` that bounds it.
    fn new(best: Option<(Vec<Stop>, Cost)>, ub: f64) -> Tree {
        Tree {
            heap: BinaryHeap::new(),
            order: 0,
            stuck: Vec::new(),
            pool: Vec::new(),
            seen: HashSet::new(),
            best,
            ub,
            solved: 0,
            labels: 0,
            listed: 0,
            unlisted: 0,
            cuts: 0,
        }
    }

    /// Adds the routes not in the pool yet.
    fn add(&mut self, cols: Vec<Column>) {
        for c in cols {
            if self.seen.insert(c.key()) {
                self.pool.push(Arc::new(c));
            }
        }
    }

    /// Opens the parts `children` of a part whose bound is `bound` and
    /// duals `duals`.
    fn open(&mut self, children: Vec<Vec<Segment>>, bound: f64, duals: Option<Arc<Duals>>) {
        for segs in children {
            self.order += 1;
            self.heap.push(Open {
                bound,
                order: self.order,
                segs,
                duals: duals.clone(),
            });
        }
    }

    /// Opens the parts of the split `split` of a part whose bound is
    /// `bound` and duals `duals` (with the routes found choosing it), or
    /// leaves it open without a candidate.
    fn file_split(
        &mut self,
        split: Option<(Vec<Vec<Segment>>, Vec<Column>)>,
        bound: f64,
        duals: Option<Arc<Duals>>,
    ) {
        match split {
            Some((children, found)) => {
                self.add(found);
                self.open(children, bound, duals);
            }
            None => self.stuck.push(bound),
        }
    }

    /// Takes plan `(r, c)` as the best one if it is feasible and better.
    fn offer(&mut self, (r, c): (Vec<Stop>, Cost)) {
        if c.feasible() && c.objective < self.ub {
            self.ub = c.objective;
            self.best = Some((r, c));
        }
    }

    /// Whether the next part lists its gap: while the parts' listings
    /// fit often enough to pay for those that do not (each of those costs
    /// its search steps for nothing: on the 45-event trips of seeds
    /// 1045002 and 1045004 none of 312 and 52 parts' listings fit, and
    /// they took a quarter and an eighth of the tree's time).
    fn lists(&self) -> bool {
        self.unlisted < LIST_MISSES * (1 + self.listed)
    }

    /// The open part of the least bound that the best plan does not close.
    fn take(&mut self) -> Option<Open> {
        while let Some(open) = self.heap.pop() {
            if !super::proves(self.ub, open.bound) {
                self.solved += 1;
                return Some(open);
            }
        }
        None
    }

    /// Files the outcome of part `open`: a better plan, the part closed,
    /// opened again as it was (stopped by the deadline, `out_of_time`),
    /// split, or left open without a candidate.
    fn file(&mut self, open: Open, (mut out, children): Solved, out_of_time: bool) {
        self.labels += out.labels;
        self.listed += usize::from(out.enumerated > 0);
        self.unlisted += usize::from(out.unlisted);
        self.cuts += out.cuts;
        if let Some(plan) = out.plan.take() {
            self.offer(plan);
        }
        let b = node_bound(&out).map_or(open.bound, |b| b.max(open.bound));
        if out.proven || out.infeasible || super::proves(self.ub, b) {
            return;
        }
        self.add(std::mem::take(&mut out.pool));
        match children {
            // Stopped by the deadline before it converged: open as it is.
            _ if !out.converged && out_of_time => self.heap.push(Open { bound: b, ..open }),
            Some(split) => self.file_split(Some(split), b, out.duals.take().map(Arc::new)),
            None => self.stuck.push(b),
        }
    }
}

/// What solving the tree's parts needs.
struct Run<'a> {
    inst: &'a Instance,
    warm: &'a [Stop],
    child: &'a CgOptions,
    opts: &'a CgOptions,
    cancel: &'a AtomicBool,
    /// The root's segments as narrowed by its elimination, and its duals:
    /// what the integer master over the pool is solved over.
    full: &'a [Segment],
    root_duals: Option<&'a Duals>,
}

impl Run<'_> {
    fn out_of_time(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
            || self.child.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// The parts of the least bounds, one per thread, solved side by side,
    /// their outcomes filed in the order they were taken: the tree of one
    /// thread is the tree solved part by part, and without a deadline it is
    /// the same tree on every run.
    fn in_batches(&self, mut tree: Tree) -> Tree {
        let workers = self.opts.threads.max(1);
        loop {
            let room = self.opts.max_nodes.saturating_sub(tree.solved).min(workers);
            if room == 0 || self.out_of_time() {
                return tree;
            }
            let batch: Vec<Open> = (0..room).map_while(|_| tree.take()).collect();
            if batch.is_empty() {
                return tree;
            }
            let (route, ub) = (tree.route(self.warm), tree.ub);
            let pool = &tree.pool;
            let list = tree.lists();
            let outcomes =
                super::side_by_side(&batch, |open| self.part(open, pool, &route, ub, list));
            for (open, solved) in batch.into_iter().zip(outcomes) {
                tree.file(open, solved, self.out_of_time());
            }
        }
    }

    /// One worker per thread, each taking the open part of the least bound
    /// as soon as it is free and filing its outcome when it is solved (no
    /// thread waits for another's part; the tree depends on which part
    /// finishes first, so this is for runs with a deadline only). The
    /// root's split `root` (with its bound and duals) is chosen on this
    /// thread first, with the best plan once the integer master of
    /// `first` has run; `first`, the root's gap closing and its outcome so
    /// far, runs on another beside it (the tree stops if it proves the
    /// root), and its outcome comes back.
    fn as_workers_free_up(
        &self,
        tree: Tree,
        root: (
            impl FnOnce(f64) -> Option<RootSplit>,
            f64,
            Option<Arc<Duals>>,
        ),
        first: Option<(cg::Tail, CgOutcome)>,
    ) -> (Tree, Option<CgOutcome>) {
        // The root's split counts as a part being solved.
        let state = Mutex::new(Shared {
            tree,
            busy: 1,
            stop: false,
            closed: None,
            primal_at: PRIMAL_EVERY,
            primal_busy: false,
            first_plan: first.is_none(),
        });
        let freed = Condvar::new();
        let lock = || state.lock().unwrap_or_else(PoisonError::into_inner);
        let work = || {
            let mut g = lock();
            loop {
                if g.stop || g.tree.solved >= self.opts.max_nodes || self.out_of_time() {
                    break;
                }
                if !g.primal_busy && g.tree.solved >= g.primal_at {
                    g.primal_busy = true;
                    g.primal_at = g.tree.solved * 3;
                    let (pool, ub) = (g.tree.pool.clone(), g.tree.ub);
                    drop(g);
                    let plan = {
                        let _on_panic = Failed(&state, &freed);
                        self.primal(&pool, ub)
                    };
                    g = lock();
                    g.primal_busy = false;
                    if let Some(plan) = plan {
                        g.tree.offer(plan);
                    }
                    continue;
                }
                let Some(open) = g.tree.take() else {
                    if g.busy == 0 {
                        break;
                    }
                    g = freed.wait(g).unwrap_or_else(PoisonError::into_inner);
                    continue;
                };
                g.busy += 1;
                let (pool, route, ub) = (g.tree.pool.clone(), g.tree.route(self.warm), g.tree.ub);
                let list = g.tree.lists();
                drop(g);
                let solved = {
                    let _on_panic = Failed(&state, &freed);
                    self.part(&open, &pool, &route, ub, list)
                };
                g = lock();
                g.busy -= 1;
                g.tree.file(open, solved, self.out_of_time());
                freed.notify_all();
            }
            // Those waiting for parts may stop too.
            freed.notify_all();
        };
        let close = |(tail, out): (cg::Tail, CgOutcome)| {
            let closed = {
                let _on_panic = Failed(&state, &freed);
                tail.close_telling(out, |plan| {
                    let mut g = lock();
                    if let Some(plan) = plan {
                        g.tree.offer(plan.clone());
                    }
                    g.first_plan = true;
                    freed.notify_all();
                })
            };
            let mut g = lock();
            if let Some(plan) = closed.plan.clone() {
                g.tree.offer(plan);
            }
            g.stop |= closed.proven;
            g.closed = Some(closed);
            freed.notify_all();
        };
        std::thread::scope(|sc| {
            let work = &work;
            let mut spare = self.opts.threads.saturating_sub(1);
            if let Some(first) = first {
                let close = &close;
                sc.spawn(move || {
                    close(first);
                    work();
                });
                spare = spare.saturating_sub(1);
            }
            for _ in 0..spare {
                sc.spawn(work);
            }
            let (split, bound, duals) = root;
            let ub = {
                let mut g = lock();
                while !(g.first_plan || g.stop || g.closed.is_some()) {
                    g = freed.wait(g).unwrap_or_else(PoisonError::into_inner);
                }
                g.tree.ub
            };
            let split = {
                let _on_panic = Failed(&state, &freed);
                split(ub)
            };
            {
                let mut g = lock();
                g.tree.file_split(split, bound, duals);
                g.busy -= 1;
                freed.notify_all();
            }
            work();
        });
        let shared = state.into_inner().unwrap_or_else(PoisonError::into_inner);
        (shared.tree, shared.closed)
    }

    /// The plan of the integer master over the routes of `pool` that a
    /// plan better than `ub` may use by the root's duals, solved within
    /// [`PRIMAL_S`] (a plan only: the routes of the parts found so far
    /// often hold a better plan than any part's own LP or listing gave).
    fn primal(&self, pool: &[Arc<Column>], ub: f64) -> Option<(Vec<Stop>, Cost)> {
        let lay = Layout::new(self.inst, self.full, self.opts.caps);
        let cols: Vec<Column> = pool
            .iter()
            .filter(|c| lay.may_use(self.inst, self.root_duals, c, ub))
            .map(|c| Column::clone(c))
            .collect();
        let limit = PRIMAL_S.min(cg::left(self.child));
        cg::pool_plan(self.inst, &lay, &cols, limit)
    }

    /// Solves part `open` from the routes of `pool` that fit it and the
    /// plan `route`, with the best plan's objective `ub`: its outcome and,
    /// unless it closed, its split (with `ub` or the part's own plan,
    /// whichever is better); its gap is listed only if `list`
    /// ([`Tree::lists`]).
    fn part(
        &self,
        open: &Open,
        pool: &[Arc<Column>],
        route: &[Stop],
        ub: f64,
        list: bool,
    ) -> Solved {
        let (inst, opts) = (self.inst, self.opts);
        let unlisted;
        let child = if list {
            self.child
        } else {
            unlisted = CgOptions {
                enumerate: 0,
                ..*self.child
            };
            &unlisted
        };
        // The routes of the pool that fit the part and that a plan better
        // than `ub` may use by the parent's duals.
        let lay = Layout::new(inst, &open.segs, opts.caps);
        let seed: Vec<Column> = pool
            .iter()
            .filter(|c| column::fits(&open.segs[c.seg], c))
            .filter(|c| lay.may_use(inst, open.duals.as_deref(), c, ub))
            .map(|c| Column::clone(c))
            .collect();
        let out = cg::node(inst, &open.segs, seed, route, Some(ub), child, self.cancel);
        let ub = out
            .plan
            .as_ref()
            .filter(|p| p.1.feasible())
            .map_or(ub, |p| p.1.objective.min(ub));
        let b = node_bound(&out).map_or(open.bound, |b| b.max(open.bound));
        let closed = out.proven || out.infeasible || super::proves(ub, b);
        let children = (!closed)
            .then(|| {
                let narrow = narrowed(open.segs.clone(), &out);
                let (cols, x) = usable(inst, &narrow, (&out.pool, &out.x, &out.duals), ub, opts);
                split(inst, &narrow, &cols, &x, out.lp, ub, opts, self.cancel)
            })
            .flatten();
        (out, children)
    }
}

impl Tree {
    /// The plan the parts start from: the best one, or the warm start.
    fn route(&self, warm: &[Stop]) -> Vec<Stop> {
        self.best.as_ref().map_or(warm.to_vec(), |b| b.0.clone())
    }
}

/// The tree as the workers share it, how many of them are solving a part,
/// whether they stop (one of them panicked, or the root is proven), and
/// the outcome of the root's gap closing once it is done.
struct Shared {
    tree: Tree,
    busy: usize,
    stop: bool,
    closed: Option<CgOutcome>,
    /// Parts solved at which the integer master over the pool runs next,
    /// and whether a worker is running it.
    primal_at: usize,
    primal_busy: bool,
    /// The root's integer master has run (the root's split waits for its
    /// plan), or none runs beside the tree.
    first_plan: bool,
}

/// A split: the parts, and the routes found choosing it.
type RootSplit = (Vec<Vec<Segment>>, Vec<Column>);

/// Stops the workers when dropped by a panic, so that the others do not
/// wait for the part that never comes.
struct Failed<'a>(&'a Mutex<Shared>, &'a Condvar);

impl Drop for Failed<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.lock().unwrap_or_else(PoisonError::into_inner).stop = true;
            self.1.notify_all();
        }
    }
}

/// The columns of a node (over segments `segs`: its columns, their LP
/// values and its duals) that its LP solution uses or that a plan better
/// than `ub` may use by its duals, with their LP values.
fn usable(
    inst: &Instance,
    segs: &[Segment],
    (cols, x, duals): (&[Column], &[f64], &Option<Duals>),
    ub: f64,
    opts: &CgOptions,
) -> (Vec<Column>, Vec<f64>) {
    let lay = Layout::new(inst, segs, opts.caps);
    cols.iter()
        .enumerate()
        .map(|(j, c)| (c, x.get(j).copied().unwrap_or(0.0)))
        .filter(|&(c, v)| v > EPS || lay.may_use(inst, duals.as_ref(), c, ub))
        .map(|(c, v)| (c.clone(), v))
        .unzip()
}

/// The bound a node's outcome gives for the plans of the node better than
/// the upper bound it was solved with.
fn node_bound(out: &CgOutcome) -> Option<f64> {
    match (out.lagrangian, out.bound) {
        (Some(l), Some(b)) => Some(l.max(b)),
        (l, b) => l.or(b),
    }
}

/// What a branching decision splits on: the kind (see [`split`]) and its key.
type Candidate = (usize, (usize, usize, usize));

/// The two parts the LP solution `x` (over the first columns of `cols`)
/// is split into, each as restricted segments. Without strong branching
/// (`strong` ≤ 1): by the most fractional of, in turn, an event's segment,
/// its place there, its charging there, the closer's charging and the
/// closer's place. With it: of the `strong` most fractional of all of
/// these, the one whose two parts' restricted master LPs (over the columns
/// of `cols` that fit them) rise most above `parent`, the product of the
/// two rises (Achterberg's product score), each capped at `ub`; past the
/// tree's deadline only the first of them is tried. With `probe` > 0, the
/// best `probe` of them by that score are scored again with their parts'
/// LPs after heuristic pricing (`cg::node` with `heuristic_only`), and the
/// routes those found for the chosen split come back with it. `None`
/// when all of these are whole (routes that differ only in order), or the
/// LP used no route.
#[allow(clippy::too_many_arguments)]
fn split(
    inst: &Instance,
    segs: &[Segment],
    cols: &[Column],
    x: &[f64],
    parent: Option<f64>,
    ub: f64,
    opts: &CgOptions,
    cancel: &AtomicBool,
) -> Option<(Vec<Vec<Segment>>, Vec<Column>)> {
    let cands = candidates(segs, cols, x);
    let first = cands.first()?;
    let (Some(parent), true) = (parent, opts.strong > 1 && cands.len() > 1) else {
        let (kind, (a, b, c)) = first.1;
        return Some((children(segs, kind, a, b, c), Vec::new()));
    };
    let mut by_share = cands.clone();
    by_share.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
    let lay = Layout::new(inst, segs, opts.caps);
    let deadline = opts.tree_deadline.or(opts.deadline);
    let left = || {
        deadline.map_or(STRONG_LP_S, |d| {
            d.saturating_duration_since(Instant::now()).as_secs_f64()
        })
    };
    // The parts' LPs are the parent's with the routes that do not fit them
    // at 0, each re-solved from the parent's basis.
    let mut lp = master::Lp::default();
    let solved = lp
        .solve(inst, &lay, cols, STRONG_LP_S.min(left()))
        .is_some();
    let mut best: Option<(f64, Vec<Vec<Segment>>)> = None;
    let mut scored: Vec<(f64, Vec<Vec<Segment>>)> = Vec::new();
    for &(_, (kind, (a, b, c))) in by_share.iter().take(opts.strong) {
        if left() <= 0.0 && best.is_some() {
            break;
        }
        let kids = children(segs, kind, a, b, c);
        let mut rise = |part: &[Segment]| {
            let zero: Vec<usize> = (0..cols.len())
                .filter(|&j| !column::fits(&part[cols[j].seg], &cols[j]))
                .collect();
            let v = solved
                .then(|| lp.value_without(inst, &zero, STRONG_LP_S.min(left())))
                .flatten()
                .map_or(ub, |v| v.min(ub));
            (v - parent).max(1e-9)
        };
        let score = rise(&kids[0]) * rise(&kids[1]);
        // Ties (within the LPs' round-off) go to the first candidate.
        if best.as_ref().is_none_or(|b| score > b.0 * (1.0 + TIE)) {
            best = Some((score, kids.clone()));
        }
        scored.push((score, kids));
    }
    if opts.probe == 0 || scored.len() < 2 || left() <= 0.0 {
        return best.map(|b| (b.1, Vec::new()));
    }
    // The best by the restricted LPs, scored again by their parts' LPs
    // after heuristic pricing (the restricted LPs lack the routes a part
    // needs most: measured, a part predicted to rise by 0.036 rose by 0).
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    scored.truncate(opts.probe);
    let probe_opts = CgOptions {
        enumerate: 0,
        threads: 1,
        heuristic_only: true,
        max_rounds: PROBE_ROUNDS,
        max_nodes: 0,
        hot: Hot::All,
        deadline,
        ..*opts
    };
    let mut chosen: Option<(f64, Vec<Vec<Segment>>, Vec<Column>)> = None;
    for (_, kids) in scored {
        if left() <= 0.0 && chosen.is_some() {
            break;
        }
        let mut found = Vec::new();
        let mut rise = |part: &[Segment]| {
            let seed: Vec<Column> = cols
                .iter()
                .filter(|c| column::fits(&part[c.seg], c))
                .cloned()
                .collect();
            let known = seed.len();
            let out = cg::node(inst, part, seed, &[], Some(ub), &probe_opts, cancel);
            found.extend(out.pool.into_iter().skip(known));
            (out.lp.map_or(ub, |v| v.min(ub)) - parent).max(1e-9)
        };
        let score = rise(&kids[0]) * rise(&kids[1]);
        if chosen.as_ref().is_none_or(|b| score > b.0 * (1.0 + TIE)) {
            chosen = Some((score, kids, found));
        }
    }
    chosen.map(|c| (c.1, c.2))
}

/// Rounds of heuristic pricing a probed part gets at most.
const PROBE_ROUNDS: usize = 10;

/// Relative difference below which two strong-branching scores tie.
const TIE: f64 = 1e-6;

/// Seconds one strong-branching LP may take at most.
const STRONG_LP_S: f64 = 1.0;

/// The fractional shares of `x`, each with how fractional it is
/// (min(v, 1 − v)), in [`split`]'s order: by kind, then the most
/// fractional first.
fn candidates(segs: &[Segment], cols: &[Column], x: &[f64]) -> Vec<(f64, Candidate)> {
    // Shares keyed by what they decide, in a fixed order.
    let mut share: [BTreeMap<(usize, usize, usize), f64>; 5] = Default::default();
    for (c, &v) in cols.iter().zip(x) {
        if v <= EPS {
            continue;
        }
        let s = c.seg;
        let closes = segs[s].closer.is_some();
        let flex = if closes {
            c.stops.len() - 1
        } else {
            c.stops.len()
        };
        for st in &c.stops[..flex] {
            let (e, l) = (st.ev as usize, st.loc as usize);
            *share[0].entry((e, s, 0)).or_default() += v;
            *share[1].entry((e, s, l)).or_default() += v;
            if st.charge {
                *share[2].entry((e, s, 0)).or_default() += v;
            }
        }
        if let Some(st) = c.stops.get(flex) {
            if st.charge {
                *share[3].entry((s, 0, 0)).or_default() += v;
            } else {
                share[3].entry((s, 0, 0)).or_default();
            }
            *share[4].entry((s, st.loc as usize, 0)).or_default() += v;
        }
    }
    let mut out = Vec::new();
    for (kind, m) in share.iter().enumerate() {
        let mut part: Vec<(f64, Candidate)> = m
            .iter()
            .filter(|&(_, &v)| v > EPS && v < 1.0 - EPS)
            .map(|(&key, &v)| (v.min(1.0 - v), (kind, key)))
            .collect();
        part.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
        out.extend(part);
    }
    out
}

/// The two restrictions of `segs` for the chosen share (see [`split`]).
fn children(segs: &[Segment], kind: usize, a: usize, b: usize, c: usize) -> Vec<Vec<Segment>> {
    let (mut no, mut yes) = (segs.to_vec(), segs.to_vec());
    match kind {
        // Event a in segment b, or not.
        0 => {
            no[b].nodes.retain(|n| n.0 != a);
            for (s, seg) in yes.iter_mut().enumerate() {
                if s != b {
                    seg.nodes.retain(|n| n.0 != a);
                }
            }
        }
        // Event a at place c in segment b, or not.
        1 => {
            no[b].nodes.retain(|&n| n != (a, c));
            for (s, seg) in yes.iter_mut().enumerate() {
                seg.nodes.retain(|&n| n.0 != a || (s == b && n.1 == c));
            }
        }
        // Event a charging in segment b, or not.
        2 => {
            no[b].no_charge |= 1u128 << a;
            yes[b].must_charge |= 1u128 << a;
            for (s, seg) in yes.iter_mut().enumerate() {
                if s != b {
                    seg.nodes.retain(|n| n.0 != a);
                }
            }
        }
        // Segment a's closer charging, or not.
        3 => {
            no[a].closer_charge = Some(false);
            yes[a].closer_charge = Some(true);
        }
        // Segment a's closer at place b, or not.
        _ => {
            no[a].closer_locs.retain(|&l| l != b);
            yes[a].closer_locs.retain(|&l| l == b);
        }
    }
    vec![no, yes]
}

/// The segments without the nodes that a node's reduced-cost elimination
/// dropped (no plan of it better than the upper bound visits them; the
/// upper bound only falls, so this holds for its parts too), each priced
/// from where the node's pricing ended up starting.
fn narrowed(mut segs: Vec<Segment>, out: &CgOutcome) -> Vec<Segment> {
    if let Some(allowed) = &out.allowed {
        for (seg, keep) in segs.iter_mut().zip(allowed) {
            seg.nodes.retain(|n| keep.contains(n));
        }
    }
    for (seg, &start) in segs.iter_mut().zip(&out.starts) {
        seg.start = start;
    }
    segs
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::AtomicBool;

    use super::*;
    use crate::bench::generate::{GenParams, generate};
    use crate::solve::exact::segments::Start;
    use crate::solve::{bfd, prepare};

    /// The parts list their gaps until `LIST_MISSES` listings did not fit
    /// before one did, and each one that fits buys `LIST_MISSES` more.
    #[test]
    fn parts_stop_listing_once_their_listings_keep_not_fitting() {
        let mut tree = Tree::new(None, 1.0);
        let file = |tree: &mut Tree, fits: bool| {
            let out = CgOutcome {
                enumerated: usize::from(fits),
                unlisted: !fits,
                proven: true,
                ..CgOutcome::default()
            };
            let open = Open {
                bound: 0.0,
                order: 0,
                segs: Vec::new(),
                duals: None,
            };
            tree.file(open, (out, None), false);
        };
        for _ in 0..LIST_MISSES {
            assert!(tree.lists());
            file(&mut tree, false);
        }
        assert!(
            !tree.lists(),
            "{LIST_MISSES} misses and no fit: no more listing"
        );
        file(&mut tree, true);
        for _ in 0..LIST_MISSES {
            assert!(tree.lists());
            file(&mut tree, false);
        }
        assert!(!tree.lists(), "one fit buys {LIST_MISSES} more misses only");
    }

    /// With a label limit that stops elementary pricing, the segments
    /// priced by the smaller ng-routes instead start their parts there; the
    /// tree's bound still holds and, where it closes, its plan is the one
    /// the default tree proves optimal.
    #[test]
    fn parts_priced_by_ng_routes_where_elementary_pricing_stopped_still_bound_the_optimum() {
        let (mut relaxed, mut closed) = (0, 0);
        // Trips where the limit stops elementary pricing on some segment and
        // the tree closes within 60 parts.
        for seed in 742..745u64 {
            let (inst, warm) = trip(seed);
            let cancel = AtomicBool::new(false);
            let tree = |max_labels: usize| {
                let opts = CgOptions {
                    enumerate: 0,
                    max_nodes: 60,
                    max_labels,
                    ..CgOptions::default()
                };
                solve(&inst, &warm, None, &opts, &cancel)
            };
            let full = tree(CgOptions::default().max_labels);
            let Some(f) = proven_at(&full) else {
                continue;
            };
            let small = tree(LIMIT);
            relaxed += small
                .starts
                .iter()
                .filter(|&&s| s == Start::Relaxed)
                .count();
            closed += usize::from(bounds_and_closes_at(seed, &small, f));
            eprintln!(
                "seed {seed}: f {f:.6} bound {:?} starts {:?} tree {:?}",
                small.bound, small.starts, small.tree
            );
        }
        assert!(relaxed > 0, "no segment was priced by the ng-routes");
        assert!(closed > 0, "no tree closed with the small limit");
    }

    const LIMIT: usize = 400;

    /// The generated 14-event trip of `seed` and its BFD plan.
    fn trip(seed: u64) -> (Instance, Vec<Stop>) {
        let inst = prepare(&generate(&GenParams::new(14, 0, seed))).expect("compiles");
        let warm = bfd::bfd_route(&inst);
        (inst, warm)
    }

    /// The optimum a tree proved (`None` where it did not close).
    fn proven_at(out: &CgOutcome) -> Option<f64> {
        out.plan
            .as_ref()
            .filter(|_| out.proven)
            .map(|p| p.1.objective)
    }

    /// Two objectives equal within the tests' tolerance.
    fn same(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-6 * b.abs().max(1e-3)
    }

    /// The tree `out` of the trip of `seed` bounds its optimum `f` from
    /// below and, where it closed, ends at it; whether it closed.
    fn bounds_and_closes_at(seed: u64, out: &CgOutcome, f: f64) -> bool {
        let b = out.bound.unwrap_or(f64::NEG_INFINITY);
        assert!(
            b <= f + 1e-9,
            "seed {seed}: bound {b} above the optimum {f}"
        );
        if out.proven {
            let got = out.plan.as_ref().map_or(f64::INFINITY, |p| p.1.objective);
            assert!(same(got, f), "seed {seed}: {got} vs {f}");
        }
        out.proven
    }

    /// The integer master over a pool of routes (the tree's primal
    /// heuristic) gives a plan the evaluator finds feasible, scored as the
    /// evaluator scores its route, and never below the root's bound.
    #[test]
    fn the_integer_master_over_the_pool_gives_a_feasible_plan_above_the_bound() {
        let mut found = 0;
        for seed in 742..748u64 {
            let (inst, warm) = trip(seed);
            let cancel = AtomicBool::new(false);
            let opts = CgOptions {
                enumerate: 0,
                max_nodes: 0,
                ..CgOptions::default()
            };
            let segs = segments::segments(&inst);
            let root = cg::node(&inst, &segs, Vec::new(), &warm, None, &opts, &cancel);
            let Some(b) = root.bound else {
                continue;
            };
            let lay = Layout::new(&inst, &segs, true);
            let Some((route, cost)) = cg::pool_plan(&inst, &lay, &root.pool, 60.0) else {
                continue;
            };
            assert!(cost.feasible(), "seed {seed}: an infeasible plan");
            let f = crate::eval::evaluate(&inst, &route).objective;
            assert!(
                same(f, cost.objective),
                "seed {seed}: {f} vs {}",
                cost.objective
            );
            assert!(
                cost.objective >= b - 1e-9,
                "seed {seed}: plan {} below the bound {b}",
                cost.objective
            );
            found += 1;
        }
        assert!(found >= 3, "only {found} pools gave a plan");
    }

    /// Parts that separate subset-row cuts of their own (each starts
    /// without any): the tree's bound still holds, a closed tree ends at
    /// the optimum the tree without cuts proves, and cuts are separated.
    #[test]
    fn parts_with_subset_row_cuts_keep_the_optimum_and_the_bound() {
        let (mut cuts, mut compared) = (0, 0);
        for seed in 741..761u64 {
            let (inst, warm) = trip(seed);
            let cancel = AtomicBool::new(false);
            let tree = |part_cuts: usize, max_nodes: usize| {
                let opts = CgOptions {
                    enumerate: 0,
                    part_list: 0,
                    max_nodes,
                    part_cuts,
                    ..CgOptions::default()
                };
                solve(&inst, &warm, None, &opts, &cancel)
            };
            let plain = tree(0, 80);
            let Some(f) = proven_at(&plain).filter(|_| plain.tree.0 > 0) else {
                continue;
            };
            assert_eq!(plain.cuts, 0, "seed {seed}: cuts without cut rounds");
            // The bound of a tree stopped early, and of one run to the end.
            bounds_and_closes_at(seed, &tree(3, 4), f);
            let with = tree(3, 80);
            cuts += with.cuts;
            compared += usize::from(bounds_and_closes_at(seed, &with, f));
            eprintln!(
                "seed {seed}: f {f:.6} parts {} → {} ({} cuts)",
                plain.tree.0, with.tree.0, with.cuts
            );
        }
        assert!(compared >= 2, "only {compared} trees with cuts closed");
        assert!(cuts > 0, "no part separated a cut");
    }

    /// Parts that list the routes of their whole gap and let the integer
    /// master over them decide the part: the tree's bound still holds, a
    /// closed tree ends at the optimum the tree without listing proves, and
    /// some parts are decided that way.
    #[test]
    fn parts_decided_by_listing_their_gap_keep_the_optimum_and_the_bound() {
        let (mut listed, mut fewer, mut compared, mut found) = (0, 0, 0, 0);
        for seed in 742..750u64 {
            let (inst, warm) = trip(seed);
            let cancel = AtomicBool::new(false);
            let tree = |part_list: usize| {
                let opts = CgOptions {
                    enumerate: 0,
                    max_nodes: 80,
                    part_list,
                    ..CgOptions::default()
                };
                solve(&inst, &warm, None, &opts, &cancel)
            };
            let plain = tree(0);
            let Some(f) = proven_at(&plain).filter(|_| plain.tree.0 > 0) else {
                continue;
            };
            let with = tree(2_000);
            assert_eq!(plain.listed_parts, 0, "seed {seed}: listed without a limit");
            listed += with.listed_parts;
            assert!(
                bounds_and_closes_at(seed, &with, f),
                "seed {seed}: not closed within the parts"
            );
            compared += 1;
            fewer += usize::from(with.tree.0 < plain.tree.0);
            // A part whose upper bound is above the optimum must find it
            // when its listing covers the gap.
            let opts = CgOptions {
                part: true,
                enumerate: 2_000,
                list_steps: 50_000,
                max_nodes: 0,
                ..CgOptions::default()
            };
            let upper = f + 0.002 * f.abs();
            let segs = segments::segments(&inst);
            let part = cg::node(&inst, &segs, Vec::new(), &[], Some(upper), &opts, &cancel);
            let b = part.bound.unwrap_or(f64::NEG_INFINITY);
            assert!(b <= f + 1e-9, "seed {seed}: part bound {b} above {f}");
            if part.enumerated > 0 {
                let got = part.plan.as_ref().map_or(f64::INFINITY, |p| p.1.objective);
                assert!(
                    part.proven && same(got, f),
                    "seed {seed}: the listed part gave {got} (proven {}) vs {f}",
                    part.proven
                );
                found += 1;
            }
            eprintln!(
                "seed {seed}: f {f:.6} parts {} → {} ({} listed)",
                plain.tree.0, with.tree.0, with.listed_parts
            );
        }
        assert!(compared >= 2, "only {compared} trees branched and closed");
        assert!(listed > 0, "no part was decided by its listing");
        assert!(fewer > 0, "listing never saved a part");
        assert!(found > 0, "no part above the optimum listed its gap");
    }
}

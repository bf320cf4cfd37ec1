//! The options and the outcome of the root column generation ([`super::root`]).

use std::time::Instant;

use crate::eval::{Cost, Stop};

/// Limits of the root column generation (all deterministic but the deadline).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CgOptions {
    /// Routes listed per segment at most when closing the gap (0: no listing).
    pub enumerate: usize,
    /// A part below the root: its gap is closed by listing the routes of
    /// the whole gap (at most `enumerate` in all, `list_steps` search steps
    /// per segment) and the integer master over those alone, or not at all.
    pub part: bool,
    /// Routes listed in all at most when closing a tree part's gap (0: no
    /// listing below the root).
    pub part_list: usize,
    /// Search steps per segment at most when listing.
    pub list_steps: u64,
    /// Rounds (master LP + pricing of every segment) at most.
    pub max_rounds: usize,
    /// Labels per exact pricing call at most; a segment whose call stops
    /// there takes the weaker bound of the (node, time bucket) relaxation.
    pub max_labels: usize,
    /// Labels per heuristic pricing call at most (columns only).
    pub heuristic_labels: usize,
    /// ng neighbourhood size (128 and more: elementary routes only).
    pub ng: usize,
    /// Elementary pricing by decremental state-space relaxation (the
    /// memory grows with the events found repeated); off: full memory.
    pub dssr: bool,
    /// With `dssr`, each segment is priced with the whole memory first
    /// (within a tenth of the labels) and decrementally only where that stops.
    pub full_first: bool,
    /// The smaller neighbourhood a segment is priced with again when its
    /// exact pricing stops at the label limit (0: none).
    pub ng_fallback: usize,
    /// Routes added per segment and round at most.
    pub keep: usize,
    /// Stop here (the bound so far stays valid).
    pub deadline: Option<Instant>,
    /// The master's cap rows (docs/mip.md, "Day routes"); off only to
    /// measure what they add.
    pub caps: bool,
    /// Rounds of subset-row cut separation at most (0: no cuts).
    pub cut_rounds: usize,
    /// Cuts added per separation round at most.
    pub cuts_per_round: usize,
    /// Rounds of subset-row cut separation at most in each tree part
    /// (`cut_rounds` is the root's; a part starts without cuts).
    pub part_cuts: usize,
    /// Branch-and-price nodes at most after the root (0: the root only).
    pub max_nodes: usize,
    /// Strong branching: the branching candidates whose parts' restricted
    /// master LPs are solved to pick one (0 or 1: the first by the fixed order).
    pub strong: usize,
    /// Of the strong-branching candidates, the best this many by their
    /// restricted LPs are scored again by their parts' LPs after heuristic
    /// pricing (0: none).
    pub probe: usize,
    /// Heuristic pricing only: stop when it finds no route (no bound).
    pub heuristic_only: bool,
    /// The tree stops here (`None`: at `deadline`); the root keeps `deadline`.
    pub tree_deadline: Option<Instant>,
    /// Tree nodes solved side by side, one thread each (1: one at a time).
    pub threads: usize,
    /// Where the master LP of each round is re-solved from the last round's
    /// basis instead of built afresh (docs/benchmarks.md, "Both cores").
    pub hot: Hot,
}

/// Where column generation re-solves its master LP from the last basis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hot {
    /// Nowhere: a fresh model every round.
    Off,
    /// Below the root only.
    Tree,
    /// At the root and below.
    All,
}

impl Default for CgOptions {
    fn default() -> Self {
        CgOptions {
            enumerate: 200_000,
            part: false,
            part_list: 5_000,
            list_steps: 1_000_000,
            max_rounds: 400,
            max_labels: 50_000,
            heuristic_labels: 5_000,
            ng: 128,
            dssr: true,
            full_first: true,
            ng_fallback: 8,
            keep: 20,
            deadline: None,
            caps: true,
            cut_rounds: 0,
            cuts_per_round: 16,
            part_cuts: 0,
            max_nodes: 100_000,
            strong: 16,
            probe: 0,
            heuristic_only: false,
            tree_deadline: None,
            threads: 1,
            hot: Hot::Tree,
        }
    }
}

/// What the root column generation found.
#[derive(Debug, Clone, Default)]
pub struct CgOutcome {
    /// A proven lower bound on f (`None`: no pricing round ran to the end).
    pub bound: Option<f64>,
    /// The last restricted master LP value.
    pub lp: Option<f64>,
    /// No route of negative reduced cost is left (the LP bound is reached).
    pub converged: bool,
    /// Rounds run.
    pub rounds: usize,
    /// Columns generated (the warm start's included).
    pub columns: usize,
    /// Labels created in all pricing calls.
    pub labels: usize,
    /// The best plan the integer master over the columns gave (evaluated).
    pub plan: Option<(Vec<Stop>, Cost)>,
    /// Routes listed within the gap.
    pub enumerated: usize,
    /// A listing of the gap was due and none fit (or the time ran out first).
    pub unlisted: bool,
    /// The bound proves the best plan (the warm start's or `plan`) optimal.
    pub proven: bool,
    /// The master's value of the warm start's plan alone (at most its f:
    /// the gap between the two is what the master's battery relaxation
    /// leaves out of that plan).
    pub warm_master: Option<f64>,
    /// Subset-row cuts added (at the root and, for the tree, in its parts).
    pub cuts: usize,
    /// Why no bound could be computed, if so.
    pub note: Option<String>,
    /// Seconds in the master LPs, pricing, listing and integer masters.
    pub secs: [f64; 4],
    /// Per segment, the flexible (event, location) nodes a plan better than
    /// `upper` can visit there (reduced-cost elimination with the best
    /// round's duals); `None` without an upper bound or an exact round.
    pub allowed: Option<Vec<Vec<(usize, usize)>>>,
    /// Per segment, drives between two allowed nodes that no plan better
    /// than `upper` takes there.
    pub banned: Vec<Vec<crate::solve::mip::Drive>>,
    /// The best Lagrangian bound of a round whose pricing ran to the end,
    /// not capped at `upper` (it holds for the plans better than `upper`).
    pub lagrangian: Option<f64>,
    /// No plan better than `upper` exists (a segment has no such route).
    pub infeasible: bool,
    /// Branch-and-price nodes solved after the root, and those left open
    /// at the end (by the limit, or with no branching candidate).
    pub tree: (usize, usize),
    /// Parts below the root whose gap was listed whole (their integer
    /// master then decides them).
    pub listed_parts: usize,
    /// The columns of the column generation (the listed ones left out).
    pub(crate) pool: Vec<super::column::Column>,
    /// The last master LP's values of the first columns of `pool`.
    pub(crate) x: Vec<f64>,
    /// The duals of the round that gave `lagrangian`, with what they price.
    pub(crate) duals: Option<Duals>,
    /// Per segment, how its exact pricing ended up starting (its parts
    /// start there).
    pub(crate) starts: Vec<super::segments::Start>,
}

/// Duals of the master `y` with each segment's least reduced cost under
/// them (`mins`, without the convexity duals, or a lower bound on it) and
/// the Lagrangian bound they give.
#[derive(Debug, Clone, Default)]
pub(crate) struct Duals {
    pub y: Vec<f64>,
    pub mins: Vec<f64>,
    pub bound: f64,
}

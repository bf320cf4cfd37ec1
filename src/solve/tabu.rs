//! Tabu search (DESIGN §6, the paper's TS).
//!
//! - Start: the BFD plan ([`Tabu::improve`] takes any start).
//! - Neighbourhood: insert moves (a stop taken out and put back elsewhere,
//!   at any candidate of its event; with the same position this switches a
//!   typed event's candidate) and swap moves. Moves that would break the
//!   order of fixed events and separators are never generated
//!   ([`crate::solve::moves`]).
//! - Each iteration takes the best admissible neighbour: every move is
//!   estimated in O(1) from route summaries, the [`TabuParams::confirm`] best
//!   non-tabu ones (and as many tabu ones whose estimate beats the best
//!   known) are evaluated exactly ([`settle`]: kept charge flags, the greedy
//!   charging planner when the range falls short), and the best of those is
//!   applied, even when it is worse than the current plan.
//! - Two tabu lists, one per move type. Insert list: an event moved by an
//!   insert move (or in a block, see below) may not be moved by an insert or
//!   block move again. Swap list: the same two events may not be swapped
//!   again. Tenure N/6, N/4, N/2 or N iterations, N = number of events; the
//!   default N/2 is the paper's best. (Forbidding only the return to the old
//!   predecessor was measured weaker: mean quality 0.989 / 0.995 at N = 30 /
//!   120 against 0.996 / 0.998, and a mean TSPTW gap of 0.87 % against 0.64 %
//!   on n100w60.)
//! - Block moves (two or three consecutive flexible stops, or-opt) are a
//!   form of insert move and share its list; they were added because single
//!   inserts and swaps cannot move two events that only fit together.
//! - Aspiration by best known: a tabu move is admissible when its exact cost
//!   is a new best.
//! - When every move is tabu and none aspires, the best estimated move is
//!   taken.

use super::moves::{Move, Search, TopK, block, insert, replan, settle, swap};
use super::{Context, ProgressEvent, Solution, Solver, bfd};
use super::{Tracker, better};
use crate::eval::Stop;
use crate::instance::Instance;

/// Tabu tenure as a share of the number of events N (the paper's four settings).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tenure {
    /// N/6.
    Sixth,
    /// N/4.
    Quarter,
    /// N/2: the paper's best (the default).
    #[default]
    Half,
    /// N.
    Full,
}

impl Tenure {
    /// The tenure in iterations for `n` events (at least 1).
    pub fn of(self, n: usize) -> u64 {
        let t = match self {
            Tenure::Sixth => n / 6,
            Tenure::Quarter => n / 4,
            Tenure::Half => n / 2,
            Tenure::Full => n,
        };
        t.max(1) as u64
    }
}

/// Parameters of the tabu search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TabuParams {
    /// Tabu tenure (default N/2).
    pub tenure: Tenure,
    /// Moves evaluated exactly per iteration, the best estimates (default 4).
    pub confirm: usize,
    /// Re-plan the charging of the current plan every this many iterations
    /// (0: only when a new best is found). Default 20.
    pub replan_every: u64,
}

impl Default for TabuParams {
    fn default() -> Self {
        TabuParams {
            tenure: Tenure::Half,
            confirm: 4,
            replan_every: 20,
        }
    }
}

/// The tabu search solver.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tabu {
    /// Its parameters.
    pub params: TabuParams,
}

/// The two tabu lists.
struct Lists {
    n: usize,
    tenure: u64,
    /// Per event: moved by an insert or block move, tabu until.
    insert: Vec<u64>,
    /// `[u * n + v]`: tabu until, for swapping u and v.
    swap: Vec<u64>,
}

impl Lists {
    fn new(n: usize, tenure: u64) -> Lists {
        Lists {
            n,
            tenure,
            insert: vec![0; n],
            swap: vec![0; n * n],
        }
    }

    fn is_tabu(&self, s: &Search, mv: &Move, it: u64) -> bool {
        match *mv {
            Move::Swap { i, j } => {
                let (u, v) = (s.route()[i].ev as usize, s.route()[j].ev as usize);
                self.swap[u * self.n + v] > it
            }
            Move::Insert { from, .. } => self.insert[s.route()[from].ev as usize] > it,
            Move::Block { from, len, .. } => {
                (from..from + len).any(|k| self.insert[s.route()[k].ev as usize] > it)
            }
        }
    }

    /// Makes the events `mv` moves (about to be applied to `route`) tabu.
    fn record(&mut self, route: &[Stop], mv: &Move, it: u64) {
        let until = it + self.tenure;
        match *mv {
            Move::Insert { from, .. } => self.insert[route[from].ev as usize] = until,
            Move::Block { from, len, .. } => {
                for s in &route[from..from + len] {
                    self.insert[s.ev as usize] = until;
                }
            }
            Move::Swap { i, j } => {
                let (u, v) = (route[i].ev as usize, route[j].ev as usize);
                self.swap[u * self.n + v] = until;
                self.swap[v * self.n + u] = until;
            }
        }
    }
}

impl Solver for Tabu {
    fn name(&self) -> String {
        "tabu".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        self.search(inst, ctx, bfd::bfd_route(inst))
    }

    fn improve(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        self.search(inst, ctx, start)
    }
}

impl Tabu {
    /// Runs the tabu search from `start` until the context's stop rule.
    fn search(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let mut scratch = Vec::new();
        let mut route = start;
        let cost = settle(inst, &mut route, &mut scratch);
        let mut tracker = Tracker::new(ctx, route.clone(), cost);
        let mut search = Search::new(inst, route);
        let mut lists = Lists::new(inst.n(), self.params.tenure.of(inst.n()));
        let k = self.params.confirm.max(1);
        let (mut free, mut aspiring, mut any) = (TopK::new(k), TopK::new(k), TopK::new(1));
        let (mut it, mut stale) = (0u64, 0u64);
        let (mut inserts, mut blocks, mut swaps, mut aspirations, mut forced) =
            (0u64, 0u64, 0u64, 0u64, 0u64);
        while !ctx.should_stop(it, stale) {
            it += 1;
            free.clear();
            aspiring.clear();
            any.clear();
            let best_known = tracker.cost.penalised();
            let mut offer = |m: Move, v: f64| {
                any.push(v, m);
                if lists.is_tabu(&search, &m, it) {
                    if v < best_known {
                        aspiring.push(v, m);
                    }
                } else {
                    free.push(v, m);
                }
            };
            insert::scan(&search, &mut offer);
            block::scan(&search, &mut offer);
            swap::scan(&search, &mut offer);

            let mut chosen: Option<(crate::eval::Cost, Vec<Stop>, Move, bool)> = None;
            for (tabu, list) in [(false, &free), (true, &aspiring)] {
                for &(_, m) in list.items() {
                    let mut r = search.apply(&m);
                    let c = settle(inst, &mut r, &mut scratch);
                    let admissible = !tabu || better(&c, &tracker.cost);
                    if admissible && chosen.as_ref().is_none_or(|(b, ..)| better(&c, b)) {
                        chosen = Some((c, r, m, tabu));
                    }
                }
            }
            if chosen.is_none()
                && let Some(&(_, m)) = any.items().first()
            {
                let mut r = search.apply(&m);
                let c = settle(inst, &mut r, &mut scratch);
                forced += 1;
                chosen = Some((c, r, m, false));
            }
            let Some((mut cost, mut route, mv, tabu)) = chosen else {
                break;
            };
            aspirations += u64::from(tabu);
            match mv {
                Move::Insert { .. } => inserts += 1,
                Move::Block { .. } => blocks += 1,
                Move::Swap { .. } => swaps += 1,
            }
            lists.record(search.route(), &mv, it);
            let periodic = self.params.replan_every > 0 && it % self.params.replan_every == 0;
            if periodic || better(&cost, &tracker.cost) {
                cost = replan(inst, &mut route, cost, &mut scratch);
            }
            if tracker.offer(ctx, it, &route, &cost) {
                stale = 0;
            } else {
                stale += 1;
            }
            search.replace(route);
            tracker.heartbeat(ctx, it, stale);
        }
        let stats = vec![
            ("tenure".to_string(), lists.tenure.to_string()),
            ("insert_moves".to_string(), inserts.to_string()),
            ("block_moves".to_string(), blocks.to_string()),
            ("swap_moves".to_string(), swaps.to_string()),
            ("aspirations".to_string(), aspirations.to_string()),
            ("all_tabu".to_string(), forced.to_string()),
            ("best_at".to_string(), tracker.found_at.to_string()),
        ];
        tracker.finish(inst, ctx, self.name(), it, stats)
    }
}

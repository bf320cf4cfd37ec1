//! Laying out the graph: nodes per (event, candidate, segment), the drives
//! that can exist (same segment), shortest drives between locations, the
//! first bounds, and the pruned graph handed to the model.

use super::Restriction;
use super::prep::{Arc, Cut, Node, Prep, RANGE_MARGIN_KM, Work, finite, stay_min};
use crate::instance::{Instance, Kind, Secs};

impl<'a> Work<'a> {
    /// The graph before pruning.
    pub(super) fn new(
        inst: &'a Instance,
        restrict: Option<&Restriction>,
    ) -> Result<Work<'a>, Vec<String>> {
        let n = inst.n();
        let skeleton = inst.skeleton.clone();
        let segs = skeleton.len() + 1;
        let base: Vec<Node> = {
            let mut v = vec![Node {
                ev: None,
                loc: inst.start_loc,
                walk: 0,
                rate: 0.0,
                seg: 0,
                next_seg: 0,
            }];
            for (i, ev) in inst.events.iter().enumerate() {
                let only = restrict.and_then(|r| r.loc.get(i).copied().flatten());
                if only.is_some_and(|l| !ev.cands.contains(&l)) {
                    return Err(vec![format!(
                        "{} is fixed to a location it cannot take place at",
                        ev.name
                    )]);
                }
                for &loc in ev.cands.iter().filter(|&&l| only.is_none_or(|o| o == l)) {
                    let (walk, rate) = if inst.can_charge(loc) {
                        (inst.walk_s[loc], inst.rate[loc])
                    } else {
                        (0, 0.0)
                    };
                    v.push(Node {
                        ev: Some(i),
                        loc,
                        walk,
                        rate,
                        seg: 0,
                        next_seg: 0,
                    });
                }
            }
            v
        };
        let horizon = horizon(inst, &base);
        let mut seg_start = vec![0; segs];
        let mut seg_close = vec![inst.end_latest.min(horizon); segs];
        let mut opener = vec![None; segs];
        let mut closer = vec![n; segs];
        for (k, &i) in skeleton.iter().enumerate() {
            let w = &inst.windows[i];
            seg_close[k] = if w.kind == Kind::Fixed {
                w.open
            } else {
                w.close
            };
            seg_start[k + 1] = if w.kind == Kind::Fixed {
                w.open + w.dur
            } else {
                w.depart
            };
            closer[k] = i;
            opener[k + 1] = Some(i);
        }
        let mut nodes = vec![base[0].clone()];
        for u in &base[1..] {
            let Some(i) = u.ev else { continue };
            let win = &inst.windows[i];
            if let Some(k) = skeleton.iter().position(|&e| e == i) {
                nodes.push(Node {
                    seg: k,
                    next_seg: k + 1,
                    ..u.clone()
                });
                continue;
            }
            let allowed = |s: usize| {
                restrict
                    .and_then(|r| r.nodes.as_ref())
                    .is_none_or(|n| n.get(s).is_some_and(|v| v.contains(&(i, u.loc))))
            };
            for s in 0..segs {
                let earliest = win.open.max(seg_start[s]);
                if seg_start[s] <= win.close && earliest + win.dur <= seg_close[s] && allowed(s) {
                    nodes.push(Node {
                        seg: s,
                        next_seg: s,
                        ..u.clone()
                    });
                }
            }
        }
        nodes.push(Node {
            ev: None,
            loc: inst.end_loc,
            walk: 0,
            rate: 0.0,
            seg: segs - 1,
            next_seg: segs - 1,
        });
        let end = nodes.len() - 1;
        let nn = nodes.len();
        // Drives between flexible nodes of one segment the caller left out.
        let banned = |a: &Node, b: &Node| {
            let (Some(ea), Some(eb)) = (a.ev, b.ev) else {
                return false;
            };
            a.seg == a.next_seg
                && b.seg == b.next_seg
                && a.seg == b.seg
                && restrict
                    .and_then(|r| r.banned.get(a.seg))
                    .is_some_and(|h| h.contains(&((ea, a.loc), (eb, b.loc))))
        };
        let mut cut = vec![None; nn * nn];
        for u in 0..nn {
            for v in 0..nn {
                let same = nodes[u].ev.is_some() && nodes[u].ev == nodes[v].ev;
                let other_seg = nodes[u].next_seg != nodes[v].seg;
                let ends = u == end || v == 0 || (u == 0 && v == end);
                if u == v || ends || same || other_seg || banned(&nodes[u], &nodes[v]) {
                    cut[u * nn + v] = Some(Cut::Invalid);
                }
            }
        }
        let nloc = inst.locs.len();
        let mut sp: Vec<Secs> = (0..nloc * nloc)
            .map(|k| inst.matrix.secs(k / nloc, k % nloc))
            .collect();
        for k in 0..nloc {
            for a in 0..nloc {
                for b in 0..nloc {
                    let via = sp[a * nloc + k] + sp[k * nloc + b];
                    if via < sp[a * nloc + b] {
                        sp[a * nloc + b] = via;
                    }
                }
            }
        }
        let mut beta = vec![horizon; n + 1];
        for (i, w) in inst.windows.iter().enumerate() {
            let latest = if w.kind == Kind::Fixed {
                w.open
            } else {
                w.close
            };
            beta[i] = latest.min(horizon);
        }
        beta[n] = inst.end_latest.min(horizon);
        let mut prec = vec![vec![false; n]; n];
        let by_rank = |rank: &dyn Fn(usize) -> i32| {
            let mut v: Vec<usize> = (0..n).filter(|&i| rank(i) >= 0).collect();
            v.sort_by_key(|&i| rank(i));
            v
        };
        let mut chain: Vec<(usize, usize)> = skeleton.windows(2).map(|p| (p[0], p[1])).collect();
        for order in [
            by_rank(&|i| inst.windows[i].fixed_rank),
            by_rank(&|i| inst.windows[i].sep_rank),
        ] {
            chain.extend(order.windows(2).map(|p| (p[0], p[1])));
        }
        if let Some(r) = restrict {
            chain.extend(r.chain.windows(2).map(|p| (p[0], p[1])));
        }
        for &(i, j) in &chain {
            prec[i][j] = true;
        }
        let kfloor = inst.kmin + RANGE_MARGIN_KM;
        Ok(Work {
            inst,
            n,
            end,
            alive: vec![true; nn],
            cut,
            forced: vec![false; nn * nn],
            alpha: vec![0; n + 1],
            beta,
            gcap: vec![horizon; n + 1],
            nalpha: nodes.iter().map(|u| seg_start[u.seg]).collect(),
            nbeta: nodes
                .iter()
                .map(|u| seg_close[u.seg].min(horizon))
                .collect(),
            ngcap: nodes
                .iter()
                .map(|u| seg_close[u.next_seg].min(horizon))
                .collect(),
            khi: vec![inst.kmax.max(inst.k0); nn],
            klo: vec![kfloor; nn],
            prec,
            sp,
            nloc,
            nodes,
            chain,
            opener,
            closer,
        })
    }

    /// The pruned graph with its bounds.
    pub(super) fn finish(self) -> Prep {
        let n = self.n;
        let nn = self.nodes.len();
        let mut arcs = Vec::new();
        let mut arc_of = vec![None; nn * nn];
        let mut zero_cycle = false;
        for u in 0..nn {
            for v in 0..nn {
                if self.is_arc(u, v) {
                    let (secs, km) = self.leg(u, v);
                    if let (Some(_), Some(j)) = (self.nodes[u].ev, self.nodes[v].ev) {
                        zero_cycle |= secs == 0 && stay_min(self.inst, j) == 0;
                    }
                    arc_of[u * nn + v] = Some(arcs.len() as u32);
                    arcs.push(Arc {
                        from: u,
                        to: v,
                        km,
                        secs,
                        forced: self.forced[u * nn + v],
                    });
                }
            }
        }
        let spe: Vec<Vec<Secs>> = (0..n)
            .map(|i| (0..=n).map(|j| self.spe(Some(i), j)).collect())
            .collect();
        let weak_chain = self
            .chain
            .iter()
            .any(|&(i, j)| stay_min(self.inst, i) == 0 && spe[i][j] == 0);
        let ev_nodes: Vec<Vec<usize>> = (0..n).map(|i| self.nodes_of(i)).collect();
        let walk_max: Vec<Secs> = (0..n).map(|i| self.walk_max(i)).collect();
        let slot_k = |k: &Vec<f64>, i: usize, hi: bool| {
            let vals = self.nodes_of(i).into_iter().map(|u| k[u]);
            if hi {
                vals.fold(f64::NEG_INFINITY, f64::max)
            } else {
                vals.fold(f64::INFINITY, f64::min)
            }
        };
        Prep {
            n,
            end: self.end,
            arcs,
            arc_of,
            pairs: self
                .cut
                .iter()
                .filter(|c| **c != Some(Cut::Invalid))
                .count(),
            bmax: (0..n).map(|i| self.bmax(i, walk_max[i])).collect(),
            gmax: (0..n).map(|i| self.departures(i).1).collect(),
            klo: (0..=n).map(|i| slot_k(&self.klo, i, false)).collect(),
            khi: (0..=n).map(|i| slot_k(&self.khi, i, true)).collect(),
            walk_max,
            ev_nodes,
            spe,
            positions: zero_cycle || weak_chain,
            alpha: self.alpha,
            beta: self.beta,
            node_alpha: self.nalpha,
            node_beta: self.nbeta,
            prec: self.prec,
            opener: self.opener,
            closer: self.closer,
            nodes: self.nodes,
        }
    }
}

/// A time by which every earliest schedule of a feasible plan has ended.
fn horizon(inst: &Instance, nodes: &[Node]) -> Secs {
    let mut base: Secs = 0;
    for w in &inst.windows {
        let ends = [w.open, w.close, w.open + w.dur, w.close + w.dur, w.depart];
        base = ends
            .into_iter()
            .filter(|&t| finite(t))
            .fold(base, Secs::max);
    }
    if finite(inst.end_latest) {
        base = base.max(inst.end_latest);
    }
    let nloc = inst.locs.len();
    let longest_from = |l: usize| (0..nloc).map(|m| inst.matrix.secs(l, m)).max().unwrap_or(0);
    let mut slack = longest_from(inst.start_loc);
    for (i, w) in inst.windows.iter().enumerate() {
        let mine = nodes.iter().filter(|u| u.ev == Some(i));
        let (walk, drive) = mine.fold((0, 0), |(a, b), u| {
            (a.max(u.walk), b.max(longest_from(u.loc)))
        });
        slack += w.dur.max(0) + 2 * walk + drive;
    }
    base + slack
}

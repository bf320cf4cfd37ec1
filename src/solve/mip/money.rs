//! What charging costs, in the model (docs/mip.md, "Money"): with a cost
//! weight w_m > 0, each charging node pays its session fee (on its charge
//! binary) and its price per km on the range gained there. An event whose
//! charging nodes share one price pays it on its gain column; otherwise the
//! gain is split into one column per node, each 0 unless that node charges.

use super::model::{Lin, Model, Sense, Tag};
use super::prep::Prep;
use crate::instance::Instance;

/// Adds the money term of f to the model built so far (no-op when money
/// does not count).
pub(super) fn add(m: &mut Model, inst: &Instance, p: &Prep) {
    m.idx.g = vec![None; p.nodes.len()];
    if !inst.prices_matter() {
        return;
    }
    let per = inst.weights.cost / inst.norm.money;
    for (v, node) in p.nodes.iter().enumerate() {
        if let Some(r) = m.idx.r[v] {
            m.cols[r].cost += per * inst.fee[node.loc];
        }
    }
    for i in 0..p.n {
        let Some(c) = m.idx.c[i] else { continue };
        let charging: Vec<(usize, usize)> = p.ev_nodes[i]
            .iter()
            .filter_map(|&v| m.idx.r[v].map(|r| (v, r)))
            .collect();
        let price = |v: usize| inst.price_km[p.nodes[v].loc];
        let Some(&(first, _)) = charging.first() else {
            continue;
        };
        if charging.iter().all(|&(v, _)| price(v) == price(first)) {
            m.cols[c].cost += per * price(first);
            continue;
        }
        let cmax = inst.kmax - p.klo[i];
        let mut split = Lin::default().col(c, -1.0);
        for &(v, r) in &charging {
            let g = m.add_col(0.0, cmax, false, per * price(v));
            m.idx.g[v] = Some(g);
            m.row(
                Lin::default().col(g, 1.0).col(r, -cmax),
                Sense::Le,
                0.0,
                Tag::GainNode(v),
            );
            split = split.col(g, 1.0);
        }
        m.row(split, Sense::Eq, 0.0, Tag::GainSplit(i));
    }
}

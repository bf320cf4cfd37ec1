//! Reduced-cost fixing at the root with the warm start's objective: a
//! binary whose value 1 (or 0) forces every solution above the warm start
//! is fixed to the other value before HiGHS runs, so its presolve and root
//! work see a smaller model.
//!
//! The bound used is the Lagrangian one of the last root LP, recomputed
//! here from its row duals, so it holds for every point that satisfies the
//! rows and column bounds, whether or not HiGHS's duals are exactly
//! feasible: with duals `y` (each clamped to the sign its row allows) and
//! `d = c − Aᵀy`, every such point has
//! `cᵀx = yᵀAx + dᵀx ≥ Σᵢ yᵢ·rhsᵢ + Σₖ min(dₖ·loₖ, dₖ·hiₖ)`. Setting one
//! binary to a value replaces its term by `d·value`; when that bound is
//! above the warm start's objective (plus a tolerance), no solution better
//! than the warm start takes that value. The subtour cuts in the LP are
//! valid for every route, so their duals may be used even if the cut is not
//! kept.

use super::model::{Model, Row, Sense};

/// Relative tolerance between the Lagrangian bound and the warm start.
const TOL: f64 = 1e-7;

/// Fixes binaries of `m` by the duals `y` of an LP over `rows` (the model's
/// rows, then cuts valid for every route); `upper` is the objective (without
/// the offset) of `warm`, a point of the model. Never fixes a column against
/// `warm`. Returns how many columns were fixed.
pub(crate) fn fix_by_reduced_cost(
    m: &mut Model,
    rows: &[&Row],
    y: &[f64],
    upper: f64,
    warm: &[f64],
) -> usize {
    if rows.len() != y.len() || warm.len() != m.cols.len() {
        return 0;
    }
    let mut d: Vec<f64> = m.cols.iter().map(|c| c.cost).collect();
    let mut base = 0.0;
    for (r, &yi) in rows.iter().zip(y) {
        let yi = match r.sense {
            Sense::Le => yi.min(0.0),
            Sense::Ge => yi.max(0.0),
            Sense::Eq => yi,
        };
        if yi == 0.0 {
            continue;
        }
        base += yi * r.rhs;
        for &(j, a) in &r.terms {
            d[j] -= yi * a;
        }
    }
    let term = |dk: f64, lo: f64, hi: f64| {
        if dk == 0.0 {
            0.0
        } else {
            (dk * lo).min(dk * hi)
        }
    };
    for (c, &dk) in m.cols.iter().zip(&d) {
        base += term(dk, c.lo, c.hi);
    }
    if !base.is_finite() {
        return 0;
    }
    let limit = upper + TOL * upper.abs().max(1.0);
    let mut fixed = 0;
    for (j, c) in m.cols.iter_mut().enumerate() {
        if !c.integer || c.lo != 0.0 || c.hi != 1.0 {
            continue;
        }
        let rest = base - term(d[j], 0.0, 1.0);
        let at_warm = warm[j].round();
        if rest + d[j] > limit && at_warm == 0.0 {
            c.hi = 0.0;
            fixed += 1;
        } else if rest > limit && at_warm == 1.0 {
            c.lo = 1.0;
            fixed += 1;
        }
    }
    fixed
}

//! The km bound: where f grows with the km driven and only the time warp
//! can fall with a longer route, a move's O(1) km change bounds its gain
//! (PyVRP's "distance first" test), so most moves need no score.

use super::local::LsMove;
use super::sums::Sums;

/// The change of the driven km by an allowed move (O(1)).
pub fn delta_km(s: &Sums, mv: &LsMove) -> f64 {
    let inst = s.inst();
    let km = |a: usize, b: usize| inst.matrix.km(a, b);
    let at = |p: usize| s.loc(p as isize);
    match *mv {
        LsMove::Relocate {
            from,
            len,
            reversed,
            after,
        } => {
            let (first, last) = (from, from + len - 1);
            let (prev, next) = (s.loc(from as isize - 1), at(last + 1));
            let mut d = km(prev, next) - km(prev, at(first)) - km(at(last), next);
            let (head, tail) = if reversed {
                d += s.inner_km(first, last, true) - s.inner_km(first, last, false);
                (at(last), at(first))
            } else {
                (at(first), at(last))
            };
            let (a, b) = (s.loc(after), s.loc(after + 1));
            d + km(a, head) + km(tail, b) - km(a, b)
        }
        LsMove::Swap { i, j } => {
            let (p, x, y, q) = (s.loc(i as isize - 1), at(i), at(j), at(j + 1));
            if j == i + 1 {
                km(p, y) + km(y, x) + km(x, q) - km(p, x) - km(x, y) - km(y, q)
            } else {
                let (xn, yp) = (at(i + 1), at(j - 1));
                km(p, y) + km(y, xn) - km(p, x) - km(x, xn) + km(yp, x) + km(x, q)
                    - km(yp, y)
                    - km(y, q)
            }
        }
        LsMove::Reverse { a, b } => {
            let (p, q) = (s.loc(a as isize - 1), at(b + 1));
            km(p, at(b)) + km(at(a), q) - km(p, at(a)) - km(at(b), q) + s.inner_km(a, b, true)
                - s.inner_km(a, b, false)
        }
    }
}

/// When f grows by at least `w` per km driven and only the time warp can
/// fall with a longer route, `Some(w)`: the time has no weight and no stop
/// charges (the range then depends only on the km driven). A move that
/// drives `d ≥ 0` km more then cannot gain more than the current time
/// warp's penalty, which [`super::local::descend`] uses to skip it without a score.
pub fn km_weight(s: &Sums) -> Option<f64> {
    let inst = s.inst();
    let whole = s.cat(s.prefix(0), s.suffix(0));
    let w = &inst.weights;
    (w.time == 0.0 && whole.charges == 0 && w.distance >= 0.0 && w.charge >= 0.0)
        .then(|| w.distance / inst.norm.distance_km)
}

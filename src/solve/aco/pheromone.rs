//! The pheromone trails: τ on every ordered pair of nodes, evaporation,
//! reinforcement and (for MAX–MIN) the bounds.

use super::build::Graph;
use crate::eval::Stop;

/// The share p_best of Stützle and Hoos: with the trails at their bounds,
/// the chance that an ant builds the best plan again.
const P_BEST: f64 = 0.05;

/// τ on every ordered pair of nodes.
#[derive(Debug, Clone)]
pub struct Trails {
    /// τ, row-major: `tau[from * nodes + to]`.
    pub tau: Vec<f64>,
    nodes: usize,
    /// Bounds [τ_min, τ_max] when MAX–MIN rules apply.
    bounds: Option<(f64, f64)>,
}

impl Trails {
    /// Trails at `tau0` everywhere, unbounded.
    pub fn new(nodes: usize, tau0: f64) -> Trails {
        Trails {
            tau: vec![tau0; nodes * nodes],
            nodes,
            bounds: None,
        }
    }

    /// The MAX–MIN bounds for a best plan of goodness `g_best`, evaporation
    /// `rho` and `n` construction steps: τ_max = g_best / ρ and
    /// τ_min = τ_max · (1 − p^(1/n)) / ((n/2 − 1) · p^(1/n)).
    pub fn max_min(g_best: f64, rho: f64, n: usize) -> (f64, f64) {
        let max = g_best / rho.max(1e-9);
        let root = P_BEST.powf(1.0 / n.max(1) as f64);
        let avg = (n as f64 / 2.0).max(2.0);
        let min = (max * (1.0 - root) / ((avg - 1.0) * root)).min(max);
        (min, max)
    }

    /// Uses the bounds `(min, max)` from now on.
    pub fn bound(&mut self, bounds: (f64, f64)) {
        self.bounds = Some(bounds);
    }

    /// τ ← (1 − ρ) τ on every pair.
    pub fn evaporate(&mut self, rho: f64) {
        for t in self.tau.iter_mut() {
            *t *= 1.0 - rho;
        }
    }

    /// Adds `g` on every pair of consecutive nodes of `route` (from the start).
    pub fn deposit(&mut self, graph: &Graph, route: &[Stop], g: f64) {
        let mut prev = 0;
        for s in route {
            let node = graph.node_of(s);
            self.tau[prev * self.nodes + node] += g;
            prev = node;
        }
    }

    /// Keeps every τ within the bounds, if any.
    pub fn clamp(&mut self) {
        if let Some((lo, hi)) = self.bounds {
            for t in self.tau.iter_mut() {
                *t = t.clamp(lo, hi);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_min_bounds_follow_the_formula() {
        let (lo, hi) = Trails::max_min(0.5, 0.1, 20);
        assert!((hi - 5.0).abs() < 1e-12);
        let root = 0.05f64.powf(1.0 / 20.0);
        assert!((lo - 5.0 * (1.0 - root) / (9.0 * root)).abs() < 1e-12);
        assert!(lo < hi);
        let mut t = Trails::new(3, 100.0);
        t.bound((lo, hi));
        t.tau[4] = 0.0;
        t.clamp();
        assert_eq!(t.tau[0], hi);
        assert_eq!(t.tau[4], lo);
    }
}

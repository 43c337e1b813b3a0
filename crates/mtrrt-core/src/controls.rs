//! Control samplers (OMPL's ControlSampler): the candidate controls one Extend weighs.

use crate::model::ControlWindow;
use rand::Rng;

/// Candidate (v, omega) pairs in a window, handed out grouped by omega so a model
/// can share each column's turn.
pub trait ControlSampler {
    /// Calls `f(omega, vs)` for each column of candidates.
    fn columns<R: Rng>(&mut self, window: &ControlWindow, rng: &mut R, f: impl FnMut(f64, &[f64]));
}

/// `n` evenly spaced values over [lo, hi] (the midpoint when n = 1).
#[inline]
pub fn grid_value(lo: f64, hi: f64, k: usize, n: usize) -> f64 {
    if n == 1 {
        0.5 * (lo + hi)
    } else {
        lo + (hi - lo) * k as f64 / (n - 1) as f64
    }
}

/// The paper's control grid: delta_nv × delta_nomega evenly spaced controls.
/// With `skip_spin`, candidates that turn in place (v = 0) are left out whenever
/// the window also allows moving: a node on the same spot as its parent adds no
/// reach, and about half of the paper grid's nodes are such turns.
#[derive(Debug, Clone)]
pub struct GridControls {
    pub n_v: usize,
    pub n_omega: usize,
    pub skip_spin: bool,
    vs: Vec<f64>,
}

impl GridControls {
    pub fn new(n_v: usize, n_omega: usize, skip_spin: bool) -> Self {
        GridControls {
            n_v: n_v.max(1),
            n_omega: n_omega.max(1),
            skip_spin,
            vs: Vec::with_capacity(n_v.max(1)),
        }
    }
}

impl ControlSampler for GridControls {
    #[inline]
    fn columns<R: Rng>(&mut self, w: &ControlWindow, _rng: &mut R, mut f: impl FnMut(f64, &[f64])) {
        self.vs.clear();
        for i in 0..self.n_v {
            let v = grid_value(w.v[0], w.v[1], i, self.n_v);
            if !(self.skip_spin && v == 0.0 && w.v[1] > w.v[0]) {
                self.vs.push(v);
            }
        }
        if self.skip_spin && w.v[1] > w.v[0] && w.v[0] <= 0.0 && w.v[1] >= 0.0 {
            // The zero column was dropped: keep the grid's size with the slowest
            // motions on either side of it that the window allows.
            let step = (w.v[1] - w.v[0]) / (self.n_v.max(2) - 1) as f64;
            let creep = 0.5 * step;
            if w.v[1] >= creep && !self.vs.contains(&creep) {
                self.vs.push(creep);
            } else if w.v[0] <= -creep {
                self.vs.push(-creep);
            }
        }
        for j in 0..self.n_omega {
            f(grid_value(w.turn[0], w.turn[1], j, self.n_omega), &self.vs);
        }
    }
}

/// `count` controls drawn uniformly from the window (OMPL's default control sampler).
#[derive(Debug, Clone, Copy)]
pub struct RandomControls {
    pub count: usize,
}

impl ControlSampler for RandomControls {
    #[inline]
    fn columns<R: Rng>(&mut self, w: &ControlWindow, rng: &mut R, mut f: impl FnMut(f64, &[f64])) {
        for _ in 0..self.count {
            let v = uniform_in(rng, w.v);
            let turn = uniform_in(rng, w.turn);
            f(turn, &[v]);
        }
    }
}

#[inline]
fn uniform_in<R: Rng>(rng: &mut R, [lo, hi]: [f64; 2]) -> f64 {
    if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn collect<C: ControlSampler>(c: &mut C, w: &ControlWindow) -> Vec<(f64, f64)> {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut out = Vec::new();
        c.columns(w, &mut rng, |om, vs| {
            out.extend(vs.iter().map(|&v| (v, om)))
        });
        out
    }

    #[test]
    fn grid_is_the_papers_and_spin_skipping_keeps_motion() {
        let w = ControlWindow {
            v: [0.0, 10.0],
            turn: [-1.0, 1.0],
        };
        let paper = collect(&mut GridControls::new(5, 5, false), &w);
        assert_eq!(paper.len(), 25);
        assert!(paper.contains(&(0.0, -1.0)) && paper.contains(&(10.0, 1.0)));
        let moving = collect(&mut GridControls::new(5, 5, true), &w);
        assert_eq!(moving.len(), 25);
        assert!(moving.iter().all(|&(v, _)| v != 0.0));
        assert!(moving.contains(&(1.25, 0.0)));
        // A robot that can only stand gets its one control.
        let still = ControlWindow {
            v: [0.0, 0.0],
            turn: [0.0, 0.0],
        };
        assert_eq!(
            collect(&mut GridControls::new(5, 1, true), &still),
            vec![(0.0, 0.0); 5]
        );
    }

    #[test]
    fn random_controls_stay_in_the_window() {
        let w = ControlWindow {
            v: [-0.5, 0.25],
            turn: [0.1, 0.3],
        };
        let got = collect(&mut RandomControls { count: 500 }, &w);
        assert_eq!(got.len(), 500);
        assert!(got
            .iter()
            .all(|&(v, om)| (-0.5..=0.25).contains(&v) && (0.1..=0.3).contains(&om)));
    }
}

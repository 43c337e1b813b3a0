//! The control-grid Extend (paper Alg. 2) and its Cost (Alg. 3).
//!
//! Text over pseudo-code: all delta_nv x delta_nomega candidates are scored, the
//! single cheapest is collision-checked along its arc, and if it collides the
//! expansion is invalid (the pseudo-code's early return inside the loop would
//! check a running minimum instead). The bearing is atan2(y_rand − y_new,
//! x_rand − x_new) − theta_new wrapped to (−pi, pi]: the angle the candidate must
//! still turn to face the sample.

use crate::robot::{Robot, State, Turn};

/// The candidate grid and the cost weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlGrid {
    pub n_v: usize,
    pub n_omega: usize,
    pub w1: f64,
    pub w2: f64,
}

/// `n` evenly spaced values over [lo, hi] (the midpoint when n = 1).
#[inline]
fn grid_value(lo: f64, hi: f64, k: usize, n: usize) -> f64 {
    if n == 1 {
        0.5 * (lo + hi)
    } else {
        lo + (hi - lo) * k as f64 / (n - 1) as f64
    }
}

/// Alg. 3: w1·‖x_new − x_rand‖ / ‖start − goal‖ + w2·|bearing error|.
/// `inv_scale` is 1 / ‖start − goal‖.
#[inline]
pub fn cost(candidate: &State, target: [f64; 2], inv_scale: f64, w1: f64, w2: f64) -> f64 {
    let dx = target[0] - candidate.x;
    let dy = target[1] - candidate.y;
    let (s, c) = candidate.theta.sin_cos();
    // atan2(h x d, h . d) is the wrapped angle between the heading h and d.
    let bearing = (c * dy - s * dx).atan2(c * dx + s * dy);
    w1 * (dx * dx + dy * dy).sqrt() * inv_scale + w2 * bearing.abs()
}

/// The cheapest candidate from `near` toward `target`, with its control (v, omega).
/// Ties keep the first in grid order, so the choice is deterministic.
pub fn best_candidate(
    robot: &Robot,
    near: &State,
    target: [f64; 2],
    grid: &ControlGrid,
    inv_scale: f64,
) -> State {
    let ([v_lo, v_hi], [w_lo, w_hi]) = robot.control_window(near.v, near.omega);
    let dt = robot.limits.dt;
    let (sin_t, cos_t) = near.theta.sin_cos();
    let mut best = *near;
    let mut best_cost = f64::INFINITY;
    for j in 0..grid.n_omega {
        let omega = grid_value(w_lo, w_hi, j, grid.n_omega);
        // One sin_cos per omega column, shared by its n_v candidates.
        let turn = Turn::new(cos_t, sin_t, omega, dt);
        let (end_c, end_s) = (turn.end_cos, turn.end_sin);
        let theta = crate::robot::wrap_angle(near.theta + omega * dt);
        for i in 0..grid.n_v {
            let v = grid_value(v_lo, v_hi, i, grid.n_v);
            let (ox, oy) = turn.offset(v);
            let (x, y) = (near.x + ox, near.y + oy);
            let dx = target[0] - x;
            let dy = target[1] - y;
            let dist = (dx * dx + dy * dy).sqrt();
            let distance_cost = grid.w1 * dist * inv_scale;
            let (cross, dot) = (end_c * dy - end_s * dx, end_c * dx + end_s * dy);
            // A cheap lower bound of |bearing| skips the atan2 of candidates that cannot win:
            // with s = |sin bearing|, asin(s) >= s + s³/6 ahead, and pi − asin(s) >= pi − s·pi/2
            // behind (asin is convex on [0, 1]).
            let s = if dist > 0.0 {
                (cross.abs() / dist).min(1.0)
            } else {
                0.0
            };
            let bound = if dot < 0.0 {
                std::f64::consts::PI - s * std::f64::consts::FRAC_PI_2
            } else {
                s + s * s * s / 6.0
            };
            if distance_cost + grid.w2 * bound >= best_cost {
                continue;
            }
            let bearing = cross.atan2(dot);
            let c = distance_cost + grid.w2 * bearing.abs();
            if c < best_cost {
                best_cost = c;
                best = State::new(x, y, theta, v, omega);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{propagate, Footprint, BUNDLED_LIMITS};
    use std::f64::consts::PI;

    fn robot() -> Robot {
        Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).unwrap()
    }

    #[test]
    fn cost_by_hand() {
        // Candidate at the origin facing +x; sample at (3, 4): distance 5, bearing atan2(4, 3).
        let c = State::new(0.0, 0.0, 0.0, 0.0, 0.0);
        let got = cost(&c, [3.0, 4.0], 1.0 / 10.0, 1.0, 0.3);
        let want = 0.5 + 0.3 * (4.0f64).atan2(3.0);
        assert!((got - want).abs() < 1e-12, "{got} {want}");
        // Sample straight behind: bearing error pi, wrapped, not 0 and not 2 pi.
        let got = cost(&c, [-2.0, 0.0], 1.0, 1.0, 0.3);
        assert!((got - (2.0 + 0.3 * PI)).abs() < 1e-12);
        // Heading 3 rad, sample at bearing -3 rad: the error wraps to 2 pi - 6.
        let c = State::new(0.0, 0.0, 3.0, 0.0, 0.0);
        let p = [(-3.0f64).cos(), (-3.0f64).sin()];
        let got = cost(&c, p, 1.0, 0.0, 1.0);
        assert!((got - (2.0 * PI - 6.0)).abs() < 1e-9, "{got}");
    }

    #[test]
    fn best_candidate_is_the_brute_force_minimum_and_an_exact_arc() {
        let r = robot();
        let near = State::new(50.0, 40.0, 0.4, 8.0, 0.2);
        let grid = ControlGrid {
            n_v: 5,
            n_omega: 5,
            w1: 1.0,
            w2: 0.3,
        };
        for target in [[80.0, 45.0], [20.0, 90.0], [51.0, 41.0], [50.0, 10.0]] {
            let best = best_candidate(&r, &near, target, &grid, 1.0 / 300.0);
            let ([vl, vh], [wl, wh]) = r.control_window(near.v, near.omega);
            let mut brute = f64::INFINITY;
            for i in 0..5 {
                for j in 0..5 {
                    let v = vl + (vh - vl) * i as f64 / 4.0;
                    let w = wl + (wh - wl) * j as f64 / 4.0;
                    brute = brute.min(cost(
                        &propagate(&near, v, w, 0.5),
                        target,
                        1.0 / 300.0,
                        1.0,
                        0.3,
                    ));
                }
            }
            assert!((cost(&best, target, 1.0 / 300.0, 1.0, 0.3) - brute).abs() < 1e-12);
            let again = propagate(&near, best.v, best.omega, 0.5);
            assert!((again.x - best.x).abs() < 1e-9 && (again.y - best.y).abs() < 1e-9);
            assert!((again.theta - best.theta).abs() < 1e-12);
            assert!(r.within_limits(best.v, best.omega));
            assert!(
                (best.v - near.v).abs() <= 10.0 + 1e-12
                    && (best.omega - near.omega).abs() <= 1.5 + 1e-12
            );
        }
    }
}

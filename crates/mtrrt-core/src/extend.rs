//! The control-grid Extend (paper Alg. 2) and its Cost (Alg. 3), over any model
//! and control sampler.
//!
//! Text over pseudo-code: all candidates are scored and the cheapest is
//! collision-checked along its arc; if it collides the expansion is invalid (the
//! pseudo-code's early return inside the loop would check a running minimum instead).
//! The bearing is the angle between the candidate's direction of motion (its heading,
//! or the reverse of it when v < 0) and the direction to the sample, in [0, pi].

use crate::controls::ControlSampler;
use crate::model::Propagator;
use crate::robot::State;
use crate::trig::sin_cos;
use rand::Rng;

/// The cost weights of Alg. 3 and the distance scale 1 / ‖start − goal‖.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostWeights {
    pub w1: f64,
    pub w2: f64,
    pub inv_scale: f64,
}

/// Alg. 3: w1·‖x_new − x_rand‖ / ‖start − goal‖ + w2·|bearing error|.
#[inline]
pub fn cost(candidate: &State, target: [f64; 2], w: &CostWeights) -> f64 {
    let (s, c) = sin_cos(candidate.theta);
    let flip = if candidate.v < 0.0 { -1.0 } else { 1.0 };
    scored(candidate, [flip * c, flip * s], target, w, f64::INFINITY).unwrap_or(f64::INFINITY)
}

/// The cost of a candidate whose direction of motion is `dir` = (cos, sin), or None
/// when a cheap lower bound already shows it cannot beat `best`.
#[inline(always)]
fn scored(e: &State, dir: [f64; 2], target: [f64; 2], w: &CostWeights, best: f64) -> Option<f64> {
    let dx = target[0] - e.x;
    let dy = target[1] - e.y;
    let dist = (dx * dx + dy * dy).sqrt();
    let distance_cost = w.w1 * dist * w.inv_scale;
    let (cross, dot) = (dir[0] * dy - dir[1] * dx, dir[0] * dx + dir[1] * dy);
    // A lower bound of |bearing| skips the atan2 of candidates that cannot win: with
    // s = |sin bearing|, asin(s) >= s + s³/6 ahead, and pi − asin(s) >= pi − s·pi/2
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
    if distance_cost + w.w2 * bound >= best {
        return None;
    }
    Some(distance_cost + w.w2 * bearing(cross.abs(), dot))
}

/// atan2(cross, dot) for cross >= 0, in [0, pi], within 1e-14 of libm's: the Extend
/// scores every candidate of the grid, and libm's atan2 was a third of its cost.
/// Octant reduction to |u| <= tan(pi/8), then an odd polynomial fitted there
/// (least squares on Chebyshev nodes; max error 5e-15).
#[inline(always)]
fn bearing(cross: f64, dot: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
    const C: [f64; 9] = [
        0.999_999_999_999_761_7,
        -0.333_333_333_249_476_95,
        0.199_999_991_298_233_4,
        -0.142_856_731_008_007_1,
        0.111_100_498_013_330_91,
        -0.090_747_094_596_812_03,
        0.075_406_535_764_486_83,
        -0.057_979_236_877_937_324,
        0.029_614_433_255_724_104,
    ];
    let along = dot.abs();
    // t = small / large in [0, 1]; swapped when the bearing is nearer pi/2 than 0 or pi.
    let (small, large, swapped) = if cross > along {
        (along, cross, true)
    } else {
        (cross, along, false)
    };
    if large == 0.0 {
        return 0.0; // the candidate sits on the target: no direction to miss
    }
    // atan(t) = pi/4 + atan((t - 1) / (t + 1)) folds t in (tan(pi/8), 1] into |u| <= tan(pi/8).
    let (u, base) = if small > TAN_PI_8 * large {
        ((small - large) / (small + large), FRAC_PI_4)
    } else {
        (small / large, 0.0)
    };
    let z = u * u;
    let mut p = C[8];
    for &c in C[..8].iter().rev() {
        p = p * z + c;
    }
    let mut angle = base + u * p;
    if swapped {
        angle = FRAC_PI_2 - angle;
    }
    if dot < 0.0 {
        angle = PI - angle;
    }
    angle
}

#[inline(always)]
fn motion_dir(e: &State, heading: [f64; 2]) -> [f64; 2] {
    if e.v < 0.0 {
        [-heading[0], -heading[1]]
    } else {
        heading
    }
}

/// The cheapest candidate from `near` toward `target`. Ties keep the first in
/// sampler order, so the choice is deterministic.
#[inline]
pub fn cheapest<P: Propagator, C: ControlSampler, R: Rng>(
    model: &P,
    controls: &mut C,
    rng: &mut R,
    near: &State,
    target: [f64; 2],
    w: &CostWeights,
) -> State {
    let window = model.window(near);
    let (sin_t, cos_t) = sin_cos(near.theta);
    let mut best = *near;
    let mut best_cost = f64::INFINITY;
    controls.columns(&window, rng, |omega, vs| {
        model.successors(near, [cos_t, sin_t], omega, vs, |e, heading| {
            if let Some(c) = scored(e, motion_dir(e, heading), target, w, best_cost) {
                if c < best_cost {
                    best_cost = c;
                    best = *e;
                }
            }
        });
    });
    best
}

/// Every candidate from `near` with its cost, cheapest first (ties in sampler order).
pub fn ranked<P: Propagator, C: ControlSampler, R: Rng>(
    model: &P,
    controls: &mut C,
    rng: &mut R,
    near: &State,
    target: [f64; 2],
    w: &CostWeights,
    out: &mut Vec<(f64, State)>,
) {
    out.clear();
    let window = model.window(near);
    let (sin_t, cos_t) = sin_cos(near.theta);
    controls.columns(&window, rng, |omega, vs| {
        model.successors(near, [cos_t, sin_t], omega, vs, |e, heading| {
            let c = scored(e, motion_dir(e, heading), target, w, f64::INFINITY)
                .unwrap_or(f64::INFINITY);
            out.push((c, *e));
        });
    });
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controls::GridControls;
    use crate::model::Unicycle;
    use crate::robot::{propagate, BUNDLED_LIMITS};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    fn weights(inv_scale: f64) -> CostWeights {
        CostWeights {
            w1: 1.0,
            w2: 0.3,
            inv_scale,
        }
    }

    #[test]
    fn cost_by_hand() {
        // Candidate at the origin facing +x; sample at (3, 4): distance 5, bearing atan2(4, 3).
        let c = State::new(0.0, 0.0, 0.0, 1.0, 0.0);
        let got = cost(&c, [3.0, 4.0], &weights(0.1));
        let want = 0.5 + 0.3 * (4.0f64).atan2(3.0);
        assert!((got - want).abs() < 1e-12, "{got} {want}");
        // Sample straight behind: bearing error pi, wrapped, not 0 and not 2 pi.
        let got = cost(&c, [-2.0, 0.0], &weights(1.0));
        assert!((got - (2.0 + 0.3 * PI)).abs() < 1e-12);
        // ... unless the candidate reverses toward it: then it is straight ahead.
        let back = State::new(0.0, 0.0, 0.0, -1.0, 0.0);
        assert!((cost(&back, [-2.0, 0.0], &weights(1.0)) - 2.0).abs() < 1e-12);
        // Heading 3 rad, sample at bearing -3 rad: the error wraps to 2 pi - 6.
        let c = State::new(0.0, 0.0, 3.0, 0.0, 0.0);
        let p = [(-3.0f64).cos(), (-3.0f64).sin()];
        let w = CostWeights {
            w1: 0.0,
            w2: 1.0,
            inv_scale: 1.0,
        };
        assert!((cost(&c, p, &w) - (2.0 * PI - 6.0)).abs() < 1e-9);
    }

    #[test]
    fn bearing_matches_libm_atan2() {
        use rand::Rng;
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut worst = 0.0f64;
        for _ in 0..200_000 {
            let scale = 10f64.powf(rng.random_range(-6.0..6.0));
            let (cross, dot) = (
                rng.random_range(0.0..1.0) * scale,
                rng.random_range(-1.0..1.0) * scale,
            );
            worst = worst.max((bearing(cross, dot) - cross.atan2(dot)).abs());
        }
        // The octant edges and the axes, where the reductions switch.
        let t8 = (PI / 8.0).tan();
        for (cross, dot) in [
            (0.0, 1.0),
            (0.0, -1.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (1.0, -1.0),
            (t8, 1.0),
            (1.0, t8),
            (t8, -1.0),
            (1e-300, 1.0),
        ] {
            worst = worst.max((bearing(cross, dot) - cross.atan2(dot)).abs());
        }
        assert!(worst < 2e-14, "worst error {worst:e}");
        assert_eq!(bearing(0.0, 0.0), 0.0);
    }

    #[test]
    fn cheapest_is_the_brute_force_minimum_and_an_exact_arc() {
        let m = Unicycle {
            limits: BUNDLED_LIMITS,
        };
        let near = State::new(50.0, 40.0, 0.4, 8.0, 0.2);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let w = weights(1.0 / 300.0);
        for target in [[80.0, 45.0], [20.0, 90.0], [51.0, 41.0], [50.0, 10.0]] {
            let best = cheapest(
                &m,
                &mut GridControls::new(5, 5, false),
                &mut rng,
                &near,
                target,
                &w,
            );
            let win = m.window(&near);
            let mut brute = f64::INFINITY;
            for i in 0..5 {
                for j in 0..5 {
                    let v = win.v[0] + (win.v[1] - win.v[0]) * i as f64 / 4.0;
                    let om = win.turn[0] + (win.turn[1] - win.turn[0]) * j as f64 / 4.0;
                    brute = brute.min(cost(&propagate(&near, v, om, 0.5), target, &w));
                }
            }
            assert!((cost(&best, target, &w) - brute).abs() < 1e-12);
            let again = propagate(&near, best.v, best.omega, 0.5);
            assert!((again.x - best.x).abs() < 1e-9 && (again.y - best.y).abs() < 1e-9);
            assert!((again.theta - best.theta).abs() < 1e-12);
            let mut all = Vec::new();
            ranked(
                &m,
                &mut GridControls::new(5, 5, false),
                &mut rng,
                &near,
                target,
                &w,
                &mut all,
            );
            assert_eq!(all.len(), 25);
            assert!((all[0].0 - brute).abs() < 1e-12);
            assert!(all.windows(2).all(|p| p[0].0 <= p[1].0));
        }
    }
}

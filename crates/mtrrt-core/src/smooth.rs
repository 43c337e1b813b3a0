//! Path smoothing by shortcutting: from a state of the path, the control grid is
//! re-run as a pursuit of the path itself — each step drives toward the first path
//! point more than a lookahead away — until the goal region is reached. A new tail
//! that is valid at every step and shorter than the old one replaces it.
//!
//! Every state of the result is reached from the one before by one control step of
//! the model, so every limit (speeds, accelerations) holds as it does for planned
//! paths, and every arc is checked by the same validity check. The goal's heading,
//! speed and turn-rate tolerances are honoured: the pursuit must end inside the region.

use crate::controls::GridControls;
use crate::extend::{cheapest, ranked, CostWeights};
use crate::model::Propagator;
use crate::problem::GoalRegion;
use crate::robot::State;
use crate::validity::Validity;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

/// How hard the smoother tries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothOptions {
    /// Shortcut attempts.
    pub attempts: usize,
    /// Wall-time cap in seconds.
    pub time_limit: f64,
    /// Control grid of the pursuit (finer than the planner's gives smoother paths).
    pub n_v: usize,
    pub n_omega: usize,
    pub seed: u64,
}

impl Default for SmoothOptions {
    fn default() -> Self {
        SmoothOptions {
            attempts: 60,
            time_limit: 1.0,
            n_v: 7,
            n_omega: 9,
            seed: 0,
        }
    }
}

/// Arc length Σ|v|·dt of a path of one-step edges.
pub fn length(path: &[State], dt: f64) -> f64 {
    path.iter().skip(1).map(|s| s.v.abs() * dt).sum()
}

/// Summed |Δω| between consecutive edges: how much the path wiggles.
pub fn turn_variation(path: &[State]) -> f64 {
    path.windows(2)
        .skip(1)
        .map(|w| (w[1].omega - w[0].omega).abs())
        .sum()
}

/// A shorter path with the same start that still ends in `goal`; `path` itself when
/// no shortcut is found. `path` must be a valid path of one-step edges.
pub fn shortcut<P: Propagator, V: Validity>(
    model: &P,
    valid: &V,
    goal: &GoalRegion,
    path: &[State],
    options: &SmoothOptions,
) -> Vec<State> {
    let started = Instant::now();
    let deadline = started + Duration::from_secs_f64(options.time_limit.max(0.0));
    let mut best: Vec<State> = path.to_vec();
    if best.len() < 3 || !goal.contains(best.last().expect("non-empty")) {
        return best;
    }
    let dt = model.dt();
    let reach = model.max_speed() * dt;
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut grid = GridControls::new(options.n_v, options.n_omega, true);
    let mut candidates = Vec::new();
    let scale = {
        let (a, b) = (best[0], goal.centre);
        1.0 / (a.x - b[0]).hypot(a.y - b[1]).max(reach)
    };
    let weights = CostWeights {
        w1: 1.0,
        w2: 0.3,
        inv_scale: scale,
    };
    for attempt in 0..options.attempts {
        if Instant::now() >= deadline {
            break;
        }
        // The first attempts start at the beginning; later ones anywhere.
        let i = if attempt < 4 {
            0
        } else {
            rng.random_range(0..best.len() - 2)
        };
        let lookahead = reach * [2.0, 4.0, 8.0, 1.5][attempt % 4];
        let old = length(&best[i..], dt);
        let max_steps = 2 * (best.len() - i) + 10;
        let mut tail: Vec<State> = Vec::with_capacity(best.len() - i);
        let mut at = best[i];
        let mut k = i;
        let mut reached = false;
        let mut travelled = 0.0;
        for step in 0..max_steps {
            if step % 32 == 31 && Instant::now() >= deadline {
                break;
            }
            // The first path point beyond the lookahead, never going back.
            while k + 1 < best.len() && {
                let p = best[k];
                (p.x - at.x).hypot(p.y - at.y) < lookahead
            } {
                k += 1;
            }
            let target = if k + 1 >= best.len() {
                goal.centre
            } else {
                best[k].position()
            };
            // The cheapest control first; the others in cost order only when it collides.
            let first = cheapest(model, &mut grid, &mut rng, &at, target, &weights);
            let next = if valid.arc_free(&at, &first, dt) {
                Some(first)
            } else {
                ranked(
                    model,
                    &mut grid,
                    &mut rng,
                    &at,
                    target,
                    &weights,
                    &mut candidates,
                );
                candidates
                    .iter()
                    .skip(1)
                    .map(|c| c.1)
                    .find(|c| valid.arc_free(&at, c, dt))
            };
            let Some(next) = next else { break };
            travelled += next.v.abs() * dt;
            if travelled >= old {
                break; // already no shorter
            }
            tail.push(next);
            at = next;
            if goal.contains(&next) {
                reached = true;
                break;
            }
        }
        if reached && travelled < old - 1e-9 {
            best.truncate(i + 1);
            best.extend(tail);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Unicycle;
    use crate::robot::{Footprint, Robot, BUNDLED_LIMITS};
    use crate::validity::WorldValidity;
    use crate::world::{Shapes, World};

    #[test]
    fn a_wiggly_path_gets_shorter_and_stays_one_step_a_state() {
        let world = World::new([0.0, 0.0, 400.0, 300.0], None, &Shapes::default()).unwrap();
        let robot = Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).unwrap();
        let model = Unicycle {
            limits: BUNDLED_LIMITS,
        };
        let valid = WorldValidity {
            world: &world,
            robot: &robot,
        };
        // Zig-zag at full turn rate from (20, 50) eastward.
        let mut path = vec![State::new(20.0, 150.0, 0.0, 0.0, 0.0)];
        for k in 0..40 {
            let last = *path.last().unwrap();
            let omega: f64 = if k < 2 || ((k - 2) / 4) % 2 == 1 {
                0.7
            } else {
                -0.7
            };
            let v = (last.v + 10.0).min(12.0);
            let omega = omega.clamp(last.omega - 1.5, last.omega + 1.5);
            path.push(model.propagate(&last, v, omega));
        }
        let end = *path.last().unwrap();
        let goal = GoalRegion::disk([end.x, end.y], 10.0);
        let out = shortcut(&model, &valid, &goal, &path, &SmoothOptions::default());
        assert!(length(&out, 0.5) < 0.9 * length(&path, 0.5));
        assert_eq!(out[0], path[0]);
        assert!(goal.contains(out.last().unwrap()));
        for w in out.windows(2) {
            let again = model.propagate(&w[0], w[1].v, w[1].omega);
            assert!((again.x - w[1].x).abs() < 1e-9 && (again.y - w[1].y).abs() < 1e-9);
            let win = model.window(&w[0]);
            assert!(w[1].v >= win.v[0] - 1e-12 && w[1].v <= win.v[1] + 1e-12);
            assert!(w[1].omega >= win.omega[0] - 1e-12 && w[1].omega <= win.omega[1] + 1e-12);
            assert!(valid.arc_free(&w[0], &w[1], 0.5));
        }
    }
}

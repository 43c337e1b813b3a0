//! The tracking step of a timed pursuit: the candidate controls ranked by how near they
//! come to the speed the profile allows and to the turn rate of pure pursuit toward the
//! lookahead point, that turn rate held below what the turn can still be stopped from
//! before the heading overshoots (sqrt(2·a·|bearing|), as a time-optimal heading
//! controller does). Choosing by the nearest end point instead, as the Extend does,
//! swings the heading under tight angular accelerations: the turn rate it builds up
//! takes many steps to unwind.

use crate::controls::ControlSampler;
use crate::model::Propagator;
use crate::robot::{wrap_angle, State};
use crate::trig::sin_cos;
use rand::Rng;

/// The slowest share of the top speed a pursuit keeps while turning toward a target off
/// its bow (a car cannot turn standing still).
const TURNING_SPEED: f64 = 0.25;

/// Weight of the speed error against the turn-rate error (each over its window's span).
const SPEED_WEIGHT: f64 = 0.5;

/// Every candidate from `at` toward `target` with its tracking score, best first.
pub(super) fn ranked<P: Propagator, C: ControlSampler, R: Rng>(
    model: &P,
    controls: &mut C,
    rng: &mut R,
    at: &State,
    target: [f64; 2],
    out: &mut Vec<(f64, State)>,
) {
    out.clear();
    let window = model.window(at);
    let (sin_t, cos_t) = sin_cos(at.theta);
    controls.columns(&window, rng, |turn, vs| {
        model.successors(at, [cos_t, sin_t], turn, vs, |e, _| out.push((0.0, *e)));
    });
    let span = |f: fn(&State) -> f64| {
        out.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
                (lo.min(f(&c.1)), hi.max(f(&c.1)))
            })
    };
    let (w_lo, w_hi) = span(|s| s.omega);
    let (v_lo, v_hi) = span(|s| s.v);
    if out.is_empty() {
        return;
    }
    let forward = v_hi > 0.0;
    let heading = if forward {
        at.theta
    } else {
        at.theta + std::f64::consts::PI
    };
    let (dx, dy) = (target[0] - at.x, target[1] - at.y);
    let distance = dx.hypot(dy).max(f64::MIN_POSITIVE);
    let bearing = wrap_angle(dy.atan2(dx) - heading);
    let slowing = bearing.cos().max(TURNING_SPEED);
    let v_want = if forward { v_hi } else { v_lo } * slowing;
    let pursuit = v_want.abs() * 2.0 * bearing.sin() / distance;
    // The turn rate that can still be brought to zero before the bearing is made up.
    let turn_accel = (w_hi - w_lo) / (2.0 * model.dt());
    let stoppable = (2.0 * turn_accel * bearing.abs()).sqrt();
    let w_want = pursuit.clamp(-stoppable, stoppable);
    let (w_span, v_span) = ((w_hi - w_lo).max(1e-12), (v_hi - v_lo).max(1e-12));
    for c in out.iter_mut() {
        c.0 = (c.1.omega - w_want).abs() / w_span + SPEED_WEIGHT * (c.1.v - v_want).abs() / v_span;
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controls::GridControls;
    use crate::model::Unicycle;
    use crate::robot::TIGHT_LIMITS;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn best(at: State, target: [f64; 2]) -> State {
        let model = Unicycle {
            limits: TIGHT_LIMITS,
        };
        let mut grid = GridControls::new(3, 5, true);
        let mut out = Vec::new();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        ranked(&model, &mut grid, &mut rng, &at, target, &mut out);
        assert_eq!(out.len(), 15);
        assert!(out.windows(2).all(|w| w[0].0 <= w[1].0));
        out[0].1
    }

    #[test]
    fn straight_ahead_it_speeds_up_without_turning() {
        let s = best(State::new(0.0, 0.0, 0.0, 0.2, 0.0), [1.0, 0.0]);
        assert!((s.v - 0.225).abs() < 1e-12 && s.omega == 0.0, "{s:?}");
    }

    #[test]
    fn a_turn_already_enough_to_make_up_the_bearing_unwinds() {
        // Turning left at 0.3 rad/s with 0.05 rad to go: stopping that turn at 0.25 rad/s²
        // sweeps 0.18 rad, so the turn rate must fall, though the target is to the left.
        let at = State::new(0.0, 0.0, 0.0, 0.3, 0.3);
        let s = best(at, [1.0, 0.05]);
        assert!(s.omega < at.omega, "{s:?}");
        // Far off the bow the turn builds up, and the speed drops.
        let s = best(State::new(0.0, 0.0, 0.0, 0.3, 0.0), [0.0, 1.0]);
        assert!(s.omega > 0.0 && s.v < 0.3, "{s:?}");
    }
}

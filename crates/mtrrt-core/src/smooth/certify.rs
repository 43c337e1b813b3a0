//! A path checked on its own, as the smoother needs before it shortcuts one: it starts at
//! the start, every step is one control step of the model within its limits, every arc is
//! free, and the last state is in the goal. The smoother's output passes the same check.

use crate::model::Propagator;
use crate::problem::GoalRegion;
use crate::robot::{wrap_angle, State};
use crate::validity::Validity;

/// Rounding allowed between a stored state and the same state recomputed.
const TOLERANCE: f64 = 1e-6;

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOLERANCE * (1.0 + a.abs().max(b.abs()))
}

fn within(x: f64, [lo, hi]: [f64; 2]) -> bool {
    x >= lo - TOLERANCE * (1.0 + lo.abs()) && x <= hi + TOLERANCE * (1.0 + hi.abs())
}

fn shown(s: &State) -> String {
    format!(
        "[{:.6}, {:.6}, {:.6}, {:.6}, {:.6}]",
        s.x, s.y, s.theta, s.v, s.omega
    )
}

/// Ok when `path` is a feasible path from `start` into `goal` for `model` and `valid`;
/// else why not, naming the first state or step that fails.
pub fn certify<P: Propagator, V: Validity>(
    model: &P,
    valid: &V,
    start: &State,
    goal: &GoalRegion,
    path: &[State],
) -> Result<(), String> {
    let (Some(first), Some(last)) = (path.first(), path.last()) else {
        return Err("is empty".into());
    };
    let same = |a: &State, b: &State| {
        near(a.x, b.x)
            && near(a.y, b.y)
            && wrap_angle(a.theta - b.theta).abs() <= TOLERANCE
            && near(a.v, b.v)
            && near(a.omega, b.omega)
            && near(a.steer, b.steer)
            && wrap_angle(a.trailer - b.trailer).abs() <= TOLERANCE
    };
    if !same(first, start) {
        return Err(format!(
            "starts at {}, not at the start {}",
            shown(first),
            shown(start)
        ));
    }
    for (k, pair) in path.windows(2).enumerate() {
        let (from, to) = (&pair[0], &pair[1]);
        let w = model.window(from);
        let (was, [v, turn]) = (model.held(from), model.held(to));
        if !within(v, w.v) || !within(turn, w.turn) {
            let name = model.turn_name();
            return Err(format!(
                "step {k} breaks the robot's limits: (v, {name}) ({v:.6}, {turn:.6}) after ({:.6}, {:.6}), where v in {:?} and {name} in {:?} are allowed",
                was[0], was[1], w.v, w.turn
            ));
        }
        if !same(&model.propagate(from, v, turn), to) {
            return Err(format!(
                "step {k} is not one control step: {} does not follow from {}",
                shown(to),
                shown(from)
            ));
        }
        if !valid.arc_free(from, to, model.dt()) {
            return Err(format!("step {k} collides, from {}", shown(from)));
        }
    }
    if !goal.contains(last) {
        return Err(format!("ends at {}, outside the goal region", shown(last)));
    }
    Ok(())
}

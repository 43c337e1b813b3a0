//! Braking to rest, for any model: the test that keeps inevitable-collision states
//! out of the trees (Fraichard & Asama, "Inevitable collision states", 2004), and the
//! braking chain that reaches a goal asking to arrive at rest.
//!
//! A state whose every braking manoeuvre collides will collide whatever the planner
//! does next; under tight accelerations most nodes near walls are of that kind, and
//! Euclidean nearest neighbours pick them again and again. Braking here is one of a
//! few manoeuvres (speed toward 0 as fast as the window allows, the turn rate toward
//! a target), so the test is conservative: a state it rejects might still escape by
//! another manoeuvre, a state it accepts never has to collide.

use crate::model::Propagator;
use crate::problem::GoalRegion;
use crate::robot::State;
use crate::validity::Validity;

/// Turn-control targets tried while braking: straight, then turning hard either way
/// (clamped to each step's window).
pub const TURN_TARGETS: [f64; 3] = [0.0, f64::INFINITY, f64::NEG_INFINITY];

/// Longest braking manoeuvre simulated (a model that never comes to rest fails it).
const MAX_BRAKING_STEPS: usize = 4096;

/// How a braking manoeuvre is checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Check {
    /// Every step's swept arc: the states may join a tree.
    Arcs,
    /// The pose at each step only (steps are at most one step's reach apart): ~10×
    /// cheaper, for the stoppable filter, whose answer only steers the search.
    Poses,
}

/// Brakes `from` to rest (v = omega = 0), steering the turn control toward
/// `turn_target`; `out` gets the states. True when every step passes `check` and
/// rest is reached; `checks` counts the checks made.
pub fn brake<P: Propagator, V: Validity>(
    model: &P,
    valid: &V,
    from: &State,
    turn_target: f64,
    check: Check,
    out: &mut Vec<State>,
    checks: &mut u64,
) -> bool {
    out.clear();
    let dt = model.dt();
    let mut at = *from;
    for _ in 0..MAX_BRAKING_STEPS {
        if at.v == 0.0 && at.omega == 0.0 {
            return true;
        }
        let w = model.window(&at);
        let v = 0.0f64.clamp(w.v[0], w.v[1]);
        // Once stopped the turn control comes to rest too; before that it steers.
        let target = if v == 0.0 { 0.0 } else { turn_target };
        let turn = target.clamp(w.turn[0], w.turn[1]);
        let next = model.propagate(&at, v, turn);
        *checks += 1;
        let free = match check {
            Check::Arcs => valid.arc_free(&at, &next, dt),
            Check::Poses => valid.pose_free(&next),
        };
        if !free {
            return false;
        }
        out.push(next);
        at = next;
    }
    false
}

/// True when `s` can brake to rest without collision: at once when its clearance
/// exceeds its stopping distance, else when one of the `TURN_TARGETS` brakings passes
/// pose by pose (`scratch` holds the states; `checks` counts the checks).
pub fn brakes_safely<P: Propagator, V: Validity>(
    model: &P,
    valid: &V,
    s: &State,
    scratch: &mut Vec<State>,
    checks: &mut u64,
) -> bool {
    valid.clearance_bound(s.position()) > model.stopping_distance(s)
        || TURN_TARGETS
            .iter()
            .any(|&w| brake(model, valid, s, w, Check::Poses, scratch, checks))
}

/// When braking `s` to rest passes through `goal` (position, heading, speed, turn
/// rate), the number of braking states up to the first in it; `out` holds the states.
/// Only tried within the stopping distance plus the goal radius; every step's arc is
/// checked, and a braking that collides later still counts if its free prefix arrives.
pub fn braking_into<P: Propagator, V: Validity>(
    model: &P,
    valid: &V,
    goal: &GoalRegion,
    s: &State,
    out: &mut Vec<State>,
    checks: &mut u64,
) -> Option<usize> {
    let within = model.stopping_distance(s) + goal.radius;
    if !within.is_finite() {
        return None; // never comes to rest
    }
    let (dx, dy) = (s.x - goal.centre[0], s.y - goal.centre[1]);
    if dx * dx + dy * dy > within * within {
        return None;
    }
    TURN_TARGETS.iter().find_map(|&w| {
        brake(model, valid, s, w, Check::Arcs, out, checks);
        out.iter().position(|x| goal.contains(x)).map(|k| k + 1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{braking_distance, Unicycle};
    use crate::robot::Limits;

    struct Open;
    impl Validity for Open {
        fn pose_free(&self, s: &State) -> bool {
            s.x < 1.0
        }
        fn arc_free(&self, _: &State, to: &State, _: f64) -> bool {
            to.x < 1.0 // a wall at x = 1
        }
        fn segment_free(&self, _: [f64; 2], _: [f64; 2]) -> bool {
            true
        }
        fn clearance_bound(&self, _: [f64; 2]) -> f64 {
            0.0
        }
    }

    /// Brakes `s` against `Open`'s wall: (reached rest with every check passed, states).
    fn brakes(m: &Unicycle, s: &State, turn_target: f64, check: Check) -> (bool, Vec<State>) {
        let (mut out, mut checks) = (Vec::new(), 0);
        let ok = brake(m, &Open, s, turn_target, check, &mut out, &mut checks);
        (ok, out)
    }

    const TIGHT: Limits = crate::robot::TIGHT_LIMITS;

    #[test]
    fn braking_distance_matches_the_simulated_brake() {
        let m = Unicycle { limits: TIGHT };
        for v in [0.0, 0.01, 0.025, 0.3, 0.5, -0.4] {
            let s = State::new(0.0, 0.0, 0.0, v, 0.0);
            let (ok, out) = brakes(&m, &s, 0.0, Check::Arcs);
            assert!(ok);
            let end = out.last().copied().unwrap_or(s);
            assert_eq!((end.v, end.omega), (0.0, 0.0));
            let bound = braking_distance(v, 0.025, 0.1);
            assert!(end.x.abs() <= bound + 1e-12, "v {v}: {} > {bound}", end.x);
            assert!(
                end.x.abs() >= bound - 1e-12,
                "v {v}: straight braking is the bound"
            );
        }
    }

    #[test]
    fn braking_into_a_wall_fails_and_turning_changes_the_path() {
        let m = Unicycle { limits: TIGHT };
        // 0.5 m/s needs about 0.5 m: from x = 0.6 the wall at 1 is hit.
        let fast = State::new(0.6, 0.0, 0.0, 0.5, 0.0);
        assert!(!brakes(&m, &fast, 0.0, Check::Arcs).0);
        let slow = State::new(0.6, 0.0, 0.0, 0.2, 0.0);
        assert!(brakes(&m, &slow, 0.0, Check::Poses).0);
        let (ok, out) = brakes(&m, &slow, f64::INFINITY, Check::Arcs);
        assert!(ok);
        assert!(out.last().unwrap().theta > 0.0, "turned left while braking");
        // Every step is inside the window of the one before.
        let mut at = slow;
        for s in &out {
            let w = m.window(&at);
            assert!(s.v >= w.v[0] - 1e-12 && s.v <= w.v[1] + 1e-12);
            assert!(s.omega >= w.turn[0] - 1e-12 && s.omega <= w.turn[1] + 1e-12);
            at = *s;
        }
    }

    #[test]
    fn a_robot_that_cannot_stop_never_brakes() {
        let m = Unicycle {
            limits: Limits {
                v_min: 0.1,
                ..TIGHT
            },
        };
        let s = State::new(-1e9, 0.0, 0.0, 0.3, 0.0);
        assert!(!brakes(&m, &s, 0.0, Check::Arcs).0);
    }
}

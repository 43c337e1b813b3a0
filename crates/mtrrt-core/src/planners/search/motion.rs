//! Monte-Carlo motions (OMPL's propagation of a random control) and the goal approach
//! built on them: expansions from the states closest to the goal.

use super::Search;
use crate::controls::{ControlSampler, RandomControls};
use crate::model::Propagator;
use crate::planners::groups::MOTION_STEPS;
use crate::robot::State;
use crate::tree::KinoTree;
use crate::validity::Validity;
use rand::Rng;

/// The goal approach starts once a node is this many steps' reach from the goal disk:
/// farther off, the closest states are the ones pressed against the wall between tree and
/// goal (a bug trap's), and motions from them only thicken that trap.
const APPROACH_STEPS: f64 = 20.0;

impl<P: Propagator, V: Validity> Search<'_, P, V> {
    /// True (with probability `approach_bias`) when this iteration should approach the
    /// goal from the states closest to it instead of sampling, once the tree has come
    /// within `APPROACH_STEPS` steps' reach of the goal disk.
    pub fn approach_turn(&mut self) -> bool {
        self.approach_bias > 0.0
            && self.closest.0 .0 <= APPROACH_STEPS * self.reach
            && self.rng.random::<f64>() < self.approach_bias
    }

    /// A Monte-Carlo motion (as `random_motion`) from one of the states of `tree`
    /// closest to the goal (position, then heading and speed in units of one step's
    /// reach); its valid prefix joins `tree`. Position samples never pull a tree toward
    /// a goal heading or a stop; this does, as KPIECE1's goal bias does. Returns the goal
    /// node once one is reached.
    pub fn approach_goal(&mut self, tree: &mut KinoTree) -> Option<u32> {
        let from = self.close.pick()?;
        let start = tree.state(from);
        let mut motion = std::mem::take(&mut self.motion);
        self.random_motion(
            &mut RandomControls { count: 1 },
            &start,
            MOTION_STEPS,
            &mut motion,
        );
        let mut at = from;
        let mut goal = None;
        for s in &motion {
            at = self.add_node(tree, *s, at);
            if self.in_goal(s) {
                goal = Some(at);
                break;
            }
        }
        // (`random_motion` has already appended a braking into the goal if there is one.)
        self.motion = motion;
        goal
    }

    /// OMPL's Monte-Carlo propagation of a second-order robot: `controls` draws the
    /// first step's controls from the window of `from`; the acceleration that step
    /// takes is then held for a uniform 1..=`max_steps` steps (v and omega clamped to
    /// their limits), so one motion can ramp the speed up or down as OMPL's bounded
    /// acceleration controls do. `out` gets the states of the valid prefix, ending early
    /// at the first state in the goal. True when every drawn step was valid.
    pub fn random_motion<C: ControlSampler>(
        &mut self,
        controls: &mut C,
        from: &State,
        max_steps: usize,
        out: &mut Vec<State>,
    ) -> bool {
        out.clear();
        self.stats.extend_calls += 1;
        let window = self.model.window(from);
        let [v0, turn0] = self.model.held(from);
        let mut first = (v0, turn0);
        controls.columns(&window, &mut self.rng, |turn, vs| {
            if let Some(&v) = vs.first() {
                first = (v, turn);
            }
        });
        let accel = (first.0 - v0, first.1 - turn0);
        let steps = self.rng.random_range(1..=max_steps.max(1));
        // The node budget holds to the node: a motion is cut to what is left of it.
        let room = self.node_room();
        let steps = steps.min(room);
        let mut at = *from;
        for _ in 0..steps {
            if !self.step_within_budget() {
                break; // the valid prefix so far stands
            }
            let w = self.model.window(&at);
            let [v, turn] = self.model.held(&at);
            let v = (v + accel.0).clamp(w.v[0], w.v[1]);
            let turn = (turn + accel.1).clamp(w.turn[0], w.turn[1]);
            let next = self.model.propagate(&at, v, turn);
            self.stats.collision_checks += 1;
            if !self.admissible(&at, &next) {
                self.stats.rooted_invalid += 1;
                self.invalid(at.position(), next.position());
                return false;
            }
            out.push(next);
            if self.in_goal(&next) {
                return true;
            }
            at = next;
        }
        // With `brake_to_goal`, a motion whose braking reaches the goal ends there.
        if let Some(k) = out.last().copied().and_then(|s| self.braking_into_goal(&s)) {
            if out.len() + k <= room {
                out.extend_from_slice(&self.braking[..k]);
            }
        }
        true
    }
}

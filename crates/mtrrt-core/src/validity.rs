//! The validity check (OMPL's StateValidityChecker and MotionValidator): does the
//! robot fit at a pose, and does it stay free along one step's arc?

use crate::robot::{Robot, State};
use crate::world::World;

/// Pose and motion checks. Conservative: may call a grazing motion blocked, never
/// lets a colliding one through.
pub trait Validity {
    /// The footprint at `s` is inside the map and touches nothing.
    fn pose_free(&self, s: &State) -> bool;
    /// Holding `to`'s (v, omega) for `dt` from `from` (ending at `to`) stays free.
    fn arc_free(&self, from: &State, to: &State, dt: f64) -> bool;
    /// The footprint, facing along the segment a–b, sweeps it freely (geometric trees).
    fn segment_free(&self, a: [f64; 2], b: [f64; 2]) -> bool;
    /// A lower bound of the footprint centre's distance to obstacles, cheap (0 if unknown).
    fn clearance_bound(&self, p: [f64; 2]) -> f64;
}

/// The footprint of `robot` (and of its trailer) against the obstacles of `world`.
#[derive(Debug, Clone, Copy)]
pub struct WorldValidity<'a> {
    pub world: &'a World,
    pub robot: &'a Robot,
}

impl Validity for WorldValidity<'_> {
    #[inline]
    fn pose_free(&self, s: &State) -> bool {
        self.world.pose_free(self.robot, s)
            && self
                .robot
                .trailer
                .as_ref()
                .is_none_or(|t| t.pose_free(self.world, s))
    }

    #[inline]
    fn arc_free(&self, from: &State, to: &State, dt: f64) -> bool {
        self.world.arc_free(self.robot, from, to, dt)
            && self
                .robot
                .trailer
                .as_ref()
                .is_none_or(|t| t.sweep_free(self.world, from, to, dt))
    }

    #[inline]
    fn segment_free(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        self.world.segment_free(self.robot, a, b)
    }

    #[inline]
    fn clearance_bound(&self, p: [f64; 2]) -> f64 {
        (self.world.distance_bound(p[0], p[1]) - self.robot.reach()).max(0.0)
    }
}

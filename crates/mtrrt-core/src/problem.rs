//! A planning problem: world, robot, start state and goal region.

use crate::error::{check_positive, Error, Result};
use crate::robot::{wrap_angle, Robot, State};
use crate::world::World;

/// Position within `radius` of `centre`, and optionally a heading within a tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalRegion {
    pub centre: [f64; 2],
    pub radius: f64,
    /// (heading, tolerance) in radians.
    pub heading: Option<(f64, f64)>,
}

impl GoalRegion {
    #[inline]
    pub fn contains(&self, s: &State) -> bool {
        let inside = (s.x - self.centre[0]).hypot(s.y - self.centre[1]) <= self.radius;
        inside
            && self
                .heading
                .is_none_or(|(h, tol)| wrap_angle(s.theta - h).abs() <= tol)
    }
}

/// Everything a planner needs to know, validated.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    pub world: &'a World,
    pub robot: &'a Robot,
    pub start: State,
    pub goal: GoalRegion,
}

fn state_error(field: &str, value: String, reason: &str) -> Error {
    Error::InvalidState {
        field: field.to_string(),
        value,
        reason: reason.to_string(),
    }
}

impl<'a> Problem<'a> {
    /// Checks that start and goal are finite, inside the map and free of obstacles.
    /// The start's (v, omega) must lie within the robot's limits.
    pub fn new(world: &'a World, robot: &'a Robot, start: State, goal: GoalRegion) -> Result<Self> {
        let s = start;
        let sv = format!("[{}, {}, {}, {}, {}]", s.x, s.y, s.theta, s.v, s.omega);
        if ![s.x, s.y, s.theta, s.v, s.omega]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(state_error("start", sv, "must be finite"));
        }
        if !world.contains(s.x, s.y) {
            return Err(state_error(
                "start",
                sv,
                &format!("lies outside the map bounds {:?}", world.bounds()),
            ));
        }
        if !robot.within_limits(s.v, s.omega) {
            return Err(state_error(
                "start",
                sv,
                "has (v, omega) outside the robot's limits",
            ));
        }
        if !world.pose_free(robot, &s) {
            return Err(state_error(
                "start",
                sv,
                "puts the robot's footprint in collision",
            ));
        }
        let g = goal.centre;
        let gv = format!("[{}, {}]", g[0], g[1]);
        if !g[0].is_finite() || !g[1].is_finite() {
            return Err(state_error("goal", gv, "must be finite"));
        }
        if !world.contains(g[0], g[1]) {
            return Err(state_error(
                "goal",
                gv,
                &format!("lies outside the map bounds {:?}", world.bounds()),
            ));
        }
        check_positive("goal_radius", goal.radius)?;
        if let Some((h, tol)) = goal.heading {
            if !h.is_finite() {
                return Err(crate::error::invalid("goal_heading", h, "must be finite"));
            }
            crate::error::check_range("goal_heading_tolerance", tol, 0.0, std::f64::consts::PI)?;
        }
        // The goal is reachable only if the footprint fits there at some heading.
        let headings = goal.heading.map_or(16, |_| 1);
        let fits = (0..headings).any(|k| {
            let th = goal
                .heading
                .map_or(k as f64 * std::f64::consts::TAU / 16.0, |(h, _)| h);
            world.pose_free(robot, &State::new(g[0], g[1], th, 0.0, 0.0))
        });
        if !fits {
            return Err(state_error(
                "goal",
                gv,
                "puts the robot's footprint in collision",
            ));
        }
        Ok(Problem {
            world,
            robot,
            start,
            goal,
        })
    }

    /// ‖start − goal‖, the scale of Alg. 3's distance term (1 if they coincide).
    pub fn scale(&self) -> f64 {
        let d = (self.start.x - self.goal.centre[0]).hypot(self.start.y - self.goal.centre[1]);
        if d > 0.0 {
            d
        } else {
            1.0
        }
    }
}

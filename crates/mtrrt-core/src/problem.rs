//! A planning problem: world, robot, start state and goal region.

use crate::error::{check_non_negative, check_positive, check_range, invalid, Error, Result};
use crate::model::{with_model, Propagator};
use crate::robot::{wrap_angle, Robot, State};
use crate::validity::{Validity, WorldValidity};
use crate::world::World;

/// Position within `radius` of `centre`; optionally a heading, a speed |v| and a
/// turn rate |omega| within tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalRegion {
    pub centre: [f64; 2],
    pub radius: f64,
    /// (heading, tolerance) in radians.
    pub heading: Option<(f64, f64)>,
    /// Arrive with |v| at most this.
    pub speed: Option<f64>,
    /// Arrive with |omega| at most this.
    pub turn_rate: Option<f64>,
    /// (heading, tolerance) of a towed trailer, in radians.
    pub trailer_heading: Option<(f64, f64)>,
}

impl GoalRegion {
    /// A position goal only.
    pub fn disk(centre: [f64; 2], radius: f64) -> Self {
        GoalRegion {
            centre,
            radius,
            heading: None,
            speed: None,
            turn_rate: None,
            trailer_heading: None,
        }
    }

    #[inline]
    pub fn contains(&self, s: &State) -> bool {
        let (pos, rest) = self.excess(s);
        pos == 0.0 && rest == 0.0
    }

    /// How far `p` is from the goal disk (0 inside it).
    #[inline]
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        ((dx * dx + dy * dy).sqrt() - self.radius).max(0.0)
    }

    /// How far `s` is outside the region: (distance beyond the disk, and the sum of the
    /// heading (rad), speed and turn-rate excesses). Both 0 inside.
    #[inline]
    pub fn excess(&self, s: &State) -> (f64, f64) {
        let pos = self.distance(s.position());
        let mut rest = 0.0;
        if let Some((h, tol)) = self.heading {
            rest += (wrap_angle(s.theta - h).abs() - tol).max(0.0);
        }
        if let Some(tol) = self.speed {
            rest += (s.v.abs() - tol).max(0.0);
        }
        if let Some(tol) = self.turn_rate {
            rest += (s.omega.abs() - tol).max(0.0);
        }
        if let Some((h, tol)) = self.trailer_heading {
            rest += (wrap_angle(s.trailer - h).abs() - tol).max(0.0);
        }
        (pos, rest)
    }
}

/// Everything a planner needs to know, validated.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    pub world: &'a World,
    pub robot: &'a Robot,
    pub start: State,
    pub goal: GoalRegion,
    /// A pose (x, y, theta) in the goal region at which the footprint fits: the centre
    /// when it fits there. Goal trees grow from it and runs for the goal aim at it.
    pub goal_pose: [f64; 3],
}

fn state_error(field: &str, value: String, reason: &str) -> Error {
    Error::InvalidState {
        field: field.to_string(),
        value: crate::error::clipped(value),
        reason: reason.to_string(),
    }
}

impl GoalRegion {
    /// A goal region from the fields of a problem file, each checked (`check`). A heading
    /// needs its tolerance, and a tolerance its heading.
    pub fn new(
        centre: [f64; 2],
        radius: f64,
        heading: Option<f64>,
        heading_tolerance: Option<f64>,
        speed: Option<f64>,
        turn_rate: Option<f64>,
    ) -> Result<GoalRegion> {
        let heading = match (heading, heading_tolerance) {
            (Some(h), Some(t)) => Some((h, t)),
            (None, None) => None,
            (Some(h), None) => {
                return Err(invalid(
                    "goal_heading_tolerance",
                    "None",
                    &format!("must be given with goal_heading ({h})"),
                ))
            }
            (None, Some(t)) => {
                return Err(invalid(
                    "goal_heading",
                    "None",
                    &format!("must be given with goal_heading_tolerance ({t})"),
                ))
            }
        };
        let goal = GoalRegion {
            centre,
            radius,
            heading,
            speed,
            turn_rate,
            trailer_heading: None,
        };
        goal.check()?;
        Ok(goal)
    }

    /// The same goal, asking a towed trailer to arrive at `heading` within `tolerance`.
    pub fn with_trailer_heading(self, heading: f64, tolerance: f64) -> Result<GoalRegion> {
        let goal = GoalRegion {
            trailer_heading: Some((heading, tolerance)),
            ..self
        };
        goal.check()?;
        Ok(goal)
    }

    /// Checks the fields on their own: a finite centre, a radius > 0, a finite heading with
    /// a tolerance in [0, pi], speed and turn-rate tolerances >= 0.
    pub fn check(&self) -> Result<()> {
        let g = self.centre;
        if !g[0].is_finite() || !g[1].is_finite() {
            return Err(state_error(
                "goal",
                format!("[{}, {}]", g[0], g[1]),
                "must be finite",
            ));
        }
        check_positive("goal_radius", self.radius)?;
        if let Some((h, tol)) = self.heading {
            if !h.is_finite() {
                return Err(invalid("goal_heading", h, "must be finite"));
            }
            check_range("goal_heading_tolerance", tol, 0.0, std::f64::consts::PI)?;
        }
        if let Some(tol) = self.speed {
            check_non_negative("goal_speed_tolerance", tol)?;
        }
        if let Some(tol) = self.turn_rate {
            check_non_negative("goal_turn_rate_tolerance", tol)?;
        }
        if let Some((h, tol)) = self.trailer_heading {
            if !h.is_finite() {
                return Err(invalid("goal_trailer_heading", h, "must be finite"));
            }
            check_range(
                "goal_trailer_heading_tolerance",
                tol,
                0.0,
                std::f64::consts::PI,
            )?;
        }
        Ok(())
    }
}

/// The start: finite, inside the map, within the robot's limits and free.
fn check_start(world: &World, robot: &Robot, s: &State) -> Result<()> {
    let (turn, [_, held]) = with_model!(&robot.model, m => (m.turn_name(), m.held(s)));
    let sv = format!("[{}, {}, {}, {}, {}]", s.x, s.y, s.theta, s.v, held);
    if ![s.x, s.y, s.theta, s.v, s.omega, s.steer, s.trailer]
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
    if let Some(t) = &robot.trailer {
        let psi = wrap_angle(s.theta - s.trailer);
        if psi.abs() > t.hitch.jackknife {
            return Err(state_error(
                "start",
                format!("{sv} with trailer heading {}", s.trailer),
                &format!(
                    "has its trailer jack-knifed: hitch angle {psi} beyond robot.trailer.jackknife = {}",
                    t.hitch.jackknife
                ),
            ));
        }
    }
    if !robot.model.admits(s) {
        return Err(state_error(
            "start",
            sv,
            &format!("has (v, {turn}) outside the robot's limits"),
        ));
    }
    let valid = WorldValidity { world, robot };
    if !valid.pose_free(s) {
        return Err(state_error(
            "start",
            sv,
            "puts the robot's footprint (or its trailer's) in collision",
        ));
    }
    Ok(())
}

/// The goal against the map and the robot: inside the map, a speed tolerance the robot can
/// meet, and a pose in the region at which the footprint fits (`fitting_goal_pose`).
fn check_goal(world: &World, robot: &Robot, goal: &GoalRegion) -> Result<[f64; 3]> {
    goal.check()?;
    let g = goal.centre;
    let gv = || format!("[{}, {}]", g[0], g[1]);
    if !world.contains(g[0], g[1]) {
        return Err(state_error(
            "goal",
            gv(),
            &format!("lies outside the map bounds {:?}", world.bounds()),
        ));
    }
    let l = &robot.limits;
    if let Some(tol) = goal.speed {
        let slowest = if l.v_min > 0.0 {
            l.v_min
        } else if l.v_max < 0.0 {
            -l.v_max
        } else {
            0.0
        };
        if slowest > tol {
            return Err(invalid(
                "goal_speed_tolerance",
                tol,
                &format!("cannot be met: the robot never goes slower than |v| = {slowest}"),
            ));
        }
    }
    fitting_goal_pose(world, robot, goal).ok_or_else(|| {
        state_error(
            "goal",
            gv(),
            "puts the robot's footprint in collision everywhere in the goal region",
        )
    })
}

/// Rings of candidate positions in the goal disk, after its centre: a footprint that does
/// not fit on the centre (by a wall, a border) often fits elsewhere in the region.
const GOAL_RINGS: usize = 4;
/// Headings tried at each position: 16 around without a goal heading, else this many
/// spread over its tolerance.
const GOAL_HEADINGS: usize = 9;

/// The first pose in the goal region at which the footprint fits, trying the centre
/// first, then rings outward; at each position every heading the region admits.
fn fitting_goal_pose(world: &World, robot: &Robot, goal: &GoalRegion) -> Option<[f64; 3]> {
    use std::f64::consts::TAU;
    let headings: Vec<f64> = match goal.heading {
        None => (0..16).map(|k| k as f64 * TAU / 16.0).collect(),
        // The goal heading first, then outward to either side of it.
        Some((h, tol)) => (0..GOAL_HEADINGS)
            .map(|k| {
                let side = if k % 2 == 0 { 1.0 } else { -1.0 };
                let share = k.div_ceil(2) as f64 / (GOAL_HEADINGS / 2) as f64;
                h + side * share * tol * 0.999
            })
            .collect(),
    };
    let [cx, cy] = goal.centre;
    let valid = WorldValidity { world, robot };
    let positions = std::iter::once((cx, cy)).chain((1..=GOAL_RINGS).flat_map(|ring| {
        // Just inside the disk on the outer ring, so the pose is in the region.
        let r = goal.radius * 0.999 * ring as f64 / GOAL_RINGS as f64;
        let around = 8 * ring;
        (0..around).map(move |k| {
            let a = k as f64 * TAU / around as f64;
            (cx + r * a.cos(), cy + r * a.sin())
        })
    }));
    for (x, y) in positions {
        if !world.contains(x, y) {
            continue;
        }
        for &th in &headings {
            // A trailer straight behind, or at the goal's trailer heading.
            let trailer = goal.trailer_heading.map_or(th, |(h, _)| h);
            let s = State {
                trailer,
                ..State::new(x, y, th, 0.0, 0.0)
            };
            if goal.contains(&s) && valid.pose_free(&s) {
                return Some([x, y, crate::robot::wrap_angle(th)]);
            }
        }
    }
    None
}

impl<'a> Problem<'a> {
    /// Checks that start and goal are finite, inside the map and free of obstacles, that
    /// the start's (v, omega) lie within the robot's limits and that the goal can be met.
    pub fn new(world: &'a World, robot: &'a Robot, start: State, goal: GoalRegion) -> Result<Self> {
        check_start(world, robot, &start)?;
        let goal_pose = check_goal(world, robot, &goal)?;
        Ok(Problem {
            world,
            robot,
            start,
            goal,
            goal_pose,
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

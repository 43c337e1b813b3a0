//! Robot models (OMPL's StatePropagator): which controls one step allows from a
//! state, and where holding a control for one step leads.
//!
//! Every model's edges are arcs of constant linear velocity v and turn rate omega
//! held for one time step, so the validity check of `validity` applies to all of them
//! (a bicycle at a constant steering angle turns at a constant rate too). A model
//! chooses its two controls, which of them are reachable and how they are reached:
//! the first is always the speed v, the second (`turn`) is the model's own (the
//! unicycle's turn rate, the bicycle's steering angle).

mod bicycle;
mod trailer;
mod unicycle;

pub use bicycle::{Bicycle, Steering};
pub use trailer::{Hitch, Trailer, TrailerBody};
pub use unicycle::Unicycle;

use crate::error::Result;
use crate::robot::{Limits, Robot, State};
use crate::trig::sin_cos;

/// The controls reachable in one step: `v` in [v[0], v[1]], the model's turn control
/// in [turn[0], turn[1]].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlWindow {
    pub v: [f64; 2],
    pub turn: [f64; 2],
}

/// A robot model: the control window of a state and the exact one-step motion.
pub trait Propagator {
    /// Duration of one step (one tree edge).
    fn dt(&self) -> f64;

    /// The controls reachable in one step from `s`.
    fn window(&self, s: &State) -> ControlWindow;

    /// Holding (v, turn) for one step from `s`.
    fn propagate(&self, s: &State, v: f64, turn: f64) -> State;

    /// `pose` (its position and heading) holding (v, turn).
    #[inline]
    fn holding(&self, pose: &State, v: f64, turn: f64) -> State {
        State::new(pose.x, pose.y, pose.theta, v, turn)
    }

    /// What the turn control is called in messages.
    fn turn_name(&self) -> &'static str {
        "omega"
    }

    /// The (v, turn) held on the edge that reached `s`: what `window` bounds and
    /// `propagate` takes.
    #[inline]
    fn held(&self, s: &State) -> [f64; 2] {
        [s.v, s.omega]
    }

    /// Calls `f(end state, (cos, sin) of its heading)` for each v in `vs` at one turn
    /// control. `heading` is (cos, sin) of `s.theta`, computed once by the caller for
    /// all columns. Models override it to share work across the column (the unicycle
    /// shares one turn).
    #[inline]
    fn successors(
        &self,
        s: &State,
        _heading: [f64; 2],
        turn: f64,
        vs: &[f64],
        mut f: impl FnMut(&State, [f64; 2]),
    ) {
        for &v in vs {
            let e = self.propagate(s, v, turn);
            let (sn, cs) = sin_cos(e.theta);
            f(&e, [cs, sn]);
        }
    }

    /// Fastest |v| the model allows (sets the scale of step-relative defaults).
    fn max_speed(&self) -> f64;

    /// The smallest share of its control ranges that one step can change, in [0, 1]:
    /// 1 when a node can take any control next step, near 0 under tight accelerations.
    /// 0 when unknown.
    fn agility(&self) -> f64 {
        0.0
    }

    /// An upper bound of the distance `s` covers braking to rest (infinite when
    /// unknown: the braking is then always simulated).
    fn stopping_distance(&self, _s: &State) -> f64 {
        f64::INFINITY
    }

    /// The fastest speed at which the model can follow a path of `curvature` (1 / its
    /// radius): a speed profile's cap (`smooth::profile`).
    fn speed_limit(&self, _curvature: f64) -> f64 {
        self.max_speed()
    }

    /// The largest change of speed per second (infinite for a first-order model).
    fn acceleration(&self) -> f64 {
        f64::INFINITY
    }

    /// True when `s` may stand still (v = 0 and turn = 0 are in its window).
    fn may_stand_still(&self, s: &State) -> bool {
        let w = self.window(s);
        w.v[0] <= 0.0 && w.v[1] >= 0.0 && w.turn[0] <= 0.0 && w.turn[1] >= 0.0
    }
}

/// The path length of braking from speed `v` when the speed drops by `dv` a step of
/// `dt`: Σ max(|v| − k·dv, 0)·dt over k ≥ 1 (each step moves at its new speed).
#[inline]
pub fn braking_distance(v: f64, dv: f64, dt: f64) -> f64 {
    let v = v.abs();
    if v == 0.0 {
        return 0.0;
    }
    if dv <= 0.0 {
        return f64::INFINITY;
    }
    let n = (v / dv).ceil() - 1.0; // steps that still move
    (n * v - dv * n * (n + 1.0) / 2.0).max(0.0) * dt
}

/// The registry of models: what a robot moves by. The planners and the smoother run
/// monomorphised for each (`with_model!`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Model {
    Unicycle(Unicycle),
    Bicycle(Bicycle),
    Trailer(Trailer),
}

impl Model {
    /// The model's name in problem files and the APIs.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Unicycle(_) => "unicycle",
            Model::Bicycle(_) => "bicycle",
            Model::Trailer(_) => "bicycle with a trailer",
        }
    }

    /// What a robot moves by.
    pub fn of(robot: &Robot) -> Model {
        robot.model
    }

    /// True when a state's steering angle is part of it (a sixth column in the APIs).
    pub fn steers(&self) -> bool {
        matches!(self, Model::Bicycle(_) | Model::Trailer(_))
    }

    /// True when a state's trailer heading is part of it (a seventh column).
    pub fn tows(&self) -> bool {
        matches!(self, Model::Trailer(_))
    }

    /// Columns of a state in the APIs: x, y, theta, v, omega, then the steering angle
    /// (a car) and the trailer's heading (a car towing one).
    pub fn state_columns(&self) -> usize {
        5 + usize::from(self.steers()) + usize::from(self.tows())
    }

    /// The robot's limits, which the model carries.
    pub fn limits(&self) -> &Limits {
        match self {
            Model::Unicycle(m) => &m.limits,
            Model::Bicycle(m) => &m.limits,
            Model::Trailer(m) => &m.car.limits,
        }
    }

    /// Validates the model's own parameters, and that it carries the robot's limits.
    pub fn check(&self, limits: &Limits) -> Result<()> {
        if self.limits() != limits {
            return Err(crate::error::invalid(
                "robot.model",
                self.name(),
                "must carry the robot's limits",
            ));
        }
        match self {
            Model::Unicycle(_) => Ok(()),
            Model::Bicycle(b) => b.steering.check(limits),
            Model::Trailer(t) => t.car.steering.check(limits).and(t.hitch.check()),
        }
    }

    /// True when `s` holds controls inside the model's limits (a start state's check).
    pub fn admits(&self, s: &State) -> bool {
        with_model!(self, m => m.admits(s))
    }
}

/// Runs `$body` with `$m` bound to the concrete model of `$model` (a `&Model`).
#[macro_export]
macro_rules! with_model {
    ($model:expr, $m:ident => $body:expr) => {
        match $model {
            $crate::model::Model::Unicycle($m) => $body,
            $crate::model::Model::Bicycle($m) => $body,
            $crate::model::Model::Trailer($m) => $body,
        }
    };
}
pub use with_model;

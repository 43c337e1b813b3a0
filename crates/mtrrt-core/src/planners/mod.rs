//! Planners: each is a loop over the shared pieces (sampling, Extend, world, trees).
//!
//! `Search` carries what every loop needs — budgets, the seeded RNG, counters and
//! the shared Extend — so a planner module holds only its own loop.

mod b2u_rrt;
mod mt_rrt;
mod rrt;

pub use b2u_rrt::B2uRrt;
pub use mt_rrt::MtRrt;
pub use rrt::Rrt;

use crate::error::{Error, Result};
use crate::extend::{best_candidate, ControlGrid};
use crate::outcome::{Outcome, Stats, Status, TreeDump};
use crate::params::PlannerParams;
use crate::problem::Problem;
use crate::robot::State;
use crate::sampling;
use crate::tree::KinoTree;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

/// A motion planner: one loop over the shared pieces.
pub trait Planner {
    /// The name used everywhere a planner is chosen (CLI, Python, harness).
    fn name(&self) -> &'static str;
    /// Runs until the goal is reached or a budget runs out.
    fn solve(&self, search: Search) -> Outcome;
}

/// The planners by name.
pub fn planner_by_name(name: &str) -> Result<Box<dyn Planner>> {
    match name {
        "rrt" => Ok(Box::new(Rrt)),
        "b2u-rrt" => Ok(Box::new(B2uRrt)),
        "mt-rrt" => Ok(Box::new(MtRrt)),
        other => Err(Error::UnknownPlanner(other.to_string())),
    }
}

/// Names of all planners, in the paper's order.
pub const PLANNERS: [&str; 3] = ["rrt", "b2u-rrt", "mt-rrt"];

/// Runs `planner` on `problem`: reproducible from (problem, params, seed) while
/// the iteration budget, not the clock, is what ends the run.
pub fn solve(
    problem: &Problem,
    planner: &str,
    params: &PlannerParams,
    seed: u64,
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    let p = planner_by_name(planner)?;
    Ok(p.solve(Search::new(problem, params, seed, cancel)))
}

/// The state every planner loop shares.
pub struct Search<'p, 'c> {
    pub problem: &'p Problem<'p>,
    pub params: &'p PlannerParams,
    pub rng: ChaCha8Rng,
    pub stats: Stats,
    grid: ControlGrid,
    inv_scale: f64,
    started: Instant,
    deadline: Instant,
    cancel: &'c mut dyn FnMut() -> bool,
    stopped: Option<Status>,
}

impl<'p, 'c> Search<'p, 'c> {
    pub fn new(
        problem: &'p Problem<'p>,
        params: &'p PlannerParams,
        seed: u64,
        cancel: &'c mut dyn FnMut() -> bool,
    ) -> Self {
        let started = Instant::now();
        Search {
            problem,
            params,
            rng: ChaCha8Rng::seed_from_u64(seed),
            stats: Stats::default(),
            grid: ControlGrid {
                n_v: params.n_v,
                n_omega: params.n_omega,
                w1: params.w1,
                w2: params.w2,
            },
            inv_scale: 1.0 / problem.scale(),
            started,
            deadline: started + Duration::from_secs_f64(params.time_limit),
            cancel,
            stopped: None,
        }
    }

    /// Counts one sample against the budgets; false once any budget is spent.
    pub fn next_iteration(&mut self) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        if self.stats.iterations >= self.params.max_iterations {
            self.stopped = Some(Status::IterationLimit);
            return false;
        }
        // The clock and the cancel hook are polled every 64 samples: cheap enough
        // to be invisible, frequent enough to stop within microseconds.
        if self.stats.iterations.is_multiple_of(64) {
            if Instant::now() >= self.deadline {
                self.stopped = Some(Status::TimeLimit);
                return false;
            }
            if (self.cancel)() {
                self.stopped = Some(Status::Cancelled);
                return false;
            }
        }
        self.stats.iterations += 1;
        true
    }

    /// A uniform sample over the map, or with probability `goal_bias` one in the goal disk.
    pub fn sample(&mut self) -> [f64; 2] {
        let goal = self.problem.goal;
        if self.params.goal_bias > 0.0 && self.rng.random::<f64>() < self.params.goal_bias {
            sampling::in_disk(&mut self.rng, goal.centre, goal.radius)
        } else {
            sampling::uniform(&mut self.rng, self.problem.world.bounds())
        }
    }

    /// Alg. 2: extends `tree` from the node nearest `target` by the cheapest control
    /// of the grid, if its arc is free; a blocked arc counts as an invalid connection.
    pub fn extend(&mut self, tree: &mut KinoTree, target: [f64; 2]) -> Option<u32> {
        let (near_id, _) = tree.nearest(target);
        let near = tree.state(near_id);
        let new = best_candidate(
            self.problem.robot,
            &near,
            target,
            &self.grid,
            self.inv_scale,
        );
        self.stats.collision_checks += 1;
        let dt = self.problem.robot.limits.dt;
        if self
            .problem
            .world
            .arc_free(self.problem.robot, &near, &new, dt)
        {
            self.stats.nodes += 1;
            Some(tree.push(new, near_id))
        } else {
            self.stats.invalid_connections += 1;
            None
        }
    }

    /// True when the footprint fits at (x, y) facing `theta`.
    pub fn position_free(&mut self, p: [f64; 2], theta: f64) -> bool {
        self.stats.collision_checks += 1;
        self.problem
            .world
            .pose_free(self.problem.robot, &State::new(p[0], p[1], theta, 0.0, 0.0))
    }

    /// True when the footprint sweeps the straight segment a–b freely.
    pub fn segment_free(&mut self, a: [f64; 2], b: [f64; 2]) -> bool {
        self.stats.collision_checks += 1;
        self.problem.world.segment_free(self.problem.robot, a, b)
    }

    pub fn in_goal(&self, s: &State) -> bool {
        self.problem.goal.contains(s)
    }

    /// Seals the run: the branch to `goal_node` (if any), the trees and the statistics.
    pub fn finish(
        mut self,
        tree: &KinoTree,
        goal_node: Option<u32>,
        trees: Vec<TreeDump>,
    ) -> Outcome {
        let dt = self.problem.robot.limits.dt;
        let (status, path) = match goal_node {
            Some(n) => (Status::Solved, tree.branch(n)),
            None => (self.stopped.unwrap_or(Status::IterationLimit), Vec::new()),
        };
        let controls: Vec<[f64; 3]> = path.iter().skip(1).map(|s| [s.v, s.omega, dt]).collect();
        self.stats.time_s = self.started.elapsed().as_secs_f64();
        self.stats.trajectory_length = controls.iter().map(|c| c[0].abs() * c[2]).sum();
        self.stats.nodes += 1; // the root
        Outcome {
            status,
            path,
            controls,
            trees,
            stats: self.stats,
        }
    }
}

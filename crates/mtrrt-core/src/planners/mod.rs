//! Planners: each is one file holding its loop and its `INFO` (name, reference, groups
//! and parameters); `registry!` below lists them, and every list of planner names (CLI,
//! Python, errors, `mtrrt params`, bench) derives from it.
//!
//! `solve` is where the robot model is chosen: it hands the problem's model to
//! `solve_with`, which runs the planner's loop monomorphised for that model.

mod anytime;
mod budget;
pub mod groups;
mod search;

pub use budget::Budget;
pub use search::Search;

use crate::error::{Error, Result};
use crate::model::{with_model, Model, Propagator};
use crate::outcome::Outcome;
use crate::params::{GroupSpec, Override, ParamSpec, ParamValue, Params, Preset};
use crate::problem::Problem;
use crate::robot::State;
use crate::validity::{Validity, WorldValidity};
use std::time::Instant;

/// What a planner is and which parameters it reads.
pub struct PlannerInfo {
    /// The name used everywhere a planner is chosen (CLI, Python, harness).
    pub name: &'static str,
    /// Where it comes from.
    pub reference: &'static str,
    /// One line on what it does.
    pub summary: &'static str,
    /// Shared parameter groups it reads (`groups`).
    pub groups: &'static [&'static GroupSpec],
    /// Its own parameters.
    pub params: &'static [ParamSpec],
    /// Its own defaults (and paper values) of parameters of its groups.
    pub overrides: &'static [Override],
    /// Keeps improving its solution until a budget ends.
    pub anytime: bool,
}

impl PlannerInfo {
    /// Every parameter it reads, groups first.
    pub fn all_params(&self) -> impl Iterator<Item = &'static ParamSpec> {
        self.groups
            .iter()
            .flat_map(|g| g.specs.iter())
            .chain(self.params.iter())
    }

    /// Its parameters at the values of `preset`.
    pub fn preset(&self, preset: Preset) -> Params {
        Params::preset(self.name, self.groups, self.params, self.overrides, preset)
    }

    /// Its defaults.
    pub fn defaults(&self) -> Params {
        self.preset(Preset::Default)
    }
}

macro_rules! registry {
    ($($module:ident),* $(,)?) => {
        $(mod $module;)*
        /// Every planner, in the order the paper introduces them, then the peers.
        pub static PLANNERS: &[&PlannerInfo] = &[$(&$module::INFO),*];

        /// Runs the loop of the planner `search.params` belong to.
        fn run<P: Propagator, V: Validity>(search: Search<'_, P, V>) -> Outcome {
            let name = search.params.planner();
            $(if name == $module::INFO.name {
                return $module::solve(search);
            })*
            unreachable!("params are made only for registered planners")
        }
    };
}

registry!(rrt, b2u_rrt, mt_rrt, sst, kpiece);

/// The planner called `name`.
pub fn planner(name: &str) -> Result<&'static PlannerInfo> {
    PLANNERS
        .iter()
        .copied()
        .find(|p| p.name == name)
        .ok_or_else(|| Error::UnknownPlanner {
            name: name.to_string(),
            known: names().join(", "),
        })
}

/// Names of all planners.
pub fn names() -> Vec<&'static str> {
    PLANNERS.iter().map(|p| p.name).collect()
}

/// `planner`'s `preset` values with the given overrides applied in order.
pub fn params_for<'a>(
    planner_name: &str,
    preset: Preset,
    pairs: impl IntoIterator<Item = (&'a str, ParamValue)>,
) -> Result<Params> {
    let mut p = planner(planner_name)?.preset(preset);
    for (k, v) in pairs {
        p.set(k, &v)?;
    }
    Ok(p)
}

/// The (v, turn, dt) of each segment of `path`: what each state after the first holds.
fn controls_of<P: Propagator>(model: &P, path: &[State]) -> Vec<[f64; 3]> {
    let dt = model.dt();
    path.iter()
        .skip(1)
        .map(|s| {
            let [v, turn] = model.held(s);
            [v, turn, dt]
        })
        .collect()
}

/// How a run reports beyond its path and statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    pub seed: u64,
    /// Copy the trees out (costs memory on large runs; the bench does not).
    pub keep_trees: bool,
    /// Log every invalid connection (for animations).
    pub record_invalid: bool,
    /// When the caller's call began: its set-up before `solve` counts against the
    /// time limit (the run's own start when None).
    pub started: Option<Instant>,
}

impl Options {
    pub fn seed(seed: u64) -> Self {
        Options {
            seed,
            keep_trees: true,
            record_invalid: false,
            started: None,
        }
    }
}

/// Runs the planner `params` belong to on `problem`, for the problem robot's model:
/// reproducible from (problem, params, seed) while the iteration or node budget, not the
/// clock, ends the run.
pub fn solve(
    problem: &Problem,
    params: &Params,
    options: Options,
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    let valid = WorldValidity {
        world: problem.world,
        robot: problem.robot,
    };
    with_model!(Model::of(problem.robot), model => {
        solve_with(problem, model, valid, params, options, cancel)
    })
}

/// `solve` for any robot model and validity check; with `anytime = on`, a solved run
/// is improved until its time budget ends (`anytime`).
pub fn solve_with<P: Propagator + Copy, V: Validity + Copy>(
    problem: &Problem,
    model: P,
    valid: V,
    params: &Params,
    options: Options,
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    planner(params.planner())?;
    let options = Options {
        started: Some(options.started.unwrap_or_else(Instant::now)),
        ..options
    };
    let first = run(Search::new(problem, model, valid, params, options, cancel));
    if !anytime::wanted(params) || !first.solved() {
        return Ok(first);
    }
    Ok(anytime::improve(
        problem, model, valid, params, options, cancel, first,
    ))
}

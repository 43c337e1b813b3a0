//! mtrrt-core: kinodynamic RRT, B2U-RRT, MT-RRT, SST and KPIECE1 for a unicycle robot in 2-D maps.
//!
//! Data flows one way: problem → planner → (sampling, controls, extend → model,
//! validity → world, tree) → outcome.
//! Nothing below `planners` knows which planner is running.

pub mod braking;
pub mod cells;
pub mod close;
pub mod controls;
pub mod cost;
pub mod error;
pub mod extend;
pub mod model;
pub mod outcome;
pub mod params;
pub mod planners;
pub mod polygon;
pub mod problem;
pub mod robot;
pub mod sampling;
pub mod smooth;
pub mod tree;
pub mod trig;
pub mod validity;
pub mod world;

pub use error::{Error, Result};
pub use outcome::{Outcome, StatValue, Stats, Status, TreeDump, TreeKind};
pub use params::{ParamSpec, ParamValue, Params, Preset};
pub use planners::{names, params_for, planner, solve, solve_with, Options, PlannerInfo, PLANNERS};
pub use problem::{GoalRegion, Problem};
pub use robot::{Footprint, Limits, Robot, State, BUNDLED_LIMITS};
pub use world::{Raster, Shapes, World};

//! mtrrt-core: kinodynamic RRT, B2U-RRT and MT-RRT for a unicycle robot in 2-D maps.
//!
//! Data flows one way: problem → planner → (sampling, extend → world, tree) → outcome.
//! Nothing below `planners` knows which planner is running.

pub mod error;
pub mod extend;
pub mod outcome;
pub mod params;
pub mod planners;
pub mod polygon;
pub mod problem;
pub mod robot;
pub mod sampling;
pub mod tree;
pub mod world;

pub use error::{Error, Result};
pub use outcome::{Outcome, Stats, Status, TreeDump, TreeKind};
pub use params::{ParamValue, PlannerParams};
pub use planners::{planner_by_name, solve, Planner, PLANNERS};
pub use problem::{GoalRegion, Problem};
pub use robot::{Footprint, Limits, Robot, State, BUNDLED_LIMITS};
pub use world::{Raster, Shapes, World};

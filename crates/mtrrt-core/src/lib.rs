//! mtrrt-core: kinodynamic RRT, B2U-RRT and MT-RRT for a unicycle robot in 2-D maps.
//!
//! Data flows one way: problem → planner → (sampling, extend → world, tree) → outcome.

pub mod error;
pub mod robot;
pub mod world;

pub use error::{Error, Result};
pub use robot::{Footprint, Limits, Robot, State};
pub use world::{Raster, Shapes, World};

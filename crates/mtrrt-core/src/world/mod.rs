//! The world: obstacles (a raster's pixels merged into boxes, and vector shapes), the
//! map's outside, and a clearance field that answers most motion checks without
//! touching any of them.
//!
//! One question is asked of it: does this footprint, moving along this
//! constant-(v, omega) arc, touch an obstacle or leave the map? The answer is
//! conservative, never optimistic: conservative advancement on exact distances (and on
//! a Lipschitz lower bound of them, the field) can declare a grazing motion blocked,
//! but never lets a colliding one through.
//!
//! - The outside of the map is the union of four half-planes; its distance to a convex
//!   footprint is read off the footprint's bounding box at the pose, exactly, whatever
//!   the footprint's size or offset from the reference point.
//! - Boxes (a raster's merged pixels, vector rectangles) sit in a uniform bucket grid;
//!   circles and convex polygons in one parry `Compound`; other polygons as their
//!   outlines, each with a BVH over its edges.
//! - The field's values on a raster come from an exact Euclidean distance transform
//!   (Felzenszwalb–Huttenlocher, linear time) to the pixel squares, not from a distance
//!   query per cell.
//!
//! Files: `boxes` (the bucket grid), `outline` (non-convex polygons), `transform` (the
//! distance transform), `field` (the clearance field), `build` (input checks and construction), `queries`
//! (distances, pose and motion checks).

mod boxes;
mod build;
mod field;
mod gap;
mod outline;
mod queries;
#[cfg(test)]
mod tests;
mod transform;

pub use build::merge_occupied_cells;

use crate::error::{Error, Result};
use boxes::BoxIndex;
use field::ClearanceField;
use outline::Outlines;
use parry2d::shape::Compound;

/// Below this distance (map units) a footprint counts as touching an obstacle.
pub const CONTACT_EPS: f64 = 1e-9;
/// Smallest map extent and raster resolution (map units).
pub const MIN_EXTENT: f64 = 1e-6;
/// Largest raster, in cells (the field takes 4 bytes a cell).
pub const MAX_CELLS: usize = 1 << 28;
/// Largest raster side, in cells.
pub const MAX_SIDE: usize = 1 << 24;

/// An occupancy raster: `cells[r * cols + c]`, row 0 is the TOP line (ROS map_server).
#[derive(Debug, Clone)]
pub struct Raster<'a> {
    pub cells: &'a [bool],
    pub rows: usize,
    pub cols: usize,
    pub resolution: f64,
    /// World position of the bottom-left corner of the image.
    pub origin: [f64; 2],
}

/// Obstacles given as primitives in world coordinates.
#[derive(Debug, Clone, Default)]
pub struct Shapes {
    /// `[xmin, ymin, xmax, ymax]`.
    pub rectangles: Vec<[f64; 4]>,
    /// `[cx, cy, r]`.
    pub circles: Vec<[f64; 3]>,
    /// Simple polygons (convex or not), world vertices.
    pub polygons: Vec<Vec<[f64; 2]>>,
}

/// Polls `cancel` and turns a yes into `Error::Cancelled`.
fn poll(cancel: &mut dyn FnMut() -> bool) -> Result<()> {
    if cancel() {
        Err(Error::Cancelled)
    } else {
        Ok(())
    }
}

/// The largest f32 not above `d` (the field keeps lower bounds).
#[inline]
fn f32_down(d: f64) -> f32 {
    let f = d as f32;
    if f64::from(f) > d {
        f.next_down()
    } else {
        f
    }
}

/// Obstacles, map bounds and the acceleration structures over them.
#[derive(Clone)]
pub struct World {
    bounds: [f64; 4],
    boxes: Option<BoxIndex>,
    others: Option<Compound>,
    outlines: Outlines,
    field: ClearanceField,
    obstacle_count: usize,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("bounds", &self.bounds)
            .field("obstacle_count", &self.obstacle_count)
            .finish()
    }
}

impl World {
    /// `[xmin, ymin, xmax, ymax]`.
    pub fn bounds(&self) -> [f64; 4] {
        self.bounds
    }

    /// Number of shapes the obstacles became (merged rectangles, circles, polygons).
    pub fn obstacle_count(&self) -> usize {
        self.obstacle_count
    }

    /// True when (x, y) is inside the map bounds.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.bounds[0] && x <= self.bounds[2] && y >= self.bounds[1] && y <= self.bounds[3]
    }
}

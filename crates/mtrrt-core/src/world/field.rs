//! The clearance field: distances to the obstacles at the cell centres of a regular
//! grid, and per cell the few boxes that can hold the nearest obstacle point.

use super::boxes::{box_distance, BoxIndex};
use super::outline::Outlines;
use super::transform::raster_distances;
use super::{f32_down, poll, Raster};
use crate::error::Result;
use nalgebra::{Isometry2, Point2};
use parry2d::query::PointQuery;
use parry2d::shape::Compound;

/// Distances to the obstacles (and the outside) on a regular grid, two ways:
/// - `values`: the exact distance at each cell centre (rounded down to f32), which bounds
///   it anywhere by the triangle inequality: d(p) ≥ d(node) − |p − node|;
/// - `candidates` (fields of at most `CANDIDATE_MAX_CELLS` cells): for cells near boxes,
///   the boxes that can hold the nearest obstacle point of any p in the cell (those within
///   d(node) + 2r of the centre, r the half-diagonal), so the exact distance there is a
///   min over a few boxes and the map's outside.
#[derive(Debug, Clone)]
pub(super) struct ClearanceField {
    x0: f64,
    y0: f64,
    pub(super) spacing: f64,
    cols: usize,
    rows: usize,
    pub(super) values: Vec<f32>,
    /// Cell k's candidates are `rects[cand_ids[cand_start[k]..cand_start[k + 1]]]`;
    /// an empty range means "no box within reach" when `none_near[k]`, else "search".
    /// Both are empty when no candidates were built.
    cand_start: Vec<u32>,
    cand_ids: Vec<u32>,
    none_near: Vec<bool>,
    rects: Vec<[f64; 4]>,
}

/// Candidate lists are kept only where they stay short.
const MAX_CANDIDATES: usize = 24;
/// ... and only for cells this many spacings or nearer to an obstacle.
const CANDIDATE_RANGE: f64 = 24.0;
/// ... and only for fields this small (they take ~10 bytes a cell and a box query each).
const CANDIDATE_MAX_CELLS: usize = 1 << 21;

impl ClearanceField {
    /// A field with no values yet over `bounds` at `spacing`: the raster's grid when
    /// there is one, else enough cells to cover `bounds`.
    fn grid(bounds: [f64; 4], spacing: f64, raster: Option<&Raster>) -> ClearanceField {
        let (cols, rows) = match raster {
            Some(r) => (r.cols, r.rows),
            None => (
                (((bounds[2] - bounds[0]) / spacing).ceil() as usize).max(1),
                (((bounds[3] - bounds[1]) / spacing).ceil() as usize).max(1),
            ),
        };
        ClearanceField {
            x0: bounds[0],
            y0: bounds[1],
            spacing,
            cols,
            rows,
            values: Vec::new(),
            cand_start: Vec::new(),
            cand_ids: Vec::new(),
            none_near: Vec::new(),
            rects: Vec::new(),
        }
    }

    /// The cell holding (x, y) (clamped to the grid) and its centre.
    #[inline]
    pub(super) fn cell(&self, x: f64, y: f64) -> (usize, f64, f64) {
        // Truncation is floor here: negatives clamp to 0 first.
        let i = (((x - self.x0) / self.spacing).max(0.0) as usize).min(self.cols - 1);
        let j = (((y - self.y0) / self.spacing).max(0.0) as usize).min(self.rows - 1);
        let nx = self.x0 + (i as f64 + 0.5) * self.spacing;
        let ny = self.y0 + (j as f64 + 0.5) * self.spacing;
        (j * self.cols + i, nx, ny)
    }

    #[inline]
    fn centre(&self, k: usize) -> (f64, f64) {
        let (i, j) = (k % self.cols, k / self.cols);
        (
            self.x0 + (i as f64 + 0.5) * self.spacing,
            self.y0 + (j as f64 + 0.5) * self.spacing,
        )
    }

    #[inline]
    pub(super) fn lower_bound(&self, x: f64, y: f64) -> f64 {
        let (k, nx, ny) = self.cell(x, y);
        let (dx, dy) = (x - nx, y - ny);
        f64::from(self.values[k]) - (dx * dx + dy * dy).sqrt()
    }

    /// The exact distance from (x, y) to the nearest box when the cell's candidates
    /// decide it (infinity: no box is that near), else None.
    #[inline]
    pub(super) fn exact(&self, x: f64, y: f64) -> Option<f64> {
        if self.cand_start.is_empty() {
            return None;
        }
        let (k, nx, ny) = self.cell(x, y);
        if (x - nx).abs() > 0.5 * self.spacing || (y - ny).abs() > 0.5 * self.spacing {
            return None;
        }
        let (a, b) = (self.cand_start[k] as usize, self.cand_start[k + 1] as usize);
        if a == b {
            return self.none_near[k].then_some(f64::INFINITY);
        }
        let d = self.cand_ids[a..b]
            .iter()
            .map(|&r| box_distance(&self.rects[r as usize], x, y))
            .fold(f64::INFINITY, f64::min);
        Some(d)
    }
}

/// Distance from (x, y) to the outside of `bounds` (0 outside them).
#[inline]
fn outside(bounds: &[f64; 4], x: f64, y: f64) -> f64 {
    (x - bounds[0])
        .min(bounds[2] - x)
        .min(y - bounds[1])
        .min(bounds[3] - y)
        .max(0.0)
}

/// The clearance field over `bounds` at `spacing` (the raster's cells when there is one).
pub(super) fn build_field(
    bounds: [f64; 4],
    spacing: f64,
    raster: Option<&Raster>,
    boxes: Option<&BoxIndex>,
    raster_boxes: usize,
    (others, outlines): (Option<&Compound>, &Outlines),
    cancel: &mut dyn FnMut() -> bool,
) -> Result<ClearanceField> {
    let mut field = ClearanceField::grid(bounds, spacing, raster);
    let n = field.cols * field.rows;
    // Boxes the transform does not cover: vector rectangles (or all, without a raster).
    let vector_boxes = boxes.is_some_and(|b| b.boxes.len() > raster_boxes);
    field.values = match raster {
        Some(r) => raster_distances(r, cancel)?,
        None => (0..n)
            .map(|k| {
                let (x, y) = field.centre(k);
                f32_down(outside(&bounds, x, y))
            })
            .collect(),
    };
    // Distance to the circles and polygons at each centre, kept for the candidate pass.
    let mut others_at: Vec<f32> = Vec::new();
    if vector_boxes || others.is_some() || !outlines.is_empty() {
        let vector = boxes.filter(|_| vector_boxes);
        let shapes = (others, outlines);
        others_at = add_vector_obstacles(&mut field, &bounds, raster, vector, shapes, cancel)?;
    }
    let Some(boxes) = boxes else {
        return Ok(field);
    };
    if n > CANDIDATE_MAX_CELLS {
        return Ok(field);
    }
    add_candidates(&mut field, boxes, &others_at, cancel)?;
    Ok(field)
}

/// Lowers each cell's value to the distance to the obstacles the raster transform does
/// not cover: the boxes of `vector_boxes` (vector rectangles, when there are any) and the
/// circles and polygons of `shapes`. Returns the distance to `shapes` at each centre
/// when the field will get candidate lists (else empty), for the candidate pass.
fn add_vector_obstacles(
    field: &mut ClearanceField,
    bounds: &[f64; 4],
    raster: Option<&Raster>,
    vector_boxes: Option<&BoxIndex>,
    (others, outlines): (Option<&Compound>, &Outlines),
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Vec<f32>> {
    let (cols, rows) = (field.cols, field.rows);
    let mut others_at: Vec<f32> = Vec::new();
    let id = Isometry2::identity();
    for k in 0..cols * rows {
        if k % 4096 == 0 {
            poll(cancel)?;
        }
        let (x, y) = field.centre(k);
        // The stored value rounds down: recompute the cap exactly.
        let mut d = match raster {
            Some(_) => f64::from(field.values[k]),
            None => outside(bounds, x, y),
        };
        if let Some(b) = vector_boxes {
            d = b.point_distance(x, y, d);
        }
        if others.is_some() || !outlines.is_empty() {
            let mut e = f64::INFINITY;
            if let Some(o) = others {
                e = o.distance_to_point(&id, &Point2::new(x, y), true);
            }
            // Past `cap`, a polygon is too far to matter to `d` or the candidate pass.
            let cap = d * (1.0 + 1e-6) + 2.0 * field.spacing;
            e = outlines.point_distance(x, y, e.min(cap));
            if cols * rows <= CANDIDATE_MAX_CELLS {
                others_at.push(f32_down(e));
            }
            d = d.min(e);
        }
        field.values[k] = f32_down(d);
    }
    Ok(others_at)
}

/// Builds the candidate lists of every cell within `CANDIDATE_RANGE` spacings of an
/// obstacle: the boxes within reach of the cell, when there are at most
/// `MAX_CANDIDATES` of them and no circle or polygon (`others_at`) is as near.
fn add_candidates(
    field: &mut ClearanceField,
    boxes: &BoxIndex,
    others_at: &[f32],
    cancel: &mut dyn FnMut() -> bool,
) -> Result<()> {
    let spacing = field.spacing;
    let half_diagonal = spacing * std::f64::consts::FRAC_1_SQRT_2;
    let n = field.cols * field.rows;
    field.cand_start = Vec::with_capacity(n + 1);
    field.none_near = vec![false; n];
    let mut rect_index: Vec<Option<u32>> = vec![None; boxes.boxes.len()];
    let mut found: Vec<u32> = Vec::new();
    for k in 0..n {
        if k % 4096 == 0 {
            poll(cancel)?;
        }
        field.cand_start.push(field.cand_ids.len() as u32);
        let d = f64::from(field.values[k]);
        if d > CANDIDATE_RANGE * spacing {
            continue;
        }
        let (x, y) = field.centre(k);
        // The stored value is below the true distance by at most an f32 rounding.
        let reach = d * (1.0 + 1e-6) + 2.0 * half_diagonal + 1e-12;
        if others_at.get(k).is_some_and(|&e| f64::from(e) <= reach) {
            continue; // a circle or polygon is near: search
        }
        boxes.ids_near([x - reach, y - reach], [x + reach, y + reach], &mut found);
        found.retain(|&b| box_distance(&boxes.boxes[b as usize], x, y) <= reach);
        if found.is_empty() {
            field.none_near[k] = true;
        } else if found.len() <= MAX_CANDIDATES {
            for &part in &found {
                let r = *rect_index[part as usize].get_or_insert_with(|| {
                    field.rects.push(boxes.boxes[part as usize]);
                    (field.rects.len() - 1) as u32
                });
                field.cand_ids.push(r);
            }
        }
    }
    field.cand_start.push(field.cand_ids.len() as u32);
    Ok(())
}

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
//!   circles and polygons in one parry `Compound`.
//! - The field's values on a raster come from an exact Euclidean distance transform
//!   (Felzenszwalb–Huttenlocher, linear time) to the pixel squares, not from a distance
//!   query per cell.

use crate::error::{check_positive, invalid, Error, Result};
use crate::polygon::{check_magnitude, convex_ccw, simple_ccw, triangulate, MAX_COORDINATE};
use crate::robot::{propagate, Robot, State, Turn};
use nalgebra::{Isometry2, Point2, Vector2};
use parry2d::query::PointQuery;
use parry2d::shape::{Compound, Cuboid, SharedShape};

/// Below this distance (map units) a footprint counts as touching an obstacle.
pub const CONTACT_EPS: f64 = 1e-9;
/// Conservative-advancement steps one motion may take before it is declared blocked
/// (only a motion grazing an obstacle within ~1e-3 units gets near this).
const MAX_ADVANCE_STEPS: usize = 20_000;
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
    /// Simple polygons (convex or not: a non-convex one is split into triangles), world vertices.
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

#[inline]
fn box_distance(r: &[f64; 4], x: f64, y: f64) -> f64 {
    let dx = (r[0] - x).max(x - r[2]).max(0.0);
    let dy = (r[1] - y).max(y - r[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// Distance between two axis-aligned boxes (0 when they overlap or touch).
#[inline]
fn box_box_distance(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let dx = (b[0] - a[2]).max(a[0] - b[2]).max(0.0);
    let dy = (b[1] - a[3]).max(a[1] - b[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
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

/// Axis-aligned boxes in a uniform grid of buckets; a box is listed in every bucket it overlaps.
#[derive(Debug, Clone)]
struct BoxIndex {
    x0: f64,
    y0: f64,
    size: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    ids: Vec<u32>,
    boxes: Vec<[f64; 4]>,
}

impl BoxIndex {
    fn new(bounds: [f64; 4], size: f64, boxes: Vec<[f64; 4]>) -> BoxIndex {
        let nx = (((bounds[2] - bounds[0]) / size).ceil() as usize).clamp(1, 1 << 14);
        let ny = (((bounds[3] - bounds[1]) / size).ceil() as usize).clamp(1, 1 << 14);
        let size = ((bounds[2] - bounds[0]) / nx as f64).max((bounds[3] - bounds[1]) / ny as f64);
        let mut ix = BoxIndex {
            x0: bounds[0],
            y0: bounds[1],
            size,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            ids: Vec::new(),
            boxes,
        };
        // Counting sort into buckets: count, prefix sums, fill.
        for b in &ix.boxes {
            let (i0, i1, j0, j1) = ix.span(b[0], b[1], b[2], b[3]);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    ix.start[j * nx + i + 1] += 1;
                }
            }
        }
        for k in 0..nx * ny {
            ix.start[k + 1] += ix.start[k];
        }
        let mut fill: Vec<u32> = ix.start[..nx * ny].to_vec();
        ix.ids = vec![0; ix.start[nx * ny] as usize];
        for (id, b) in ix.boxes.iter().enumerate() {
            let (i0, i1, j0, j1) = ix.span(b[0], b[1], b[2], b[3]);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let k = j * nx + i;
                    ix.ids[fill[k] as usize] = id as u32;
                    fill[k] += 1;
                }
            }
        }
        ix
    }

    #[inline]
    fn bucket_x(&self, x: f64) -> usize {
        (((x - self.x0) / self.size).max(0.0) as usize).min(self.nx - 1)
    }

    #[inline]
    fn bucket_y(&self, y: f64) -> usize {
        (((y - self.y0) / self.size).max(0.0) as usize).min(self.ny - 1)
    }

    /// Buckets (i0..=i1, j0..=j1) overlapping the box, clamped to the grid.
    #[inline]
    fn span(&self, xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> (usize, usize, usize, usize) {
        (
            self.bucket_x(xmin),
            self.bucket_x(xmax),
            self.bucket_y(ymin),
            self.bucket_y(ymax),
        )
    }

    #[inline]
    fn bucket(&self, i: usize, j: usize) -> &[u32] {
        let k = j * self.nx + i;
        &self.ids[self.start[k] as usize..self.start[k + 1] as usize]
    }

    /// min(cap, distance from (x, y) to the nearest box), searching rings of buckets
    /// outwards until no nearer box can remain.
    fn point_distance(&self, x: f64, y: f64, cap: f64) -> f64 {
        let mut best = cap;
        if self.boxes.len() <= BRUTE_FORCE_BOXES {
            // A few boxes: a scan of all beats visiting rings of mostly empty buckets.
            for b in &self.boxes {
                best = best.min(box_distance(b, x, y));
            }
            return best;
        }
        let (bi, bj) = (self.bucket_x(x) as isize, self.bucket_y(y) as isize);
        let rings = self.nx.max(self.ny) as isize;
        for k in 0..=rings {
            // Every point of ring k is at least (k - 1) buckets away.
            if k > 0 && (k - 1) as f64 * self.size >= best {
                break;
            }
            let (j0, j1) = ((bj - k).max(0), (bj + k).min(self.ny as isize - 1));
            for j in j0..=j1 {
                let edge_row = j == bj - k || j == bj + k;
                let step = if edge_row { 1 } else { (2 * k).max(1) };
                let mut i = bi - k;
                while i <= bi + k {
                    if i >= 0 && i < self.nx as isize {
                        for &id in self.bucket(i as usize, j as usize) {
                            best = best.min(box_distance(&self.boxes[id as usize], x, y));
                        }
                    }
                    i += step;
                }
            }
        }
        best
    }

    /// Ids of the boxes in the buckets overlapping `[lo, hi]`, each once.
    fn ids_near(&self, lo: [f64; 2], hi: [f64; 2], out: &mut Vec<u32>) {
        out.clear();
        let (i0, i1, j0, j1) = self.span(lo[0], lo[1], hi[0], hi[1]);
        for j in j0..=j1 {
            for i in i0..=i1 {
                out.extend_from_slice(self.bucket(i, j));
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

/// Distances to the obstacles (and the outside) on a regular grid, two ways:
/// - `values`: the exact distance at each cell centre (rounded down to f32), which bounds
///   it anywhere by the triangle inequality: d(p) ≥ d(node) − |p − node|;
/// - `candidates` (fields of at most `CANDIDATE_MAX_CELLS` cells): for cells near boxes,
///   the boxes that can hold the nearest obstacle point of any p in the cell (those within
///   d(node) + 2r of the centre, r the half-diagonal), so the exact distance there is a
///   min over a few boxes and the map's outside.
#[derive(Debug, Clone)]
struct ClearanceField {
    x0: f64,
    y0: f64,
    spacing: f64,
    cols: usize,
    rows: usize,
    values: Vec<f32>,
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
/// Bucket side of the box index, in field cells.
const BUCKET_CELLS: f64 = 8.0;
/// Up to this many boxes, a point's distance is a scan of them all.
const BRUTE_FORCE_BOXES: usize = 48;

impl ClearanceField {
    /// The cell holding (x, y) (clamped to the grid) and its centre.
    #[inline]
    fn cell(&self, x: f64, y: f64) -> (usize, f64, f64) {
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
    fn lower_bound(&self, x: f64, y: f64) -> f64 {
        let (k, nx, ny) = self.cell(x, y);
        let (dx, dy) = (x - nx, y - ny);
        f64::from(self.values[k]) - (dx * dx + dy * dy).sqrt()
    }

    /// The exact distance from (x, y) to the nearest box when the cell's candidates
    /// decide it (infinity: no box is that near), else None.
    #[inline]
    fn exact(&self, x: f64, y: f64) -> Option<f64> {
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

/// Exact Euclidean distance from every cell centre of `r` to the nearest occupied pixel
/// square or the map's outside, in map units (rounded down), field order (row 0 at the
/// bottom). Felzenszwalb–Huttenlocher in half-pixel units: the nearest point of a closed
/// pixel square to a cell centre lies on the half-pixel lattice, so the distance to the
/// squares is the lattice distance to their lattice points, separable into a vertical
/// pass (per column, nearest occupied row) and a horizontal lower envelope of parabolas.
fn raster_distances(r: &Raster, cancel: &mut dyn FnMut() -> bool) -> Result<Vec<f32>> {
    let (rows, cols) = (r.rows, r.cols);
    let occ = |row: usize, c: usize| r.cells[row * cols + c];
    let field_row = |row: usize| rows - 1 - row;
    let mut values = vec![0f32; rows * cols];
    // Pass 1, top to bottom: rows to the nearest occupied cell at or above, stored in place.
    let mut run = vec![f32::INFINITY; cols];
    for row in 0..rows {
        if row % 256 == 0 {
            poll(cancel)?;
        }
        let out = &mut values[field_row(row) * cols..][..cols];
        for c in 0..cols {
            run[c] = if occ(row, c) { 0.0 } else { run[c] + 1.0 };
            out[c] = run[c];
        }
    }
    // Pass 2, bottom to top: the nearer of above and below, then the horizontal envelope.
    // Only the edge lines X = 2c (shared by columns c - 1 and c) need parabolas: a square's
    // centre line is nearest only to its own column's centre, which takes vd[c] directly.
    run.fill(f32::INFINITY);
    let m = cols + 1;
    let mut vd = vec![f64::INFINITY; cols]; // vertical distance to column c's squares, half-pixels
    let mut f = vec![f64::INFINITY; m]; // squared vertical distance at edge line X = 2e
    let mut v = vec![0usize; m];
    let mut z = vec![0f64; m + 1];
    let mut d2row = vec![0f64; cols];
    for row in (0..rows).rev() {
        if row % 64 == 0 {
            poll(cancel)?;
        }
        let j = field_row(row);
        let out = &mut values[j * cols..][..cols];
        let line = &r.cells[row * cols..][..cols];
        for c in 0..cols {
            run[c] = if line[c] { 0.0 } else { run[c] + 1.0 };
            let n = f64::from(run[c].min(out[c]));
            vd[c] = if n == 0.0 { 0.0 } else { 2.0 * n - 1.0 };
        }
        f[0] = vd[0] * vd[0];
        for e in 1..cols {
            let d = vd[e - 1].min(vd[e]);
            f[e] = d * d;
        }
        f[cols] = vd[cols - 1] * vd[cols - 1];
        // Most cells find their nearest edge line within a few columns: scan outwards
        // while a nearer one can remain (offsets 1, 3, 5, ... half-pixels). Cells still
        // open after LOCAL_SCAN steps take the lower envelope of all parabolas instead.
        let mut open = false;
        let far = (2 * LOCAL_SCAN + 1) as f64;
        let mut was_open = false;
        for c in 0..cols {
            // Far from every square vertically, next to a cell the scan could not settle:
            // the envelope answers this one too (a speed choice only; both are exact).
            if was_open && vd[c] > far {
                d2row[c] = f64::NAN;
                open = true;
                continue;
            }
            let mut best = vd[c] * vd[c];
            let mut t = 0;
            while t < LOCAL_SCAN {
                let h = (2 * t + 1) as f64;
                if h * h >= best {
                    break;
                }
                if t <= c {
                    best = best.min(h * h + f[c - t]);
                }
                if c + 1 + t <= cols {
                    best = best.min(h * h + f[c + 1 + t]);
                }
                t += 1;
            }
            was_open = t == LOCAL_SCAN && far * far < best;
            if was_open {
                best = f64::NAN; // open
                open = true;
            }
            d2row[c] = best;
        }
        if open {
            lower_envelope(&f, &vd, &mut v, &mut z, &mut d2row);
        }
        let jf = j as f64;
        for (c, o) in out.iter_mut().enumerate() {
            let cf = c as f64;
            let outside = (cf + 0.5)
                .min(cols as f64 - cf - 0.5)
                .min(jf + 0.5)
                .min(rows as f64 - jf - 0.5);
            *o = f32_down((0.5 * d2row[c].sqrt()).min(outside) * r.resolution);
        }
    }
    Ok(values)
}

/// Columns the distance transform scans on either side of a cell before it takes the
/// lower envelope of the whole row.
const LOCAL_SCAN: usize = 12;

/// Felzenszwalb–Huttenlocher's lower envelope of the parabolas (X - 2e)^2 + f[e] (finite f
/// only), evaluated at X = 2c + 1 for the cells c whose `d2[c]` is NaN, with their own
/// column's centre line (`vd[c]`^2) too.
fn lower_envelope(f: &[f64], vd: &[f64], v: &mut [usize], z: &mut [f64], d2: &mut [f64]) {
    let mut k: isize = -1;
    for (q, &fq) in f.iter().enumerate() {
        if !fq.is_finite() {
            continue;
        }
        let qx = 2.0 * q as f64;
        loop {
            if k < 0 {
                k = 0;
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                break;
            }
            let p = v[k as usize];
            let px = 2.0 * p as f64;
            let s = ((fq + qx * qx) - (f[p] + px * px)) / (2.0 * (qx - px));
            if s <= z[k as usize] {
                k -= 1;
            } else {
                k += 1;
                v[k as usize] = q;
                z[k as usize] = s;
                z[k as usize + 1] = f64::INFINITY;
                break;
            }
        }
    }
    if k < 0 {
        return; // no edge line has a square: the open cells keep infinity
    }
    let mut e = 0usize;
    for (c, d) in d2.iter_mut().enumerate() {
        if !d.is_nan() {
            continue;
        }
        let x = (2 * c + 1) as f64;
        while z[e + 1] < x {
            e += 1;
        }
        let px = 2.0 * v[e] as f64;
        *d = ((x - px) * (x - px) + f[v[e]]).min(vd[c] * vd[c]);
    }
}

/// Obstacles, map bounds and the acceleration structures over them.
#[derive(Clone)]
pub struct World {
    bounds: [f64; 4],
    boxes: Option<BoxIndex>,
    others: Option<Compound>,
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

fn check_resolution(r: &Raster) -> Result<()> {
    check_positive("resolution", r.resolution)?;
    if !(MIN_EXTENT..=MAX_COORDINATE).contains(&r.resolution) {
        return Err(invalid(
            "resolution",
            crate::error::shown(r.resolution),
            &format!("must be in [{MIN_EXTENT:e}, {MAX_COORDINATE:e}] map units per cell"),
        ));
    }
    check_magnitude("origin.x", r.origin[0])?;
    check_magnitude("origin.y", r.origin[1])?;
    Ok(())
}

fn check_raster(bounds: &[f64; 4], r: &Raster) -> Result<()> {
    check_resolution(r)?;
    if r.rows == 0 || r.cols == 0 || r.rows.checked_mul(r.cols) != Some(r.cells.len()) {
        return Err(invalid(
            "occupancy",
            format!("{} cells", r.cells.len()),
            &format!(
                "must be a non-empty rows x cols grid ({} x {})",
                r.rows, r.cols
            ),
        ));
    }
    if r.rows > MAX_SIDE || r.cols > MAX_SIDE || r.cells.len() > MAX_CELLS {
        return Err(invalid(
            "occupancy",
            format!("{} x {} cells", r.rows, r.cols),
            &format!("must have at most {MAX_SIDE} rows and columns and {MAX_CELLS} cells"),
        ));
    }
    let extent = [
        r.origin[0],
        r.origin[1],
        r.origin[0] + r.cols as f64 * r.resolution,
        r.origin[1] + r.rows as f64 * r.resolution,
    ];
    for (k, name) in ["xmin", "ymin", "xmax", "ymax"].iter().enumerate() {
        check_magnitude(&format!("raster extent {name}"), extent[k])?;
        let tol = 1e-9 * extent[k].abs().max(r.resolution);
        if (extent[k] - bounds[k]).abs() > tol {
            return Err(invalid(
                "bounds",
                format!("{bounds:?}"),
                &format!("must equal the raster's extent {extent:?} (origin + cells x resolution)"),
            ));
        }
    }
    Ok(())
}

impl World {
    /// Builds the world from an optional raster and optional primitives. Everything
    /// outside `bounds` (`[xmin, ymin, xmax, ymax]`) is an obstacle. A raster must
    /// cover `bounds` exactly.
    pub fn new(bounds: [f64; 4], raster: Option<&Raster>, shapes: &Shapes) -> Result<World> {
        World::build(bounds, raster, shapes, &mut || false)
    }

    /// `new` with a cancel hook, polled every few milliseconds of the build: once it
    /// returns true the build stops with `Error::Cancelled`.
    pub fn build(
        bounds: [f64; 4],
        raster: Option<&Raster>,
        shapes: &Shapes,
        cancel: &mut dyn FnMut() -> bool,
    ) -> Result<World> {
        if let Some(r) = raster {
            // A raster's bounds follow from its resolution: name that first.
            check_resolution(r)?;
        }
        for (k, name) in ["xmin", "ymin", "xmax", "ymax"].iter().enumerate() {
            check_magnitude(&format!("bounds.{name}"), bounds[k])?;
        }
        let (w, h) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let scale = bounds.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(w > 0.0 && h > 0.0) {
            return Err(invalid(
                "bounds",
                format!("{bounds:?}"),
                "must have xmax > xmin and ymax > ymin",
            ));
        }
        if w.min(h) < MIN_EXTENT.max(1e-6 * scale) {
            return Err(invalid(
                "bounds",
                format!("{bounds:?}"),
                &format!(
                    "must span at least {MIN_EXTENT:e} map units and a millionth of the \
                     coordinates' magnitude on both axes"
                ),
            ));
        }
        let mut spacing = w.max(h) / 512.0;
        let mut boxes: Vec<[f64; 4]> = Vec::new();
        if let Some(r) = raster {
            check_raster(&bounds, r)?;
            spacing = r.resolution;
            boxes = merge_occupied_cells_cancellable(r, cancel)?;
        }
        let raster_boxes = boxes.len();
        for (k, rect) in shapes.rectangles.iter().enumerate() {
            let ok = rect
                .iter()
                .all(|v| v.is_finite() && v.abs() <= MAX_COORDINATE);
            if !ok || rect[2] <= rect[0] || rect[3] <= rect[1] {
                return Err(invalid(
                    &format!("rectangles[{k}]"),
                    format!("{rect:?}"),
                    &format!(
                        "must be [xmin, ymin, xmax, ymax] of finite numbers of magnitude at most \
                         {MAX_COORDINATE:e} with xmax > xmin and ymax > ymin"
                    ),
                ));
            }
            boxes.push(*rect);
        }
        let mut parts: Vec<(Isometry2<f64>, SharedShape)> = Vec::new();
        for (k, c) in shapes.circles.iter().enumerate() {
            let ok = c.iter().all(|v| v.is_finite() && v.abs() <= MAX_COORDINATE);
            if !ok || c[2] <= 0.0 {
                return Err(invalid(
                    &format!("circles[{k}]"),
                    format!("{c:?}"),
                    &format!(
                        "must be [cx, cy, r] of finite numbers of magnitude at most \
                         {MAX_COORDINATE:e} with r > 0"
                    ),
                ));
            }
            parts.push((Isometry2::translation(c[0], c[1]), SharedShape::ball(c[2])));
        }
        for (k, poly) in shapes.polygons.iter().enumerate() {
            let field = format!("polygons[{k}]");
            if let Ok(pts) = convex_ccw(&field, poly) {
                if let Some(shape) = SharedShape::convex_polyline(pts) {
                    parts.push((Isometry2::identity(), shape));
                    continue;
                }
            }
            // Not convex: a simple polygon is split into triangles, their union exactly it
            // (never its hull); anything else is an error naming what is wrong.
            let pts = simple_ccw(&field, poly)?;
            let triangles = triangulate(&pts).ok_or_else(|| {
                invalid(
                    &field,
                    format!("{poly:?}"),
                    "could not be split into triangles (nearly degenerate)",
                )
            })?;
            for [a, b, c] in triangles {
                parts.push((Isometry2::identity(), SharedShape::triangle(a, b, c)));
            }
        }
        poll(cancel)?;
        let obstacle_count = boxes.len() + parts.len();
        let others = (!parts.is_empty()).then(|| Compound::new(parts));
        let index = (!boxes.is_empty())
            .then(|| BoxIndex::new(bounds, BUCKET_CELLS * spacing, std::mem::take(&mut boxes)));
        poll(cancel)?;
        let field = build_field(
            bounds,
            spacing,
            raster,
            index.as_ref(),
            raster_boxes,
            others.as_ref(),
            cancel,
        )?;
        Ok(World {
            bounds,
            boxes: index,
            others,
            field,
            obstacle_count,
        })
    }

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

    /// Distance from (x, y) to the map's outside (0 outside the bounds).
    #[inline]
    fn outside_distance(&self, x: f64, y: f64) -> f64 {
        let b = &self.bounds;
        (x - b[0])
            .min(b[2] - x)
            .min(y - b[1])
            .min(b[3] - y)
            .max(0.0)
    }

    /// A lower bound of the distance from (x, y) to the nearest obstacle (the field's).
    #[inline]
    pub fn distance_bound(&self, x: f64, y: f64) -> f64 {
        self.field.lower_bound(x, y)
    }

    /// Exact distance from the point (x, y) to the nearest obstacle or the outside
    /// (0 inside one); far from every wall, the field's lower bound.
    #[inline]
    pub fn point_clearance(&self, x: f64, y: f64) -> f64 {
        self.far_clearance(x, y)
            .unwrap_or_else(|| self.point_distance(x, y))
    }

    /// Far from every wall, the field's lower bound (capped by the outside) stands for
    /// the clearance; None nearer.
    #[inline]
    fn far_clearance(&self, x: f64, y: f64) -> Option<f64> {
        let lb = self.field.lower_bound(x, y);
        (lb > 2.0 * self.field.spacing).then(|| lb.min(self.outside_distance(x, y).max(0.0)))
    }

    /// `point_clearance(x, y) > clearance`, the same decision, made by the field alone
    /// where it can: the distance at the cell's centre bounds it from above too,
    /// d(p) ≤ d(centre) + |p − centre|. Free-space sampling's rejections (points in or
    /// near walls, or far out in unknown space) then need no exact query: on the
    /// tb3_sandbox map they were half of RRT's time.
    #[inline]
    pub fn point_clears(&self, x: f64, y: f64, clearance: f64) -> bool {
        if let Some(d) = self.far_clearance(x, y) {
            return d > clearance;
        }
        if self.distance_upper_bound(x, y) <= clearance {
            return false;
        }
        self.point_distance(x, y) > clearance
    }

    /// An upper bound of `point_clearance(x, y)` from the field alone: the distance at
    /// the cell's centre bounds it from above too, d(p) ≤ d(centre) + |p − centre|.
    #[inline]
    fn distance_upper_bound(&self, x: f64, y: f64) -> f64 {
        let (k, nx, ny) = self.field.cell(x, y);
        let (dx, dy) = (x - nx, y - ny);
        let upper = f64::from(self.field.values[k]) + (dx * dx + dy * dy).sqrt();
        // The slack covers the stored value's round-down to an f32 and the sums, and a
        // raster's transform measuring the outside from the raster's own extent, which
        // may differ from `bounds` by 1e-9 of a coordinate (`check_raster`).
        upper + 1e-6 * upper + 1e-8 * (x.abs() + y.abs() + upper + self.field.spacing)
    }

    /// Exact distance from the point (x, y) to the nearest obstacle or the outside.
    #[inline]
    fn point_distance(&self, x: f64, y: f64) -> f64 {
        let d = self.outside_distance(x, y);
        if d <= 0.0 {
            return 0.0;
        }
        if let Some(e) = self.field.exact(x, y) {
            return d.min(e);
        }
        self.searched_point_distance(x, y, d)
    }

    /// `point_distance` without the candidate lists, capped at `cap`.
    fn searched_point_distance(&self, x: f64, y: f64, cap: f64) -> f64 {
        let mut d = cap;
        if let Some(ix) = &self.boxes {
            d = ix.point_distance(x, y, d);
        }
        if let Some(o) = &self.others {
            d = d.min(o.distance_to_point(&Isometry2::identity(), &Point2::new(x, y), true));
        }
        d
    }

    /// Exact distance from the footprint at `s` to the nearest obstacle or the map's
    /// outside (0 when touching).
    pub fn clearance(&self, robot: &Robot, s: &State) -> f64 {
        if !(s.x.is_finite() && s.y.is_finite() && s.theta.is_finite()) {
            return 0.0; // no pose at all: contact, conservatively (found by fuzzing: a NaN hung it)
        }
        if let Some(ball) = robot.shape().as_ball() {
            return (self.point_distance(s.x, s.y) - ball.radius).max(0.0);
        }
        let iso = s.isometry();
        let shape = robot.shape().as_ref();
        let aabb = shape.compute_aabb(&iso);
        let b = &self.bounds;
        let mut d = (aabb.mins.x - b[0])
            .min(b[2] - aabb.maxs.x)
            .min(aabb.mins.y - b[1])
            .min(b[3] - aabb.maxs.y);
        if d <= 0.0 {
            return 0.0;
        }
        let id = Isometry2::identity();
        if let Some(o) = &self.others {
            // A query parry cannot answer counts as contact: conservative.
            d = d.min(parry2d::query::distance(&iso, shape, &id, o).unwrap_or(0.0));
        }
        if let Some(ix) = &self.boxes {
            // Boxes farther than m from the footprint's bounding box are farther than m from
            // the footprint: search within m (from a lower bound up), widen if none is nearer.
            let lb = self.field.lower_bound(s.x, s.y) - robot.bounding_radius();
            let mut m = lb.max(0.0) + self.field.spacing;
            let mut ids = Vec::new();
            // Each round widens the reach 4x: 64 rounds outgrow any map the checks admit.
            for _ in 0..64 {
                let before = d;
                let reach = m.min(before);
                let near = [
                    aabb.mins.x - reach,
                    aabb.mins.y - reach,
                    aabb.maxs.x + reach,
                    aabb.maxs.y + reach,
                ];
                ix.ids_near([near[0], near[1]], [near[2], near[3]], &mut ids);
                let foot = [aabb.mins.x, aabb.mins.y, aabb.maxs.x, aabb.maxs.y];
                for &k in &ids {
                    let r = &ix.boxes[k as usize];
                    if box_box_distance(&foot, r) >= d {
                        continue;
                    }
                    let half = Vector2::new(0.5 * (r[2] - r[0]), 0.5 * (r[3] - r[1]));
                    let at = Isometry2::translation(0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]));
                    let q = parry2d::query::distance(&iso, shape, &at, &Cuboid::new(half));
                    d = d.min(q.unwrap_or(0.0));
                }
                // Done when the nearest box found is within the searched reach, or the
                // search covered everything nearer than the bound it started from.
                if d <= reach || m >= before {
                    break;
                }
                m *= 4.0;
            }
        }
        d.max(0.0)
    }

    /// Exact distance from (x, y) to the nearest obstacle or the outside, bypassing the
    /// field's candidate lists (for tests and benches).
    pub fn parry_point_distance(&self, x: f64, y: f64) -> f64 {
        let d = self.outside_distance(x, y);
        if d <= 0.0 {
            return 0.0;
        }
        self.searched_point_distance(x, y, d)
    }

    /// True when the footprint at pose `s` touches no obstacle and stays in the map.
    pub fn pose_free(&self, robot: &Robot, s: &State) -> bool {
        if !self.contains(s.x, s.y) || !s.theta.is_finite() {
            return false;
        }
        if self.field.lower_bound(s.x, s.y) - robot.bounding_radius() > CONTACT_EPS {
            return true;
        }
        // The disk of the inscribed radius about the origin lies inside the footprint: when
        // the field shows an obstacle within it, no exact query is needed (the same
        // decision: the exact clearance would be 0). Most poses that planners reject are
        // in or against a wall.
        let inscribed = robot.inscribed_radius();
        if inscribed > 0.0 && self.distance_upper_bound(s.x, s.y) <= inscribed {
            return false;
        }
        self.clearance(robot, s) > CONTACT_EPS
    }

    /// True when holding (v, omega) for `duration` from `s` keeps the footprint free.
    ///
    /// Conservative advancement: every footprint point moves no faster than
    /// |v| + |omega|·R (R the footprint's bounding radius; |v| alone for a disk), so
    /// after a clearance d the robot may advance d / speed in time without touching anything.
    pub fn motion_free(&self, robot: &Robot, s: &State, v: f64, omega: f64, duration: f64) -> bool {
        self.arc_free(robot, s, &propagate(s, v, omega, duration), duration)
    }

    /// `motion_free` for an arc whose end `to` (= propagate(s, to.v, to.omega, duration))
    /// the caller already has, as Extend does.
    pub fn arc_free(&self, robot: &Robot, s: &State, to: &State, duration: f64) -> bool {
        let (v, omega) = (to.v, to.omega);
        if !self.contains(s.x, s.y) {
            return false;
        }
        // Most blocked arcs end inside an obstacle: one pose check rejects them at once.
        if !self.pose_free(robot, to) {
            return false;
        }
        let radius = robot.bounding_radius();
        // A centred disk looks the same at every heading: only its centre's speed counts.
        let turning = if robot.shape().as_ball().is_some() {
            0.0
        } else {
            omega.abs() * radius
        };
        let speed = v.abs() + turning;
        let (sin0, cos0) = s.theta.sin_cos();
        let mut t = 0.0;
        for _ in 0..MAX_ADVANCE_STEPS {
            let (dx, dy) = Turn::new(cos0, sin0, omega, t).offset(v);
            let (x, y) = (s.x + dx, s.y + dy);
            let mut d = self.field.lower_bound(x, y) - radius;
            if d < self.field.spacing {
                // Too near for the field to vouch for a useful step: the exact distance.
                let p = State::new(x, y, s.theta + omega * t, v, omega);
                d = d.max(self.clearance(robot, &p));
                if d <= CONTACT_EPS {
                    return false;
                }
            }
            if speed == 0.0 {
                return true;
            }
            t += d / speed;
            if t >= duration {
                return true;
            }
        }
        false
    }

    /// True when the footprint, facing along the segment either way, sweeps it freely:
    /// geometric trees re-root on merges, so an edge may later be read the other way.
    /// (Disks and rectangles look the same both ways; other polygons are checked twice.)
    pub fn segment_free(&self, robot: &Robot, a: [f64; 2], b: [f64; 2]) -> bool {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        if self.crosses_wall(robot.inscribed_radius(), a, b) {
            return false;
        }
        let s = State::new(a[0], a[1], dy.atan2(dx), 0.0, 0.0);
        if !self.motion_free(robot, &s, dx.hypot(dy), 0.0, 1.0) {
            return false;
        }
        if matches!(robot.footprint, crate::robot::Footprint::Polygon { .. }) {
            let back = State::new(b[0], b[1], (-dy).atan2(-dx), 0.0, 0.0);
            return self.motion_free(robot, &back, dx.hypot(dy), 0.0, 1.0);
        }
        true
    }

    /// True when the disk of radius `r` touches an obstacle at one of a few points of the
    /// segment a–b, visited midpoint first. Points 2r apart find every wall the disk's
    /// centre crosses, so on a map of walls a blocked segment shows it after a handful of
    /// point lookups, where the sweep would trace up to the wall first. False says nothing:
    /// the sweep decides. The footprint holds its inscribed disk, so true is exact.
    fn crosses_wall(&self, r: f64, a: [f64; 2], b: [f64; 2]) -> bool {
        const MAX_POINTS: usize = 32;
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if r <= 0.0 || len <= 2.0 * r {
            return false;
        }
        // Intervals: a power of two, so that each level halves the previous one's.
        let n = ((len / (2.0 * r)).ceil() as usize)
            .next_power_of_two()
            .min(MAX_POINTS);
        let mut step = n / 2;
        while step >= 1 {
            for i in (step..n).step_by(2 * step) {
                let t = i as f64 / n as f64;
                let (x, y) = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
                if self.field.lower_bound(x, y) < r && self.point_distance(x, y) < r {
                    return true;
                }
            }
            step /= 2;
        }
        false
    }
}

/// The clearance field over `bounds` at `spacing` (the raster's cells when there is one).
fn build_field(
    bounds: [f64; 4],
    spacing: f64,
    raster: Option<&Raster>,
    boxes: Option<&BoxIndex>,
    raster_boxes: usize,
    others: Option<&Compound>,
    cancel: &mut dyn FnMut() -> bool,
) -> Result<ClearanceField> {
    let (cols, rows) = match raster {
        Some(r) => (r.cols, r.rows),
        None => (
            (((bounds[2] - bounds[0]) / spacing).ceil() as usize).max(1),
            (((bounds[3] - bounds[1]) / spacing).ceil() as usize).max(1),
        ),
    };
    let mut field = ClearanceField {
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
    };
    let outside = |x: f64, y: f64| {
        (x - bounds[0])
            .min(bounds[2] - x)
            .min(y - bounds[1])
            .min(bounds[3] - y)
            .max(0.0)
    };
    // Boxes the transform does not cover: vector rectangles (or all, without a raster).
    let vector_boxes = boxes.is_some_and(|b| b.boxes.len() > raster_boxes);
    field.values = match raster {
        Some(r) => raster_distances(r, cancel)?,
        None => (0..cols * rows)
            .map(|k| {
                let (x, y) = field.centre(k);
                f32_down(outside(x, y))
            })
            .collect(),
    };
    // Distance to the circles and polygons at each centre, kept for the candidate pass.
    let mut others_at: Vec<f32> = Vec::new();
    if vector_boxes || others.is_some() {
        let id = Isometry2::identity();
        for k in 0..cols * rows {
            if k % 4096 == 0 {
                poll(cancel)?;
            }
            let (x, y) = field.centre(k);
            // The stored value rounds down: recompute the cap exactly.
            let mut d = match raster {
                Some(_) => f64::from(field.values[k]),
                None => outside(x, y),
            };
            if vector_boxes {
                d = boxes.map_or(d, |b| b.point_distance(x, y, d));
            }
            if let Some(o) = others {
                let e = o.distance_to_point(&id, &Point2::new(x, y), true);
                if cols * rows <= CANDIDATE_MAX_CELLS {
                    others_at.push(f32_down(e));
                }
                d = d.min(e);
            }
            field.values[k] = f32_down(d);
        }
    }
    let Some(boxes) = boxes else {
        return Ok(field);
    };
    if cols * rows > CANDIDATE_MAX_CELLS {
        return Ok(field);
    }
    let half_diagonal = spacing * std::f64::consts::FRAC_1_SQRT_2;
    let n = cols * rows;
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
    Ok(field)
}

/// Merges occupied pixels into few axis-aligned rectangles (world coordinates):
/// runs along each row, stacked with identical runs of the rows below.
pub fn merge_occupied_cells(r: &Raster) -> Vec<[f64; 4]> {
    merge_occupied_cells_cancellable(r, &mut || false).unwrap_or_default()
}

fn merge_occupied_cells_cancellable(
    r: &Raster,
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Vec<[f64; 4]>> {
    // (c0, c1, first row, last row) of stacks of identical runs; `open` is sorted by c0.
    let mut open: Vec<[u32; 4]> = Vec::new();
    let mut next: Vec<[u32; 4]> = Vec::new();
    let mut done: Vec<[u32; 4]> = Vec::new();
    for row in 0..r.rows {
        if row % 256 == 0 {
            poll(cancel)?;
        }
        let line = &r.cells[row * r.cols..(row + 1) * r.cols];
        let mut p = 0; // merge-join of this row's runs with the open stacks, both by c0
        let mut c = 0;
        while c < r.cols {
            if !line[c] {
                c += 1;
                continue;
            }
            let start = c;
            while c < r.cols && line[c] {
                c += 1;
            }
            let (c0, c1) = (start as u32, c as u32);
            while p < open.len() && open[p][0] < c0 {
                done.push(open[p]);
                p += 1;
            }
            if p < open.len() && open[p][0] == c0 && open[p][1] == c1 {
                next.push([c0, c1, open[p][2], row as u32]);
                p += 1;
            } else {
                next.push([c0, c1, row as u32, row as u32]);
            }
        }
        done.extend_from_slice(&open[p..]);
        std::mem::swap(&mut open, &mut next);
        next.clear();
    }
    done.append(&mut open);
    let (res, ox, oy) = (r.resolution, r.origin[0], r.origin[1]);
    Ok(done
        .iter()
        .map(|&[c0, c1, top, bottom]| {
            [
                ox + f64::from(c0) * res,
                oy + (r.rows - 1 - bottom as usize) as f64 * res,
                ox + f64::from(c1) * res,
                oy + (r.rows - top as usize) as f64 * res,
            ]
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{Footprint, BUNDLED_LIMITS};

    fn disk(r: f64) -> Robot {
        Robot::new(Footprint::Disk { radius: r }, BUNDLED_LIMITS).unwrap()
    }

    /// The world of an n x n raster of unit pixels at the origin (`cells` row-major, row 0
    /// at the top).
    fn unit_raster_world(cells: &[bool], n: usize) -> World {
        let r = Raster {
            cells,
            rows: n,
            cols: n,
            resolution: 1.0,
            origin: [0.0, 0.0],
        };
        let side = n as f64;
        World::new([0.0, 0.0, side, side], Some(&r), &Shapes::default()).unwrap()
    }

    /// A 20 x 20 raster with one occupied pixel at column 5, row 12 (covers x in [5, 6), y in [7, 8)).
    fn one_pixel_world() -> World {
        let mut cells = vec![false; 400];
        cells[12 * 20 + 5] = true;
        unit_raster_world(&cells, 20)
    }

    #[test]
    fn merging_covers_exactly_the_occupied_cells() {
        let rows = 7;
        let cols = 9;
        let cells: Vec<bool> = (0..rows * cols).map(|k| (k * 7919 % 13) < 5).collect();
        let r = Raster {
            cells: &cells,
            rows,
            cols,
            resolution: 0.5,
            origin: [1.0, -2.0],
        };
        let rects = merge_occupied_cells(&r);
        let mut covered = vec![0u32; rows * cols];
        for q in &rects {
            for row in 0..rows {
                for c in 0..cols {
                    let cx = 1.0 + (c as f64 + 0.5) * 0.5;
                    let cy = -2.0 + ((rows - 1 - row) as f64 + 0.5) * 0.5;
                    if cx > q[0] && cx < q[2] && cy > q[1] && cy < q[3] {
                        covered[row * cols + c] += 1;
                    }
                }
            }
        }
        for k in 0..rows * cols {
            assert_eq!(covered[k], u32::from(cells[k]), "cell {k}");
        }
        assert!(rects.len() < cells.iter().filter(|&&c| c).count());
    }

    #[test]
    fn disk_against_pixel_edges_and_corners_is_exact() {
        let w = one_pixel_world();
        let r = disk(1.0);
        let at = |x, y| w.pose_free(&r, &State::new(x, y, 0.0, 0.0, 0.0));
        // Edge: the pixel's left edge is x = 5; a unit disk centred at x = 4 - e is clear.
        assert!(at(3.999, 7.5));
        assert!(!at(4.001, 7.5));
        // Top edge y = 8.
        assert!(at(5.5, 9.001));
        assert!(!at(5.5, 8.999));
        // Corner (6, 8): clear just beyond distance 1 along the diagonal, blocked just inside.
        let k = 1.0 / 2f64.sqrt();
        assert!(at(6.0 + k * 1.0001, 8.0 + k * 1.0001));
        assert!(!at(6.0 + k * 0.9999, 8.0 + k * 0.9999));
        // Inside the map bounds only.
        assert!(!at(0.5, 5.0));
        assert!(!at(-3.0, 5.0));
    }

    #[test]
    fn motion_that_clips_a_corner_between_endpoints_is_blocked() {
        let w = one_pixel_world();
        let r = disk(0.2);
        // Both ends clear, the straight path y = x + 0.8 passes 0.14 from the pixel's
        // bottom-right corner (6, 7): less than the radius, so it must collide.
        let s = State::new(3.0, 3.8, std::f64::consts::FRAC_PI_4, 0.0, 0.0);
        assert!(w.pose_free(&r, &s));
        let len = 4.0 * 2f64.sqrt();
        let e = propagate(&s, len, 0.0, 1.0);
        assert!(w.pose_free(&r, &e));
        assert!(!w.motion_free(&r, &s, len, 0.0, 1.0));
        // y = x + 0.5 passes at 0.35 > 0.2: free.
        let s2 = State::new(3.0, 3.5, std::f64::consts::FRAC_PI_4, 0.0, 0.0);
        assert!(w.motion_free(&r, &s2, len, 0.0, 1.0));
    }

    #[test]
    fn segment_pre_check_never_changes_the_answer() {
        // A 40 x 40 raster with one-pixel walls every 8 columns, each with a gap: thin
        // walls are what a coarse point test could step over.
        let mut cells = vec![false; 1600];
        for row in 0..40 {
            for col in (6..40).step_by(8) {
                if row / 4 != col / 8 + 2 {
                    cells[row * 40 + col] = true;
                }
            }
        }
        let w = unit_raster_world(&cells, 40);
        let rect = Robot::new(
            Footprint::Rectangle {
                length: 1.6,
                width: 0.7,
            },
            BUNDLED_LIMITS,
        )
        .unwrap();
        let (mut blocked, mut free, mut by_points) = (0, 0, 0);
        for robot in [disk(0.45), rect] {
            for k in 0..2000u32 {
                // A deterministic spread of segments of every length and direction.
                let h = |i: u32| {
                    f64::from((k.wrapping_mul(2654435761).rotate_left(i)) % 3800) / 100.0 + 1.0
                };
                let (a, b) = ([h(0), h(7)], [h(13), h(21)]);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let s = State::new(a[0], a[1], dy.atan2(dx), 0.0, 0.0);
                if !w.pose_free(&robot, &s) {
                    continue;
                }
                let swept = w.motion_free(&robot, &s, dx.hypot(dy), 0.0, 1.0);
                assert_eq!(w.segment_free(&robot, a, b), swept, "{a:?} -> {b:?}");
                if w.crosses_wall(robot.inscribed_radius(), a, b) {
                    assert!(!swept, "pre-check blocked a free segment {a:?} -> {b:?}");
                    by_points += 1;
                }
                if swept {
                    free += 1
                } else {
                    blocked += 1
                }
            }
        }
        // Both answers occur, and the point test settles most blocked segments.
        assert!(
            free > 100 && blocked > 100,
            "{free} free, {blocked} blocked"
        );
        assert!(
            by_points * 2 > blocked,
            "{by_points} of {blocked} by points"
        );
    }

    #[test]
    fn arc_check_agrees_with_dense_sampling() {
        let w = one_pixel_world();
        let r = disk(0.8);
        let mut disagreements = 0;
        for k in 0..400 {
            let x = 1.5 + (k % 20) as f64 * 0.35;
            let y = 1.5 + (k / 20) as f64 * 0.35;
            let s = State::new(x, y, 0.3 * k as f64, 0.0, 0.0);
            if !w.pose_free(&r, &s) {
                continue;
            }
            let (v, om) = (6.0, 1.2 - 0.006 * k as f64);
            let sampled_free = (0..=2000).all(|i| {
                let p = propagate(&s, v, om, 0.5 * i as f64 / 2000.0);
                w.clearance(&r, &p) > 1e-6 && w.contains(p.x, p.y)
            });
            let checked = w.motion_free(&r, &s, v, om, 0.5);
            // Never optimistic; conservative only within sampling resolution.
            assert!(!checked || sampled_free, "optimistic at {s:?}");
            if checked != sampled_free {
                disagreements += 1;
            }
        }
        assert!(disagreements <= 2, "{disagreements}");
    }

    #[test]
    fn candidate_distances_equal_parry_distances() {
        let rows = 30;
        let cols = 40;
        let cells: Vec<bool> = (0..rows * cols).map(|k| (k * 7919 % 23) < 3).collect();
        let r = Raster {
            cells: &cells,
            rows,
            cols,
            resolution: 0.5,
            origin: [2.0, -1.0],
        };
        let shapes = Shapes {
            circles: vec![[8.0, 10.0, 1.0]],
            ..Default::default()
        };
        for shapes in [Shapes::default(), shapes] {
            let w = World::new([2.0, -1.0, 22.0, 14.0], Some(&r), &shapes).unwrap();
            let mut answered = 0;
            for k in 0..20_000 {
                let x = 1.5 + (k % 211) as f64 * 0.1013;
                let y = -1.5 + (k / 211) as f64 * 0.1609;
                let parry = w.parry_point_distance(x, y);
                if w.field.exact(x, y).is_some() {
                    answered += 1;
                    let d = w.point_distance(x, y);
                    assert!((d - parry).abs() < 1e-12, "({x}, {y}): {d} vs {parry}");
                }
            }
            assert!(answered > 5_000, "{answered}");
        }
    }

    #[test]
    fn rotating_rectangle_sweeps_into_obstacle() {
        // A long thin body next to a circle: rotating in place swings its tip into it.
        let shapes = Shapes {
            circles: vec![[5.0, 7.0, 0.5]],
            ..Default::default()
        };
        let w = World::new([0.0, 0.0, 10.0, 10.0], None, &shapes).unwrap();
        let r = Robot::new(
            Footprint::Rectangle {
                length: 6.0,
                width: 0.2,
            },
            BUNDLED_LIMITS,
        )
        .unwrap();
        let s = State::new(5.0, 5.0, 0.0, 0.0, 0.0);
        assert!(w.pose_free(&r, &s));
        assert!(!w.motion_free(&r, &s, 0.0, 1.0, std::f64::consts::PI));
        assert!(w.motion_free(&r, &s, 0.0, 1.0, 0.6));
    }

    #[test]
    fn bad_shapes_name_the_index() {
        let shapes = Shapes {
            rectangles: vec![[0.0, 0.0, 1.0, 1.0], [2.0, 2.0, 1.0, 3.0]],
            ..Default::default()
        };
        let e = World::new([0.0, 0.0, 10.0, 10.0], None, &shapes)
            .unwrap_err()
            .to_string();
        assert!(e.contains("rectangles[1]"), "{e}");
        let e = World::new([0.0, 0.0, f64::NAN, 10.0], None, &Shapes::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("bounds.xmax"), "{e}");
    }
    /// A pseudo-random raster (xorshift), `density` in [0, 1].
    fn noise(rows: usize, cols: usize, density: f64, seed: u64) -> Vec<bool> {
        let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..rows * cols)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x % 10_000) as f64 / 10_000.0 < density
            })
            .collect()
    }

    /// Distance from (x, y) to the closed pixel squares and the outside, by brute force.
    fn brute_point_distance(r: &Raster, x: f64, y: f64) -> f64 {
        let (x0, y0) = (r.origin[0], r.origin[1]);
        let (x1, y1) = (
            x0 + r.cols as f64 * r.resolution,
            y0 + r.rows as f64 * r.resolution,
        );
        let mut d = (x - x0).min(x1 - x).min(y - y0).min(y1 - y).max(0.0);
        for row in 0..r.rows {
            for c in 0..r.cols {
                if r.cells[row * r.cols + c] {
                    let sq = [
                        x0 + c as f64 * r.resolution,
                        y0 + (r.rows - 1 - row) as f64 * r.resolution,
                        x0 + (c + 1) as f64 * r.resolution,
                        y0 + (r.rows - row) as f64 * r.resolution,
                    ];
                    d = d.min(box_distance(&sq, x, y));
                }
            }
        }
        d
    }

    #[test]
    fn distance_transform_equals_brute_force() {
        // Small and wide rasters: the local scan and the whole-row envelope both answer.
        let cases = [
            (9, 13, 0.1),
            (17, 5, 0.4),
            (23, 31, 0.02),
            (6, 6, 0.0),
            (7, 4, 1.0),
            (12, 90, 0.004),
            (40, 70, 0.001),
            (3, 200, 0.01),
            (80, 80, 0.0),
            (61, 90, 0.0005),
        ];
        for (seed, (rows, cols, density)) in cases.into_iter().enumerate() {
            let mut cells = noise(rows, cols, density, seed as u64 + 1);
            if seed == 7 {
                cells.fill(false);
                cells[2] = true; // one pixel at the far left of the top row
            }
            if seed == 8 {
                cells[40 * 80 + 40] = true; // one pixel in the middle, far from the border
            }
            let r = Raster {
                cells: &cells,
                rows,
                cols,
                resolution: 0.25,
                origin: [-3.0, 1.5],
            };
            let values = raster_distances(&r, &mut || false).unwrap();
            for j in 0..rows {
                for i in 0..cols {
                    let (x, y) = (
                        -3.0 + (i as f64 + 0.5) * 0.25,
                        1.5 + (j as f64 + 0.5) * 0.25,
                    );
                    let want = brute_point_distance(&r, x, y);
                    let got = f64::from(values[j * cols + i]);
                    assert!(got <= want, "({i}, {j}) {got} > {want}");
                    assert!(
                        want - got <= 1e-6 * want + 1e-12,
                        "({i}, {j}) {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_fast_clearance_decision_is_the_exact_one() {
        // Raster walls alone, then with a rectangle, a circle and a triangle on top: the
        // field's bounds decide most points, and every decision equals the exact one.
        let (rows, cols) = (40, 50);
        let cells = noise(rows, cols, 0.15, 11);
        let r = Raster {
            cells: &cells,
            rows,
            cols,
            resolution: 0.5,
            origin: [0.0, 0.0],
        };
        let shapes = Shapes {
            rectangles: vec![[3.0, 3.0, 5.5, 4.0]],
            circles: vec![[12.0, 9.0, 1.3]],
            polygons: vec![vec![[18.0, 2.0], [22.0, 2.5], [19.0, 6.0]]],
        };
        let bounds = [0.0, 0.0, 25.0, 20.0];
        let worlds = [
            World::new(bounds, Some(&r), &Shapes::default()).unwrap(),
            World::new(bounds, Some(&r), &shapes).unwrap(),
            World::new(bounds, None, &shapes).unwrap(),
        ];
        // Bounds may differ from a raster's extent by 1e-9 of a coordinate; the field
        // measures from the raster's edge, the exact query from the bounds'.
        let open = vec![false; 4 * 1000];
        let wide = Raster {
            cells: &open,
            rows: 4,
            cols: 1000,
            resolution: 1.0,
            origin: [0.0, 0.0],
        };
        let w = World::new(
            [0.0, 0.0, 1000.0000009, 4.0],
            Some(&wide),
            &Shapes::default(),
        )
        .unwrap();
        let c = 0.5000007;
        assert!(w.point_clearance(999.5, 1.5) > c);
        assert!(
            w.point_clears(999.5, 1.5, c),
            "the bounds' edge, not the raster's"
        );
        for w in &worlds {
            let (mut free, mut blocked) = (0, 0);
            for k in 0..20_000u32 {
                let h = |i: u32| f64::from(k.wrapping_mul(2654435761).rotate_left(i) % 100_000);
                let (x, y) = (h(0) / 4000.0, h(11) / 5000.0);
                for c in [0.0, 0.1, 0.25, 0.5, 1.0, 2.0] {
                    let exact = w.point_clearance(x, y) > c;
                    assert_eq!(w.point_clears(x, y, c), exact, "({x}, {y}), clearance {c}");
                    if exact {
                        free += 1;
                    } else {
                        blocked += 1;
                    }
                }
            }
            assert!(
                free > 10_000 && blocked > 10_000,
                "{free} free, {blocked} blocked"
            );
        }
        // Pose checks reject by the field's upper bound where the inscribed disk already
        // meets a wall: the same decisions as the exact clearance, for every footprint.
        let robots = [
            Robot::new(Footprint::Disk { radius: 0.4 }, BUNDLED_LIMITS).unwrap(),
            Robot::new(
                Footprint::Rectangle {
                    length: 1.2,
                    width: 0.5,
                },
                BUNDLED_LIMITS,
            )
            .unwrap(),
            Robot::new(
                Footprint::Polygon {
                    vertices: vec![[-0.5, -0.4], [0.8, 0.0], [-0.5, 0.4]],
                },
                BUNDLED_LIMITS,
            )
            .unwrap(),
        ];
        for w in &worlds {
            for robot in &robots {
                let mut rejected_by_bound = 0;
                for k in 0..5_000u32 {
                    let h = |i: u32| f64::from(k.wrapping_mul(2654435761).rotate_left(i) % 100_000);
                    let s = State::new(h(0) / 4000.0, h(11) / 5000.0, h(5) / 15_000.0, 0.0, 0.0);
                    let exact = w.contains(s.x, s.y) && w.clearance(robot, &s) > CONTACT_EPS;
                    assert_eq!(
                        w.pose_free(robot, &s),
                        exact,
                        "{s:?}, {:?}",
                        robot.footprint
                    );
                    rejected_by_bound += usize::from(
                        w.contains(s.x, s.y)
                            && w.distance_upper_bound(s.x, s.y) <= robot.inscribed_radius(),
                    );
                }
                assert!(
                    rejected_by_bound > 200,
                    "{rejected_by_bound} rejected by the bound"
                );
            }
        }
    }

    #[test]
    fn point_and_footprint_distances_equal_brute_force() {
        let (rows, cols) = (24, 30);
        let cells = noise(rows, cols, 0.08, 5);
        let r = Raster {
            cells: &cells,
            rows,
            cols,
            resolution: 0.5,
            origin: [1.0, 2.0],
        };
        let w = World::new([1.0, 2.0, 16.0, 14.0], Some(&r), &Shapes::default()).unwrap();
        let robots = [
            Robot::new(
                Footprint::Rectangle {
                    length: 1.7,
                    width: 0.6,
                },
                BUNDLED_LIMITS,
            )
            .unwrap(),
            Robot::new(
                Footprint::Polygon {
                    vertices: vec![[2.0, 0.0], [3.0, 0.5], [2.0, 1.0]],
                },
                BUNDLED_LIMITS,
            )
            .unwrap(),
        ];
        let squares: Vec<[f64; 4]> = (0..rows * cols)
            .filter(|&k| cells[k])
            .map(|k| {
                let (row, c) = (k / cols, k % cols);
                [
                    1.0 + c as f64 * 0.5,
                    2.0 + (rows - 1 - row) as f64 * 0.5,
                    1.0 + (c + 1) as f64 * 0.5,
                    2.0 + (rows - row) as f64 * 0.5,
                ]
            })
            .collect();
        for k in 0..600 {
            let x = 1.0 + (k * 37 % 601) as f64 * 0.025;
            let y = 2.0 + (k * 53 % 479) as f64 * 0.025;
            let want = brute_point_distance(&r, x, y);
            assert!((w.point_distance(x, y) - want).abs() < 1e-12, "({x}, {y})");
            assert!(
                (w.parry_point_distance(x, y) - want).abs() < 1e-12,
                "({x}, {y})"
            );
            let s = State::new(x, y, k as f64 * 0.37, 0.0, 0.0);
            for robot in &robots {
                let iso = s.isometry();
                let shape = robot.shape().as_ref();
                let a = shape.compute_aabb(&iso);
                let b = w.bounds();
                let mut want = (a.mins.x - b[0])
                    .min(b[2] - a.maxs.x)
                    .min(a.mins.y - b[1])
                    .min(b[3] - a.maxs.y)
                    .max(0.0);
                for q in &squares {
                    let half = Vector2::new(0.5 * (q[2] - q[0]), 0.5 * (q[3] - q[1]));
                    let at = Isometry2::translation(0.5 * (q[0] + q[2]), 0.5 * (q[1] + q[3]));
                    let d = parry2d::query::distance(&iso, shape, &at, &Cuboid::new(half)).unwrap();
                    want = want.min(d);
                }
                let got = w.clearance(robot, &s);
                assert!((got - want).abs() < 1e-9, "({x}, {y}): {got} vs {want}");
            }
        }
    }

    #[test]
    fn a_footprint_far_from_its_reference_point_stays_inside() {
        // Issue 10, defect 5: a triangle 25 units ahead on a 10 x 10 map.
        let w = World::new([0.0, 0.0, 10.0, 10.0], None, &Shapes::default()).unwrap();
        let r = Robot::new(
            Footprint::Polygon {
                vertices: vec![[25.0, 0.0], [26.0, 0.0], [25.0, 1.0]],
            },
            BUNDLED_LIMITS,
        )
        .unwrap();
        for k in 0..400 {
            let s = State::new(
                0.1 + (k % 20) as f64 * 0.5,
                0.1 + (k / 20) as f64 * 0.5,
                k as f64 * 0.1,
                0.0,
                0.0,
            );
            assert!(!w.pose_free(&r, &s), "{s:?}");
        }
        // On a 100 x 100 map it fits where the triangle is inside, and only there.
        let w = World::new([0.0, 0.0, 100.0, 100.0], None, &Shapes::default()).unwrap();
        assert!(w.pose_free(&r, &State::new(50.0, 50.0, 0.0, 0.0, 0.0)));
        assert!(!w.pose_free(&r, &State::new(74.5, 50.0, 0.0, 0.0, 0.0)));
        assert!(w.pose_free(&r, &State::new(73.9, 50.0, 0.0, 0.0, 0.0)));
    }

    #[test]
    fn magnitudes_the_geometry_cannot_represent_are_rejected() {
        // Issue 10, defect 1: these panicked inside parry.
        for b in [[0.0, 0.0, 1e155, 1e155], [-1.0, -9.66e170, 0.0, 0.0]] {
            let e = World::new(b, None, &Shapes::default())
                .unwrap_err()
                .to_string();
            assert!(e.contains("bounds.") && e.contains("magnitude"), "{e}");
        }
        let cells = vec![false; 4];
        let r = Raster {
            cells: &cells,
            rows: 2,
            cols: 2,
            resolution: 1e155,
            origin: [0.0, 0.0],
        };
        let e = World::new([0.0, 0.0, 2e155, 2e155], Some(&r), &Shapes::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("resolution") && e.contains("1e155"), "{e}");
        let shapes = Shapes {
            circles: vec![[1.0, 1.0, 1e200]],
            ..Default::default()
        };
        let e = World::new([0.0, 0.0, 10.0, 10.0], None, &shapes)
            .unwrap_err()
            .to_string();
        assert!(e.contains("circles[0]"), "{e}");
        let e = World::new([0.0, 0.0, 1e-9, 1.0], None, &Shapes::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("bounds"), "{e}");
        let e = World::new(
            [0.0, 0.0, 3.0, 2.0],
            Some(&Raster {
                resolution: 1.0,
                ..r
            }),
            &Shapes::default(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("bounds"), "{e}");
    }

    #[test]
    fn building_polls_the_cancel_hook() {
        let cells = noise(300, 300, 0.1, 3);
        let r = Raster {
            cells: &cells,
            rows: 300,
            cols: 300,
            resolution: 1.0,
            origin: [0.0, 0.0],
        };
        let mut calls = 0;
        let e = World::build(
            [0.0, 0.0, 300.0, 300.0],
            Some(&r),
            &Shapes::default(),
            &mut || {
                calls += 1;
                calls > 3
            },
        )
        .unwrap_err();
        assert_eq!(e, Error::Cancelled);
        assert!(World::new([0.0, 0.0, 300.0, 300.0], Some(&r), &Shapes::default()).is_ok());
    }

    #[test]
    fn non_convex_polygons_are_split_not_hulled() {
        // A square with a notch cut into its right side: the notch stays free.
        let notched = vec![
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 1.5],
            [2.0, 2.0],
            [4.0, 2.5],
            [4.0, 4.0],
            [0.0, 4.0],
        ];
        let shapes = Shapes {
            polygons: vec![notched],
            ..Default::default()
        };
        let w = World::new([-1.0, -1.0, 10.0, 10.0], None, &shapes).unwrap();
        let r = disk(0.1);
        let at = |x, y| w.pose_free(&r, &State::new(x, y, 0.0, 0.0, 0.0));
        assert!(at(3.7, 2.0), "inside the notch, which the hull would fill");
        assert!(!at(1.0, 2.0) && !at(3.5, 0.5) && !at(3.5, 3.5));
        assert!(at(4.5, 2.0));
        let bowtie = Shapes {
            polygons: vec![vec![[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]]],
            ..Default::default()
        };
        let e = World::new([-1.0, -1.0, 10.0, 10.0], None, &bowtie)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("polygons[0]") && e.contains("self-intersecting"),
            "{e}"
        );
    }

    #[test]
    fn a_pose_that_is_not_a_number_is_contact_not_a_hang() {
        // Found by the world_build fuzz target: a NaN heading looped forever in `clearance`.
        let shapes = Shapes {
            rectangles: vec![[4.0, 4.0, 5.0, 5.0]],
            ..Default::default()
        };
        let w = World::new([0.0, 0.0, 10.0, 10.0], None, &shapes).unwrap();
        let rect = Robot::new(
            Footprint::Rectangle {
                length: 1.0,
                width: 0.5,
            },
            BUNDLED_LIMITS,
        )
        .unwrap();
        for r in [rect, disk(0.5)] {
            for s in [
                State::new(2.0, 2.0, f64::NAN, 0.0, 0.0),
                State::new(f64::NAN, 2.0, 0.0, 0.0, 0.0),
                State::new(2.0, 2.0, f64::INFINITY, 0.0, 0.0),
            ] {
                assert_eq!(w.clearance(&r, &s), 0.0);
                assert!(!w.pose_free(&r, &s));
                assert!(!w.motion_free(&r, &s, 1.0, 0.5, 0.5));
            }
        }
    }
}

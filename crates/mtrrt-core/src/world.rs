//! The world: obstacles as parry2d shapes in a bounding-volume hierarchy, plus a
//! clearance field that answers most motion checks without touching the BVH.
//!
//! One question is asked of it: does this footprint, moving along this
//! constant-(v, omega) arc, touch an obstacle or leave the map? The answer is
//! conservative, never optimistic: conservative advancement on exact parry
//! distances (and on a Lipschitz lower bound of them, the field) can declare a
//! grazing motion blocked, but never lets a colliding one through.

use crate::error::{check_positive, invalid, Result};
use crate::robot::{propagate, Robot, State, Turn};
use nalgebra::{Isometry2, Point2, Vector2};
use parry2d::bounding_volume::Aabb;
use parry2d::query::PointQuery;
use parry2d::shape::{Compound, SharedShape};

/// Below this distance (map units) a footprint counts as touching an obstacle.
pub const CONTACT_EPS: f64 = 1e-9;
/// Conservative-advancement steps one motion may take before it is declared blocked
/// (only a motion grazing an obstacle within ~1e-3 units gets near this).
const MAX_ADVANCE_STEPS: usize = 20_000;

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
    /// Convex polygons, world vertices.
    pub polygons: Vec<Vec<[f64; 2]>>,
}

/// Distances to the obstacles on a regular grid, two ways:
/// - `values`: the exact distance at each cell centre, which bounds it anywhere by the
///   triangle inequality: d(p) ≥ d(node) − |p − node|;
/// - `candidates`: for cells near obstacles, the axis-aligned rectangles that can hold the
///   nearest obstacle point of any p in the cell (those within d(node) + 2r of the centre,
///   r the half-diagonal), so the exact distance there is a min over a few boxes.
#[derive(Debug, Clone)]
struct ClearanceField {
    x0: f64,
    y0: f64,
    spacing: f64,
    cols: usize,
    rows: usize,
    values: Vec<f64>,
    /// Cell k's candidates are `rects[cand_ids[cand_start[k]..cand_start[k + 1]]]`;
    /// an empty range means "ask parry" (far from obstacles, or near a non-box shape).
    cand_start: Vec<u32>,
    cand_ids: Vec<u32>,
    rects: Vec<[f64; 4]>,
}

/// Candidate lists are kept only where they stay short.
const MAX_CANDIDATES: usize = 24;
/// ... and only for cells this many spacings or nearer to an obstacle.
const CANDIDATE_RANGE: f64 = 24.0;

#[inline]
fn box_distance(r: &[f64; 4], x: f64, y: f64) -> f64 {
    let dx = (r[0] - x).max(x - r[2]).max(0.0);
    let dy = (r[1] - y).max(y - r[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

impl ClearanceField {
    /// `rect_of[part]` is the world box of compound part `part` when it is an axis-aligned box.
    fn build(
        bounds: [f64; 4],
        spacing: f64,
        obstacles: &Compound,
        rect_of: &[Option<[f64; 4]>],
    ) -> ClearanceField {
        let cols = (((bounds[2] - bounds[0]) / spacing).ceil() as usize).max(1);
        let rows = (((bounds[3] - bounds[1]) / spacing).ceil() as usize).max(1);
        let half_diagonal = spacing * std::f64::consts::FRAC_1_SQRT_2;
        let mut values = Vec::with_capacity(cols * rows);
        let mut cand_start = Vec::with_capacity(cols * rows + 1);
        let mut cand_ids: Vec<u32> = Vec::new();
        let mut rect_index: Vec<Option<u32>> = vec![None; rect_of.len()];
        let mut rects: Vec<[f64; 4]> = Vec::new();
        let id = Isometry2::identity();
        let mut found: Vec<u32> = Vec::new();
        for j in 0..rows {
            for i in 0..cols {
                let (x, y) = (
                    bounds[0] + (i as f64 + 0.5) * spacing,
                    bounds[1] + (j as f64 + 0.5) * spacing,
                );
                let d = obstacles.distance_to_point(&id, &Point2::new(x, y), true);
                values.push(d);
                cand_start.push(cand_ids.len() as u32);
                if d > CANDIDATE_RANGE * spacing {
                    continue;
                }
                let reach = d + 2.0 * half_diagonal;
                let query = Aabb::new(
                    Point2::new(x - reach, y - reach),
                    Point2::new(x + reach, y + reach),
                );
                found.clear();
                let mut boxes_only = true;
                for part in obstacles.bvh().intersect_aabb(&query) {
                    match rect_of[part as usize] {
                        Some(r) if box_distance(&r, x, y) <= reach => found.push(part),
                        Some(_) => {}
                        None => boxes_only = false,
                    }
                }
                if boxes_only && !found.is_empty() && found.len() <= MAX_CANDIDATES {
                    found.sort_unstable();
                    for &part in &found {
                        let k = *rect_index[part as usize].get_or_insert_with(|| {
                            rects.push(rect_of[part as usize].expect("a box"));
                            (rects.len() - 1) as u32
                        });
                        cand_ids.push(k);
                    }
                }
            }
        }
        cand_start.push(cand_ids.len() as u32);
        ClearanceField {
            x0: bounds[0],
            y0: bounds[1],
            spacing,
            cols,
            rows,
            values,
            cand_start,
            cand_ids,
            rects,
        }
    }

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
    fn lower_bound(&self, x: f64, y: f64) -> f64 {
        let (k, nx, ny) = self.cell(x, y);
        let (dx, dy) = (x - nx, y - ny);
        self.values[k] - (dx * dx + dy * dy).sqrt()
    }

    /// The exact distance from (x, y) to the obstacles when the cell's candidates
    /// decide it, else None.
    #[inline]
    fn exact(&self, x: f64, y: f64) -> Option<f64> {
        let (k, nx, ny) = self.cell(x, y);
        let (a, b) = (self.cand_start[k] as usize, self.cand_start[k + 1] as usize);
        if a == b || (x - nx).abs() > 0.5 * self.spacing || (y - ny).abs() > 0.5 * self.spacing {
            return None;
        }
        let d = self.cand_ids[a..b]
            .iter()
            .map(|&r| box_distance(&self.rects[r as usize], x, y))
            .fold(f64::INFINITY, f64::min);
        Some(d)
    }
}

/// Obstacles, map bounds and the acceleration structures over them.
#[derive(Clone)]
pub struct World {
    bounds: [f64; 4],
    obstacles: Compound,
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
    /// Builds the world from an optional raster and optional primitives. Everything
    /// outside `bounds` (`[xmin, ymin, xmax, ymax]`) is an obstacle.
    pub fn new(bounds: [f64; 4], raster: Option<&Raster>, shapes: &Shapes) -> Result<World> {
        for (k, name) in ["xmin", "ymin", "xmax", "ymax"].iter().enumerate() {
            if !bounds[k].is_finite() {
                return Err(invalid(
                    &format!("bounds.{name}"),
                    bounds[k],
                    "must be finite",
                ));
            }
        }
        if bounds[2] <= bounds[0] || bounds[3] <= bounds[1] {
            return Err(invalid(
                "bounds",
                format!("{bounds:?}"),
                "must have xmax > xmin and ymax > ymin",
            ));
        }
        let mut parts: Vec<(Isometry2<f64>, SharedShape)> = Vec::new();
        let mut spacing = (bounds[2] - bounds[0]).max(bounds[3] - bounds[1]) / 512.0;
        if let Some(r) = raster {
            check_positive("resolution", r.resolution)?;
            if r.cells.len() != r.rows * r.cols || r.rows == 0 || r.cols == 0 {
                return Err(invalid(
                    "occupancy",
                    format!("{} cells", r.cells.len()),
                    &format!(
                        "must be a non-empty rows x cols grid ({} x {})",
                        r.rows, r.cols
                    ),
                ));
            }
            spacing = r.resolution;
            for rect in merge_occupied_cells(r) {
                push_box(&mut parts, rect);
            }
        }
        for (k, rect) in shapes.rectangles.iter().enumerate() {
            if rect.iter().any(|v| !v.is_finite()) || rect[2] <= rect[0] || rect[3] <= rect[1] {
                return Err(invalid(
                    &format!("rectangles[{k}]"),
                    format!("{rect:?}"),
                    "must be finite [xmin, ymin, xmax, ymax] with xmax > xmin and ymax > ymin",
                ));
            }
            push_box(&mut parts, *rect);
        }
        for (k, c) in shapes.circles.iter().enumerate() {
            if c.iter().any(|v| !v.is_finite()) || c[2] <= 0.0 {
                return Err(invalid(
                    &format!("circles[{k}]"),
                    format!("{c:?}"),
                    "must be finite [cx, cy, r] with r > 0",
                ));
            }
            parts.push((Isometry2::translation(c[0], c[1]), SharedShape::ball(c[2])));
        }
        for (k, poly) in shapes.polygons.iter().enumerate() {
            let pts: Vec<Point2<f64>> = poly.iter().map(|p| Point2::new(p[0], p[1])).collect();
            let shape = if pts.len() >= 3 && pts.iter().all(|p| p.x.is_finite() && p.y.is_finite())
            {
                SharedShape::convex_hull(&pts)
            } else {
                None
            };
            let shape = shape.ok_or_else(|| {
                invalid(
                    &format!("polygons[{k}]"),
                    format!("{poly:?}"),
                    "must be at least 3 finite points with non-zero area",
                )
            })?;
            parts.push((Isometry2::identity(), shape));
        }
        let obstacle_count = parts.len();
        // Thick walls just outside the bounds make "stay inside the map" one more contact.
        let (w, h) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let t = w.max(h);
        push_box(
            &mut parts,
            [bounds[0] - t, bounds[1] - t, bounds[2] + t, bounds[1]],
        );
        push_box(
            &mut parts,
            [bounds[0] - t, bounds[3], bounds[2] + t, bounds[3] + t],
        );
        push_box(&mut parts, [bounds[0] - t, bounds[1], bounds[0], bounds[3]]);
        push_box(&mut parts, [bounds[2], bounds[1], bounds[2] + t, bounds[3]]);
        let obstacles = Compound::new(parts);
        let rect_of: Vec<Option<[f64; 4]>> = obstacles
            .shapes()
            .iter()
            .map(|(iso, shape)| {
                let c = shape.as_cuboid().filter(|_| iso.rotation.angle() == 0.0)?;
                let (t, h) = (iso.translation.vector, c.half_extents);
                Some([t.x - h.x, t.y - h.y, t.x + h.x, t.y + h.y])
            })
            .collect();
        let field = ClearanceField::build(bounds, spacing, &obstacles, &rect_of);
        Ok(World {
            bounds,
            obstacles,
            field,
            obstacle_count,
        })
    }

    /// `[xmin, ymin, xmax, ymax]`.
    pub fn bounds(&self) -> [f64; 4] {
        self.bounds
    }

    /// Number of parry shapes the obstacles became (merged rectangles, circles, polygons).
    pub fn obstacle_count(&self) -> usize {
        self.obstacle_count
    }

    /// True when (x, y) is inside the map bounds.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.bounds[0] && x <= self.bounds[2] && y >= self.bounds[1] && y <= self.bounds[3]
    }

    /// Exact distance from the footprint at `s` to the nearest obstacle (0 when touching).
    pub fn clearance(&self, robot: &Robot, s: &State) -> f64 {
        let id = Isometry2::identity();
        if let Some(ball) = robot.shape().as_ball() {
            let d = self.field.exact(s.x, s.y).unwrap_or_else(|| {
                self.obstacles
                    .distance_to_point(&id, &Point2::new(s.x, s.y), true)
            });
            return (d - ball.radius).max(0.0);
        }
        // A query parry cannot answer counts as contact: conservative.
        parry2d::query::distance(&s.isometry(), robot.shape().as_ref(), &id, &self.obstacles)
            .unwrap_or(0.0)
    }

    /// A lower bound of the distance from (x, y) to the nearest obstacle (the field's).
    #[inline]
    pub fn distance_bound(&self, x: f64, y: f64) -> f64 {
        self.field.lower_bound(x, y)
    }

    /// Exact distance from the point (x, y) to the nearest obstacle (0 inside one).
    #[inline]
    pub fn point_clearance(&self, x: f64, y: f64) -> f64 {
        if !self.contains(x, y) {
            return 0.0;
        }
        let lb = self.field.lower_bound(x, y);
        if lb > 2.0 * self.field.spacing {
            return lb; // a bound is enough for the callers' thresholds far from walls
        }
        self.field
            .exact(x, y)
            .unwrap_or_else(|| self.parry_point_distance(x, y))
    }

    /// Exact distance from (x, y) to the nearest obstacle as parry computes it,
    /// bypassing the field's candidate lists (for tests and benches).
    pub fn parry_point_distance(&self, x: f64, y: f64) -> f64 {
        self.obstacles
            .distance_to_point(&Isometry2::identity(), &Point2::new(x, y), true)
    }

    /// True when the footprint at pose `s` touches no obstacle and stays in the map.
    pub fn pose_free(&self, robot: &Robot, s: &State) -> bool {
        if !self.contains(s.x, s.y) {
            return false;
        }
        self.field.lower_bound(s.x, s.y) - robot.bounding_radius() > CONTACT_EPS
            || self.clearance(robot, s) > CONTACT_EPS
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
}

fn push_box(parts: &mut Vec<(Isometry2<f64>, SharedShape)>, r: [f64; 4]) {
    let half = Vector2::new(0.5 * (r[2] - r[0]), 0.5 * (r[3] - r[1]));
    let centre = Isometry2::translation(0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]));
    parts.push((centre, SharedShape::cuboid(half.x, half.y)));
}

/// Merges occupied pixels into few axis-aligned rectangles (world coordinates):
/// runs along each row, stacked with identical runs of the rows below.
pub fn merge_occupied_cells(r: &Raster) -> Vec<[f64; 4]> {
    // (c0, c1) -> (first row, last row) of an open stack of identical runs.
    let mut open: Vec<(usize, usize, usize, usize)> = Vec::new();
    let mut done: Vec<(usize, usize, usize, usize)> = Vec::new();
    for row in 0..r.rows {
        let line = &r.cells[row * r.cols..(row + 1) * r.cols];
        let mut runs = Vec::new();
        let mut c = 0;
        while c < r.cols {
            if line[c] {
                let start = c;
                while c < r.cols && line[c] {
                    c += 1;
                }
                runs.push((start, c));
            } else {
                c += 1;
            }
        }
        let mut next = Vec::with_capacity(runs.len());
        for &(c0, c1) in &runs {
            if let Some(k) = open.iter().position(|o| o.0 == c0 && o.1 == c1) {
                let o = open.swap_remove(k);
                next.push((c0, c1, o.2, row));
            } else {
                next.push((c0, c1, row, row));
            }
        }
        done.append(&mut open);
        open = next;
    }
    done.append(&mut open);
    done.sort_unstable_by_key(|o| (o.2, o.0));
    let (res, ox, oy) = (r.resolution, r.origin[0], r.origin[1]);
    done.iter()
        .map(|&(c0, c1, top, bottom)| {
            [
                ox + c0 as f64 * res,
                oy + (r.rows - 1 - bottom) as f64 * res,
                ox + c1 as f64 * res,
                oy + (r.rows - top) as f64 * res,
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{Footprint, BUNDLED_LIMITS};

    fn disk(r: f64) -> Robot {
        Robot::new(Footprint::Disk { radius: r }, BUNDLED_LIMITS).unwrap()
    }

    /// A 20 x 20 raster with one occupied pixel at column 5, row 12 (covers x in [5, 6), y in [7, 8)).
    fn one_pixel_world() -> World {
        let mut cells = vec![false; 400];
        cells[12 * 20 + 5] = true;
        let r = Raster {
            cells: &cells,
            rows: 20,
            cols: 20,
            resolution: 1.0,
            origin: [0.0, 0.0],
        };
        World::new([0.0, 0.0, 20.0, 20.0], Some(&r), &Shapes::default()).unwrap()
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
                if let Some(d) = w.field.exact(x, y) {
                    answered += 1;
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
}

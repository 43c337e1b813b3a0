//! Non-convex polygon obstacles, kept as their closed outlines. A BVH over the edges
//! answers distances (a triangulation's slivers span the polygon and defeat any BVH),
//! and the side of the nearest edge says whether a point is inside.

use nalgebra::{Isometry2, Point2, Vector2};
use parry2d::bounding_volume::{Aabb, BoundingVolume};
use parry2d::query::PointQuery;
use parry2d::shape::{Polyline, Shape};

/// The non-convex polygons of a world, each with its bounding box.
#[derive(Clone, Default)]
pub(super) struct Outlines {
    lines: Vec<(Aabb, Polyline)>,
}

/// Distance between two boxes (0 when they overlap).
fn aabb_gap(a: &Aabb, b: &Aabb) -> f64 {
    let dx = (a.mins.x - b.maxs.x).max(b.mins.x - a.maxs.x).max(0.0);
    let dy = (a.mins.y - b.maxs.y).max(b.mins.y - a.maxs.y).max(0.0);
    dx.hypot(dy)
}

impl Outlines {
    /// Adds a simple polygon given counter-clockwise (`polygon::simple_ccw`).
    pub(super) fn push(&mut self, pts: &[Point2<f64>]) {
        let n = pts.len() as u32;
        let edges: Vec<[u32; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
        let line = Polyline::new(pts.to_vec(), Some(edges));
        self.lines.push((line.local_aabb(), line));
    }

    pub(super) fn len(&self) -> usize {
        self.lines.len()
    }

    pub(super) fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// Distance from (x, y) to the polygons, at most `cap` (0 inside one).
    pub(super) fn point_distance(&self, x: f64, y: f64, cap: f64) -> f64 {
        let p = Point2::new(x, y);
        let mut d = cap;
        for (aabb, line) in &self.lines {
            if d <= 0.0 {
                break;
            }
            if aabb.distance_to_local_point(&p, true) < d {
                d = d.min(distance_inside_zero(line, &p));
            }
        }
        d
    }

    /// Distance from the convex `shape` at `iso` to the polygons, at most `cap` (0 when
    /// touching or inside one). A query parry cannot answer counts as contact.
    pub(super) fn shape_distance(&self, iso: &Isometry2<f64>, shape: &dyn Shape, cap: f64) -> f64 {
        let bounds = shape.compute_aabb(iso);
        let mut d = cap;
        for (aabb, line) in &self.lines {
            if d <= 0.0 {
                break;
            }
            if aabb_gap(aabb, &bounds) >= d {
                continue;
            }
            let e =
                parry2d::query::distance(iso, shape, &Isometry2::identity(), line).unwrap_or(0.0);
            if e > 0.0 && aabb.intersects(&bounds) {
                // Clear of the outline, the shape is wholly inside or wholly outside:
                // one of its points decides.
                let inside = match shape.as_support_map() {
                    Some(s) => {
                        let q = iso * s.local_support_point(&Vector2::x());
                        distance_inside_zero(line, &q) <= 0.0
                    }
                    None => true,
                };
                d = d.min(if inside { 0.0 } else { e });
            } else {
                d = d.min(e);
            }
        }
        d
    }
}

/// Distance from `p` to the polygon bounded by the closed counter-clockwise `line`, 0 inside.
fn distance_inside_zero(line: &Polyline, p: &Point2<f64>) -> f64 {
    let (proj, _) = line.project_local_point_assuming_solid_interior_ccw(*p);
    if proj.is_inside {
        0.0
    } else {
        (p - proj.point).norm()
    }
}

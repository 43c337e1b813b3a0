//! Non-convex polygon obstacles, kept as their closed outlines. A BVH over the edges
//! answers distances (a triangulation's slivers span the polygon and defeat any BVH),
//! and the side of the nearest edge says whether a point is inside.

use nalgebra::{Isometry2, Point2, Vector2};
use parry2d::bounding_volume::{Aabb, BoundingVolume};
use parry2d::partitioning::{Bvh, BvhBuildStrategy, BvhNode};
use parry2d::query::PointQuery;
use parry2d::shape::{Polyline, Shape};
use std::cell::Cell;

/// The non-convex polygons of a world, with a BVH over their bounding boxes.
#[derive(Clone, Default)]
pub(super) struct Outlines {
    lines: Vec<Polyline>,
    bvh: Bvh,
}

/// Distance between two boxes (0 when they overlap).
fn aabb_gap(a: &Aabb, b: &Aabb) -> f64 {
    let dx = (a.mins.x - b.maxs.x).max(b.mins.x - a.maxs.x).max(0.0);
    let dy = (a.mins.y - b.maxs.y).max(b.mins.y - a.maxs.y).max(0.0);
    dx.hypot(dy)
}

impl Outlines {
    /// The outlines of simple polygons given counter-clockwise (`polygon::simple_ccw`).
    pub(super) fn new(polygons: Vec<Vec<Point2<f64>>>) -> Outlines {
        let lines: Vec<Polyline> = polygons
            .into_iter()
            .map(|pts| {
                let n = pts.len() as u32;
                let edges: Vec<[u32; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
                Polyline::new(pts, Some(edges))
            })
            .collect();
        let boxes: Vec<Aabb> = lines.iter().map(|l| l.local_aabb()).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
        Outlines { lines, bvh }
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
        let best = Cell::new(cap);
        let near = |n: &BvhNode| n.aabb().distance_to_local_point(&p, true) < best.get();
        for k in self.bvh.leaves(near) {
            best.set(
                best.get()
                    .min(distance_inside_zero(&self.lines[k as usize], &p)),
            );
            if best.get() <= 0.0 {
                break;
            }
        }
        best.get()
    }

    /// Distance from the convex `shape` at `iso` to the polygons, at most `cap` (0 when
    /// touching or inside one). A query parry cannot answer counts as contact.
    pub(super) fn shape_distance(&self, iso: &Isometry2<f64>, shape: &dyn Shape, cap: f64) -> f64 {
        let bounds = shape.compute_aabb(iso);
        let best = Cell::new(cap);
        let near = |n: &BvhNode| aabb_gap(&n.aabb(), &bounds) < best.get();
        for k in self.bvh.leaves(near) {
            let line = &self.lines[k as usize];
            let e =
                parry2d::query::distance(iso, shape, &Isometry2::identity(), line).unwrap_or(0.0);
            // Clear of the outline, the shape is wholly inside or wholly outside: one of its
            // points decides (outside for sure when the boxes do not meet).
            let inside = e > 0.0
                && line.local_aabb().intersects(&bounds)
                && shape.as_support_map().is_none_or(|s| {
                    let q = iso * s.local_support_point(&Vector2::x());
                    distance_inside_zero(line, &q) <= 0.0
                });
            best.set(best.get().min(if inside { 0.0 } else { e }));
            if best.get() <= 0.0 {
                break;
            }
        }
        best.get()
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

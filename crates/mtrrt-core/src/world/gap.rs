//! A cheap lower bound of the distance between a convex footprint and axis-aligned boxes:
//! the largest gap along the separating axes (the boxes' axes and the footprint's edge
//! normals). Projection onto a unit axis shrinks no distance, so every gap is at most the
//! distance; and two convex polygons are apart exactly when one of these axes separates
//! them, so the bound is 0 exactly when they touch or overlap. The collision checks need
//! only that: a bound for conservative advancement and an exact yes or no.

use nalgebra::Isometry2;
use parry2d::shape::SharedShape;

/// A convex footprint placed at a pose: its world vertices and unit edge normals.
pub struct PlacedPolygon {
    /// The polygon's extent along x and y: [x0, y0, x1, y1].
    aabb: [f64; 4],
    /// Each unit edge normal with the polygon's own extent [lo, hi] along it.
    axes: Vec<([f64; 2], [f64; 2])>,
}

impl PlacedPolygon {
    /// The footprint `shape` (a convex polygon or a cuboid) at `iso`; None for other shapes.
    pub fn new(shape: &SharedShape, iso: &Isometry2<f64>) -> Option<PlacedPolygon> {
        let local: Vec<[f64; 2]> = if let Some(p) = shape.as_convex_polygon() {
            p.points().iter().map(|q| [q.x, q.y]).collect()
        } else if let Some(c) = shape.as_cuboid() {
            let (hx, hy) = (c.half_extents.x, c.half_extents.y);
            vec![[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]
        } else {
            return None;
        };
        let vertices: Vec<[f64; 2]> = local
            .iter()
            .map(|v| {
                let w = iso * nalgebra::Point2::new(v[0], v[1]);
                [w.x, w.y]
            })
            .collect();
        let extent = |n: [f64; 2]| {
            vertices
                .iter()
                .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], v| {
                    let p = v[0] * n[0] + v[1] * n[1];
                    [lo.min(p), hi.max(p)]
                })
        };
        let [x0, x1] = extent([1.0, 0.0]);
        let [y0, y1] = extent([0.0, 1.0]);
        let k = vertices.len();
        let axes = (0..k)
            .map(|i| {
                let (a, b) = (vertices[i], vertices[(i + 1) % k]);
                let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                let len = ex.hypot(ey).max(f64::MIN_POSITIVE);
                let n = [ey / len, -ex / len]; // either orientation: both sides are tested
                (n, extent(n))
            })
            .collect();
        Some(PlacedPolygon {
            aabb: [x0, y0, x1, y1],
            axes,
        })
    }

    /// A lower bound of the distance to the box [x0, y0, x1, y1] (0 when they meet).
    pub fn box_gap(&self, b: &[f64; 4]) -> f64 {
        let p = &self.aabb;
        let mut gap = (b[0] - p[2])
            .max(p[0] - b[2])
            .max(b[1] - p[3])
            .max(p[1] - b[3]);
        let (cx, cy) = (0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]));
        let (hx, hy) = (0.5 * (b[2] - b[0]), 0.5 * (b[3] - b[1]));
        for (n, [lo, hi]) in &self.axes {
            let c = cx * n[0] + cy * n[1];
            let r = hx * n[0].abs() + hy * n[1].abs();
            gap = gap.max((c - r) - hi).max(lo - (c + r));
        }
        gap.max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point2, Vector2};
    use parry2d::shape::Cuboid;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_gap_bounds_the_distance_and_is_zero_exactly_on_contact() {
        let car = SharedShape::convex_polyline(vec![
            Point2::new(-0.9, -0.9),
            Point2::new(3.1, -0.9),
            Point2::new(3.1, 0.9),
            Point2::new(-0.9, 0.9),
        ])
        .unwrap();
        let kite = SharedShape::convex_polyline(vec![
            Point2::new(-1.0, 0.0),
            Point2::new(0.5, -0.7),
            Point2::new(2.0, 0.0),
            Point2::new(0.5, 0.4),
        ])
        .unwrap();
        let cuboid = SharedShape::cuboid(1.0, 0.4);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut apart, mut met) = (0, 0);
        for shape in [&car, &kite, &cuboid] {
            for _ in 0..20_000 {
                let iso = Isometry2::new(
                    Vector2::new(rng.random_range(-4.0..4.0), rng.random_range(-4.0..4.0)),
                    rng.random_range(-4.0..4.0),
                );
                let (w, h) = (rng.random_range(0.05..2.0), rng.random_range(0.05..2.0));
                let (x, y) = (rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
                let b = [x, y, x + w, y + h];
                let at = Isometry2::translation(x + 0.5 * w, y + 0.5 * h);
                let exact = parry2d::query::distance(
                    &iso,
                    shape.as_ref(),
                    &at,
                    &Cuboid::new(Vector2::new(0.5 * w, 0.5 * h)),
                )
                .unwrap();
                let gap = PlacedPolygon::new(shape, &iso).unwrap().box_gap(&b);
                assert!(gap <= exact + 1e-12, "gap {gap} > distance {exact}");
                if exact > 1e-9 {
                    assert!(gap > 0.0, "apart by {exact} but no separating axis");
                    apart += 1;
                } else {
                    assert!(gap <= 1e-9, "touching yet a gap of {gap}");
                    met += 1;
                }
            }
        }
        assert!(apart > 1000 && met > 1000, "{apart} apart, {met} met");
    }
}

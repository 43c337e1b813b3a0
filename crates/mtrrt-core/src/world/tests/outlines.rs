//! Non-convex polygon obstacles: distances against every edge one by one, and the
//! outline never replaced by its hull.

use super::{disk, three_footprints, to_outside};
use crate::robot::State;
use crate::world::{Shapes, World};
use nalgebra::{Isometry2, Point2};
use parry2d::query::PointQuery;
use parry2d::shape::Segment;

/// An L, a comb and a star: simple polygons that are not convex.
fn non_convex_polygons() -> [Vec<[f64; 2]>; 3] {
    let star: Vec<[f64; 2]> = (0..10)
        .map(|k| {
            let a = f64::from(k) * std::f64::consts::PI / 5.0;
            let r = if k % 2 == 0 { 3.0 } else { 1.0 };
            [14.0 + r * a.cos(), 5.0 + r * a.sin()]
        })
        .collect();
    let l = [
        [0.0, 0.0],
        [4.0, 0.0],
        [4.0, 1.0],
        [1.0, 1.0],
        [1.0, 3.0],
        [0.0, 3.0],
    ];
    let comb = [
        [0.0, 0.0],
        [5.0, 0.0],
        [5.0, 3.0],
        [4.0, 3.0],
        [4.0, 1.0],
        [3.0, 1.0],
        [3.0, 3.0],
        [2.0, 3.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 3.0],
        [0.0, 3.0],
    ];
    let shift =
        |v: &[[f64; 2]], dx: f64, dy: f64| v.iter().map(|p| [p[0] + dx, p[1] + dy]).collect();
    [shift(&l, 1.0, 1.0), shift(&comb, 1.0, 6.0), star]
}

/// Even–odd point-in-polygon by crossings of a ray to +x.
fn brute_inside(poly: &[[f64; 2]], x: f64, y: f64) -> bool {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
            inside = !inside;
        }
    }
    inside
}

#[test]
fn non_convex_distances_equal_brute_force() {
    // Point and footprint distances to non-convex polygons (given either way round)
    // against every edge one by one, 0 inside.
    let polys = non_convex_polygons();
    let edges: Vec<Segment> = polys
        .iter()
        .flat_map(|p| (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()])))
        .map(|(a, b)| Segment::new(Point2::new(a[0], a[1]), Point2::new(b[0], b[1])))
        .collect();
    let bounds = [0.0, 0.0, 20.0, 12.0];
    let mut reversed = polys.clone();
    reversed.iter_mut().for_each(|p| p.reverse());
    let robots = three_footprints();
    let id = Isometry2::identity();
    for given in [polys.to_vec(), reversed.to_vec()] {
        let shapes = Shapes {
            polygons: given,
            ..Default::default()
        };
        let w = World::new(bounds, None, &shapes).unwrap();
        let (mut inside, mut near) = (0, 0);
        for k in 0..4000u32 {
            let h = |i: u32| f64::from(k.wrapping_mul(2654435761).rotate_left(i) % 100_000);
            let (x, y) = (0.5 + h(0) / 5300.0, 0.5 + h(11) / 9500.0);
            let in_any = polys.iter().any(|p| brute_inside(p, x, y));
            let p = Point2::new(x, y);
            let to_edges = edges
                .iter()
                .map(|e| e.distance_to_point(&id, &p, true))
                .fold(f64::INFINITY, f64::min);
            let outside = (x - bounds[0])
                .min(bounds[2] - x)
                .min(y - bounds[1])
                .min(bounds[3] - y);
            let want = if in_any { 0.0 } else { to_edges.min(outside) };
            assert!((w.point_distance(x, y) - want).abs() < 1e-9, "({x}, {y})");
            inside += usize::from(in_any);
            let s = State::new(x, y, f64::from(k) * 0.37, 0.0, 0.0);
            for robot in &robots {
                let (iso, shape) = (s.isometry(), robot.shape().as_ref());
                let mut want = to_outside(robot, &s, &bounds);
                for e in &edges {
                    want = want.min(parry2d::query::distance(&iso, shape, &id, e).unwrap());
                }
                if in_any {
                    // Each footprint holds its reference point: it meets that polygon,
                    // and wholly inside one, clear of its edges, is contact too.
                    want = 0.0;
                }
                let got = w.clearance(robot, &s);
                assert!((got - want).abs() < 1e-9, "({x}, {y}): {got} vs {want}");
                near += usize::from(want > 0.0 && want < 0.5);
            }
        }
        assert!(inside > 200 && near > 500, "{inside} inside, {near} near");
    }
}

#[test]
fn non_convex_polygons_are_not_hulled() {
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

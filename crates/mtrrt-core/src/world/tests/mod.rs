//! Tests of the world: distances against brute force, fast decisions against exact
//! ones, motion checks against dense sampling, and input checks.

use super::boxes::box_distance;
use super::transform::raster_distances;
use super::*;
use crate::error::Error;
use crate::robot::{propagate, Footprint, Robot, State, BUNDLED_LIMITS};
use nalgebra::{Isometry2, Vector2};
use parry2d::shape::Cuboid;

mod outlines;

/// The distance from the footprint at `s` to the outside of `b`, by its bounding box.
fn to_outside(robot: &Robot, s: &State, b: &[f64; 4]) -> f64 {
    let a = robot.shape().compute_aabb(&s.isometry());
    (a.mins.x - b[0])
        .min(b[2] - a.maxs.x)
        .min(a.mins.y - b[1])
        .min(b[3] - a.maxs.y)
        .max(0.0)
}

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

/// Raster walls alone, then with a rectangle, a circle and a triangle on top, then the
/// shapes alone.
fn walls_and_shapes_worlds() -> [World; 3] {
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
    [
        World::new(bounds, Some(&r), &Shapes::default()).unwrap(),
        World::new(bounds, Some(&r), &shapes).unwrap(),
        World::new(bounds, None, &shapes).unwrap(),
    ]
}

/// Bounds may differ from a raster's extent by 1e-9 of a coordinate; the field
/// measures from the raster's edge, the exact query from the bounds'.
fn assert_the_bounds_edge_decides() {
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
}

/// `point_clears` equals `point_clearance(..) > c` at spread points and clearances,
/// both answers occurring often.
fn assert_point_clears_is_exact(w: &World) {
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

/// A disk, a rectangle and a triangle.
fn three_footprints() -> [Robot; 3] {
    [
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
    ]
}

/// `pose_free` equals the exact clearance's decision at spread poses, and the field's
/// upper bound rejects many of them without an exact query.
fn assert_pose_free_is_exact(w: &World, robot: &Robot) {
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
            w.contains(s.x, s.y) && w.distance_upper_bound(s.x, s.y) <= robot.inscribed_radius(),
        );
    }
    assert!(
        rejected_by_bound > 200,
        "{rejected_by_bound} rejected by the bound"
    );
}

#[test]
fn the_fast_clearance_decision_is_the_exact_one() {
    // The field's bounds decide most points, and every decision equals the exact one.
    let worlds = walls_and_shapes_worlds();
    assert_the_bounds_edge_decides();
    for w in &worlds {
        assert_point_clears_is_exact(w);
    }
    // Pose checks reject by the field's upper bound where the inscribed disk already
    // meets a wall: the same decisions as the exact clearance, for every footprint.
    let robots = three_footprints();
    for w in &worlds {
        for robot in &robots {
            assert_pose_free_is_exact(w, robot);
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
            let (iso, shape) = (s.isometry(), robot.shape().as_ref());
            let mut want = to_outside(robot, &s, &w.bounds());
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
    // A triangle 25 units ahead of the reference point never fits a 10 x 10 map.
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
    // Magnitudes like these would panic inside parry: they must be errors.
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
fn a_pose_that_is_not_a_number_is_contact_not_a_hang() {
    // A NaN heading must not loop forever in `clearance`.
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

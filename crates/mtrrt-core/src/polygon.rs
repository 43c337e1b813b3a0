//! Polygon and magnitude checks shared by footprints and obstacles: one criterion and
//! one message, which the Python package asks for too (`mtrrt._core.convex_polygon`).

use crate::error::{invalid, shown, Result};
use nalgebra::Point2;
use parry2d::bounding_volume::Aabb;
use parry2d::partitioning::{Bvh, BvhBuildStrategy};
use parry2d::shape::ConvexPolygon;

/// Largest coordinate magnitude (map units) the geometry accepts. Squares of coordinates
/// stay far inside f64's range and a unit is still resolved to ~1e-4.
pub const MAX_COORDINATE: f64 = 1e12;

/// Smallest turn (radians) at a vertex of a convex polygon. parry merges edges closer
/// than ~1.7e-4 rad to parallel, so anything flatter is degenerate for the geometry.
pub const MIN_TURN: f64 = 2e-4;

/// Smallest angle (radians) of a spike of a simple polygon, the turn's distance from
/// folding back: parry's inside test of an outline (`world::outline`) reads the side of
/// the edge's normal within ~1e-3 rad of that, which a sharper spike would get wrong.
pub const MIN_SPIKE: f64 = 1.2e-3;

/// Checks that `value` is finite with magnitude at most `MAX_COORDINATE`.
pub fn check_magnitude(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value.abs() <= MAX_COORDINATE {
        Ok(value)
    } else {
        Err(invalid(
            field,
            shown(value),
            &format!("must be a finite number of magnitude at most {MAX_COORDINATE:e} map units"),
        ))
    }
}

/// At least 3 finite vertices of bounded magnitude, as points ordered counter-clockwise
/// (by the sign of the shoelace area): what both polygon checks start from.
fn counter_clockwise(field: &str, vertices: &[[f64; 2]]) -> Result<Vec<Point2<f64>>> {
    let listed = || format!("{vertices:?}");
    if vertices.len() < 3 {
        return Err(invalid(
            field,
            listed(),
            "must have at least 3 [x, y] vertices",
        ));
    }
    if vertices
        .iter()
        .flatten()
        .any(|v| !v.is_finite() || v.abs() > MAX_COORDINATE)
    {
        return Err(invalid(
            field,
            listed(),
            &format!(
                "must have finite coordinates of magnitude at most {MAX_COORDINATE:e} map units"
            ),
        ));
    }
    let mut pts: Vec<Point2<f64>> = vertices.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let n = pts.len();
    let area2: f64 = (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum();
    if area2 < 0.0 {
        pts.reverse();
    }
    Ok(pts)
}

/// Validates a strictly convex, simple polygon (either orientation) and returns its
/// vertices counter-clockwise. Every way to fail names `field` and the vertices.
pub fn convex_ccw(field: &str, vertices: &[[f64; 2]]) -> Result<Vec<Point2<f64>>> {
    let listed = || format!("{vertices:?}");
    let pts = counter_clockwise(field, vertices)?;
    let n = pts.len();
    let mut total = 0.0;
    for i in 0..n {
        let (a, b, c) = (pts[i], pts[(i + 1) % n], pts[(i + 2) % n]);
        let (e1, e2) = (b - a, c - b);
        if e1.norm() == 0.0 || e2.norm() == 0.0 {
            return Err(invalid(
                field,
                listed(),
                "must not repeat a vertex (a polygon with distinct vertices)",
            ));
        }
        let turn = e1.perp(&e2).atan2(e1.dot(&e2));
        if turn < 0.0 && turn.abs() >= MIN_TURN {
            return Err(invalid(
                field,
                listed(),
                "is not convex (split a non-convex obstacle into convex polygons)",
            ));
        }
        if turn < MIN_TURN {
            return Err(invalid(
                field,
                listed(),
                &format!(
                    "is degenerate: the turn at a vertex is {turn:.3e} rad, less than {MIN_TURN:e} \
                     (collinear, nearly collinear or repeated vertices)"
                ),
            ));
        }
        total += turn;
    }
    if (total - std::f64::consts::TAU).abs() > 1e-6 {
        return Err(invalid(
            field,
            listed(),
            "is not a simple convex polygon (self-intersecting: its boundary winds more than once)",
        ));
    }
    // The criterion above is at least as strict as parry's; check that parry agrees.
    match ConvexPolygon::from_convex_polyline(pts.clone()) {
        Some(p) if p.points().len() == n => Ok(pts),
        _ => Err(invalid(
            field,
            listed(),
            "is degenerate (collinear, nearly collinear or repeated vertices)",
        )),
    }
}

/// Validates a simple polygon (convex or not; either orientation): distinct vertices, every
/// turn at least `MIN_TURN` from straight and `MIN_SPIKE` from folding back, no two edges
/// meeting except neighbours at their shared vertex. Returns the vertices counter-clockwise.
pub fn simple_ccw(field: &str, vertices: &[[f64; 2]]) -> Result<Vec<Point2<f64>>> {
    let listed = || format!("{vertices:?}");
    let pts = counter_clockwise(field, vertices)?;
    let n = pts.len();
    for i in 0..n {
        let (a, b, c) = (pts[i], pts[(i + 1) % n], pts[(i + 2) % n]);
        let (e1, e2) = (b - a, c - b);
        if e1.norm() == 0.0 || e2.norm() == 0.0 {
            return Err(invalid(field, listed(), "must not repeat a vertex"));
        }
        let turn = e1.perp(&e2).atan2(e1.dot(&e2)).abs();
        let spike = std::f64::consts::PI - turn;
        if turn < MIN_TURN || spike < MIN_SPIKE {
            let (angle, what, least) = if turn < MIN_TURN {
                (turn, "the turn at a vertex", MIN_TURN)
            } else {
                (spike, "a spike's angle", MIN_SPIKE)
            };
            return Err(invalid(
                field,
                listed(),
                &format!(
                    "is degenerate: {what} is {angle:.3e} rad, less than {least:e} (collinear or repeated vertices, or a spike)"
                ),
            ));
        }
    }
    if edges_meet(&pts) {
        return Err(invalid(
            field,
            listed(),
            "is not a simple polygon (self-intersecting: two edges cross or touch)",
        ));
    }
    Ok(pts)
}

/// True when two edges of the closed polygon `pts` that are not neighbours share a
/// point: each edge is tested against the edges whose boxes meet its own (a BVH).
fn edges_meet(pts: &[Point2<f64>]) -> bool {
    let n = pts.len();
    let end = |i: usize| (pts[i], pts[(i + 1) % n]);
    let boxes: Vec<Aabb> = (0..n)
        .map(|i| {
            let (a, b) = end(i);
            Aabb::new(a.inf(&b), a.sup(&b))
        })
        .collect();
    let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
    (0..n).any(|i| {
        let (a, b) = end(i);
        bvh.intersect_aabb(&boxes[i]).any(|j| {
            let j = j as usize;
            let (lo, hi) = (i.min(j), i.max(j));
            let adjacent = lo == hi || hi == lo + 1 || (lo == 0 && hi == n - 1);
            let (c, d) = end(j);
            j > i && !adjacent && segments_meet(a, b, c, d)
        })
    })
}

fn orient(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> f64 {
    (b - a).perp(&(c - a))
}

/// Closed segments ab and cd share a point.
fn segments_meet(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, d: Point2<f64>) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    let on = |p: Point2<f64>, q: Point2<f64>, r: Point2<f64>| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

/// Most vertices of one convex piece: a query against a convex shape costs its vertex
/// count, so a polygon of thousands is split into pieces a BVH can pass over.
const PIECE_VERTICES: usize = 16;

/// A convex counter-clockwise polygon as convex pieces of at most `PIECE_VERTICES`
/// vertices whose union is the polygon: each piece a run of consecutive vertices, with
/// the triangles between the runs' ends filling the middle. Pieces stay local to their
/// stretch of boundary.
pub fn convex_pieces(pts: &[Point2<f64>]) -> Vec<Vec<Point2<f64>>> {
    let n = pts.len();
    if n <= PIECE_VERTICES {
        return vec![pts.to_vec()];
    }
    // Three runs around the polygon and the triangle of their ends, then each run
    // halved (with the triangle of its ends and middle) until it is small.
    let (a, b) = (n / 3, 2 * n / 3);
    let mut out = vec![vec![pts[0], pts[a], pts[b]]];
    for (from, to) in [(0, a), (a, b), (b, n)] {
        split_run(pts, from, to, &mut out);
    }
    out
}

/// Pieces of the convex polygon pts[from..=to] (indices mod n), closed by the chord
/// from `to` back to `from`.
fn split_run(pts: &[Point2<f64>], from: usize, to: usize, out: &mut Vec<Vec<Point2<f64>>>) {
    let at = |k: usize| pts[k % pts.len()];
    if to - from < PIECE_VERTICES {
        out.push((from..=to).map(at).collect());
        return;
    }
    let mid = (from + to) / 2;
    out.push(vec![at(from), at(mid), at(to)]);
    split_run(pts, from, mid, out);
    split_run(pts, mid, to, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(p: &[Point2<f64>]) -> f64 {
        (0..p.len())
            .map(|k| p[k].coords.perp(&p[(k + 1) % p.len()].coords))
            .sum::<f64>()
            / 2.0
    }

    #[test]
    fn a_large_convex_polygon_splits_into_small_convex_pieces_that_cover_it() {
        for n in [17, 100, 2000, 20_001] {
            let ring: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / n as f64;
                    [50.0 + 30.0 * a.cos(), 50.0 + 30.0 * a.sin()]
                })
                .collect();
            let pts = convex_ccw("p", &ring).unwrap();
            let pieces = convex_pieces(&pts);
            let total: f64 = pieces.iter().map(|p| area(p)).sum();
            assert!((total - area(&pts)).abs() < 1e-9 * area(&pts), "n = {n}");
            for p in &pieces {
                assert!((3..=PIECE_VERTICES).contains(&p.len()), "{}", p.len());
                assert!(area(p) > 0.0);
                let coords: Vec<[f64; 2]> = p.iter().map(|q| [q.x, q.y]).collect();
                assert!(convex_ccw("piece", &coords).is_ok() || p.len() == 3);
            }
        }
    }

    #[test]
    fn accepts_convex_either_orientation() {
        let ccw = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]];
        let mut cw = ccw;
        cw.reverse();
        assert_eq!(
            convex_ccw("p", &ccw).unwrap(),
            convex_ccw("p", &cw).unwrap()
        );
    }

    #[test]
    fn rejects_what_parry_cannot_represent() {
        // Both must be rejected here, where Python's polygon check comes too.
        for v in [
            vec![[0.0, 0.0], [5.96e-8, 1.0], [0.0, 0.5]],
            vec![[0.0, 0.0], [1e-5, 2.0], [0.0, 1.0]],
        ] {
            let e = convex_ccw("shapes[0]", &v).unwrap_err().to_string();
            assert!(e.contains("shapes[0]") && e.contains("degenerate"), "{e}");
        }
    }

    #[test]
    fn names_what_is_wrong() {
        let e = convex_ccw("f", &[[0.0, 0.0], [1e308, 0.0], [0.0, 1e308]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("magnitude at most"), "{e}");
        let e = convex_ccw("f", &[[0.0, 0.0], [2.0, 0.0], [1.0, 0.2], [1.0, 2.0]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("not convex"), "{e}");
        let pentagram: Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let a = k as f64 * 4.0 * std::f64::consts::PI / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        let e = convex_ccw("f", &pentagram).unwrap_err().to_string();
        assert!(e.contains("winds"), "{e}");
        let e = convex_ccw("f", &[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("repeat"), "{e}");
    }

    #[test]
    fn the_bvh_finds_the_meeting_edges_all_pairs_find() {
        // Star-shaped 7-gons of random radii on whole numbers (often simple), every
        // other one with two vertices swapped (often not).
        let (mut meet, mut clear) = (0, 0);
        for k in 0..3000u32 {
            let h = |i: u32| f64::from(k.wrapping_mul(2654435761).rotate_left(3 * i) % 6);
            let mut pts: Vec<Point2<f64>> = (0..7)
                .map(|i| {
                    let a = f64::from(i) * std::f64::consts::TAU / 7.0;
                    let r = 2.0 + h(i);
                    Point2::new((r * a.cos()).round(), (r * a.sin()).round())
                })
                .collect();
            if k % 2 == 1 {
                pts.swap(1, 4);
            }
            let n = pts.len();
            let brute = (0..n).any(|i| {
                (i + 1..n).any(|j| {
                    let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                    !adjacent && segments_meet(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])
                })
            });
            assert_eq!(edges_meet(&pts), brute, "{pts:?}");
            if brute {
                meet += 1;
            } else {
                clear += 1;
            }
        }
        assert!(meet > 100 && clear > 100, "{meet} meet, {clear} clear");
    }

    #[test]
    fn a_spike_too_sharp_for_the_inside_test_is_rejected() {
        // A square with a 100-long spike 0.05 wide: 5e-4 rad at its tip, within parry's
        // 1e-3 rad of folding back, above MIN_TURN.
        let spiked = [
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 4.0],
            [2.025, 4.0],
            [2.0, 104.0],
            [1.975, 4.0],
            [0.0, 4.0],
        ];
        let e = simple_ccw("polygons[2]", &spiked).unwrap_err().to_string();
        assert!(
            e.contains("polygons[2]") && e.contains("a spike's angle is 5.000e-4"),
            "{e}"
        );
        let blunt = [
            spiked[0],
            spiked[1],
            spiked[2],
            [2.5, 4.0],
            [2.0, 104.0],
            [1.5, 4.0],
            spiked[6],
        ];
        assert!(simple_ccw("p", &blunt).is_ok());
    }

    #[test]
    fn self_intersecting_polygons_are_rejected() {
        let bowtie = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
        let e = simple_ccw("shapes[3]", &bowtie).unwrap_err().to_string();
        assert!(
            e.contains("shapes[3]") && e.contains("self-intersecting"),
            "{e}"
        );
        let touching = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 0.0], [0.0, 4.0]];
        let e = simple_ccw("p", &touching).unwrap_err().to_string();
        assert!(e.contains("self-intersecting"), "{e}");
    }
}

//! Polygon and magnitude checks shared by footprints and obstacles: one criterion and
//! one message, which the Python package asks for too (`mtrrt._core.convex_polygon`).

use crate::error::{invalid, shown, Result};
use nalgebra::Point2;
use parry2d::shape::ConvexPolygon;

/// Largest coordinate magnitude (map units) the geometry accepts. Squares of coordinates
/// stay far inside f64's range and a unit is still resolved to ~1e-4.
pub const MAX_COORDINATE: f64 = 1e12;

/// Smallest turn (radians) at a vertex of a convex polygon. parry merges edges closer
/// than ~1.7e-4 rad to parallel, so anything flatter is degenerate for the geometry.
pub const MIN_TURN: f64 = 2e-4;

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

/// Validates a strictly convex, simple polygon (either orientation) and returns its
/// vertices counter-clockwise. Every way to fail names `field` and the vertices.
pub fn convex_ccw(field: &str, vertices: &[[f64; 2]]) -> Result<Vec<Point2<f64>>> {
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

#[cfg(test)]
mod tests {
    use super::*;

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
        // Both were accepted by the Python check and rejected by the core (issue 10, defect 6).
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
}

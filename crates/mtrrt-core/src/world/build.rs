//! Building a world: input checks, the raster's pixels merged into boxes, the vector
//! shapes, and the acceleration structures over them.

use super::boxes::{BoxIndex, BUCKET_CELLS};
use super::field::build_field;
use super::outline::Outlines;
use super::{poll, Raster, Shapes, World, MAX_CELLS, MAX_SIDE, MIN_EXTENT};
use crate::error::{check_positive, invalid, Result};
use crate::polygon::MAX_COORDINATE;
use crate::polygon::{check_magnitude, convex_ccw, convex_pieces, simple_ccw};
use nalgebra::{Isometry2, Point2};
use parry2d::shape::{Compound, SharedShape};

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
        let (w, h) = check_bounds(&bounds)?;
        let mut spacing = w.max(h) / 512.0;
        let mut boxes: Vec<[f64; 4]> = Vec::new();
        if let Some(r) = raster {
            check_raster(&bounds, r)?;
            spacing = r.resolution;
            boxes = merge_occupied_cells_cancellable(r, cancel)?;
        }
        let raster_boxes = boxes.len();
        push_rectangles(&shapes.rectangles, &mut boxes)?;
        let mut parts = circle_parts(&shapes.circles)?;
        let outlines = Outlines::new(push_polygons(&shapes.polygons, &mut parts, cancel)?);
        let obstacle_count = boxes.len() + parts.len() + outlines.len();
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
            (others.as_ref(), &outlines),
            cancel,
        )?;
        Ok(World {
            bounds,
            boxes: index,
            others,
            outlines,
            field,
            obstacle_count,
        })
    }
}

/// Checks that `bounds` are finite, ordered and wide enough; returns their width and height.
fn check_bounds(bounds: &[f64; 4]) -> Result<(f64, f64)> {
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
    Ok((w, h))
}

/// Checks the vector rectangles and appends them to `boxes`.
fn push_rectangles(rectangles: &[[f64; 4]], boxes: &mut Vec<[f64; 4]>) -> Result<()> {
    for (k, rect) in rectangles.iter().enumerate() {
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
    Ok(())
}

/// Checks the circles and returns them as parts of the compound shape.
fn circle_parts(circles: &[[f64; 3]]) -> Result<Vec<(Isometry2<f64>, SharedShape)>> {
    let mut parts: Vec<(Isometry2<f64>, SharedShape)> = Vec::new();
    for (k, c) in circles.iter().enumerate() {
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
    Ok(parts)
}

/// Checks the polygons: a convex one goes into `parts` (in pieces, when large); returns
/// every other simple one, counter-clockwise; anything else is an error naming what is wrong.
fn push_polygons(
    polygons: &[Vec<[f64; 2]>],
    parts: &mut Vec<(Isometry2<f64>, SharedShape)>,
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Vec<Vec<Point2<f64>>>> {
    let mut outlines = Vec::new();
    for (k, poly) in polygons.iter().enumerate() {
        poll(cancel)?;
        let field = format!("polygons[{k}]");
        if let Ok(pts) = convex_ccw(&field, poly) {
            let pieces: Option<Vec<SharedShape>> = convex_pieces(&pts)
                .into_iter()
                .map(SharedShape::convex_polyline)
                .collect();
            if let Some(pieces) = pieces {
                parts.extend(pieces.into_iter().map(|s| (Isometry2::identity(), s)));
                continue;
            }
        }
        outlines.push(simple_ccw(&field, poly)?);
    }
    Ok(outlines)
}

/// Checks a raster's resolution and origin.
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

/// Checks a raster's grid and size, and that its extent is `bounds`.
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

/// Merges occupied pixels into few axis-aligned rectangles (world coordinates):
/// runs along each row, stacked with identical runs of the rows below.
pub fn merge_occupied_cells(r: &Raster) -> Vec<[f64; 4]> {
    merge_occupied_cells_cancellable(r, &mut || false).unwrap_or_default()
}

/// `merge_occupied_cells` with a cancel hook, polled every 256 rows.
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

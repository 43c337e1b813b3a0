//! The exact Euclidean distance transform of a raster (Felzenszwalb–Huttenlocher), the
//! clearance field's values on a raster.

use super::{f32_down, poll, Raster};
use crate::error::Result;

/// Columns the distance transform scans on either side of a cell before it takes the
/// lower envelope of the whole row.
const LOCAL_SCAN: usize = 12;

/// Exact Euclidean distance from every cell centre of `r` to the nearest occupied pixel
/// square or the map's outside, in map units (rounded down), field order (row 0 at the
/// bottom). Felzenszwalb–Huttenlocher in half-pixel units: the nearest point of a closed
/// pixel square to a cell centre lies on the half-pixel lattice, so the distance to the
/// squares is the lattice distance to their lattice points, separable into a vertical
/// pass (per column, nearest occupied row) and a horizontal lower envelope of parabolas.
pub(super) fn raster_distances(r: &Raster, cancel: &mut dyn FnMut() -> bool) -> Result<Vec<f32>> {
    let (rows, cols) = (r.rows, r.cols);
    let mut values = vec![0f32; rows * cols];
    // Pass 1, top to bottom: rows to the nearest occupied cell at or above, stored in place.
    runs_from_above(r, &mut values, cancel)?;
    // Pass 2, bottom to top: the nearer of above and below, then the horizontal envelope.
    // Only the edge lines X = 2c (shared by columns c - 1 and c) need parabolas: a square's
    // centre line is nearest only to its own column's centre, which takes vd[c] directly.
    let mut run = vec![f32::INFINITY; cols];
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
        let j = rows - 1 - row;
        let out = &mut values[j * cols..][..cols];
        let line = &r.cells[row * cols..][..cols];
        vertical_distances(line, &mut run, out, &mut vd);
        edge_line_distances(&vd, &mut f);
        if local_scan(&vd, &f, &mut d2row) {
            lower_envelope(&f, &vd, &mut v, &mut z, &mut d2row);
        }
        store_row(r, j, &d2row, out);
    }
    Ok(values)
}

/// Pass 1 of the transform, top to bottom: for each cell, the rows to the nearest
/// occupied cell at or above it in its column (infinity: none), into `values` at the
/// cell's field row.
fn runs_from_above(r: &Raster, values: &mut [f32], cancel: &mut dyn FnMut() -> bool) -> Result<()> {
    let (rows, cols) = (r.rows, r.cols);
    let occ = |row: usize, c: usize| r.cells[row * cols + c];
    let field_row = |row: usize| rows - 1 - row;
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
    Ok(())
}

/// One row of pass 2: advances `run` (rows to the nearest occupied cell at or below) by
/// the raster `line`, and sets `vd[c]` to the vertical distance, in half-pixels, from the
/// cell centre to the nearest occupied square of its column, above (`out`, pass 1) or below.
fn vertical_distances(line: &[bool], run: &mut [f32], out: &[f32], vd: &mut [f64]) {
    for c in 0..line.len() {
        run[c] = if line[c] { 0.0 } else { run[c] + 1.0 };
        let n = f64::from(run[c].min(out[c]));
        vd[c] = if n == 0.0 { 0.0 } else { 2.0 * n - 1.0 };
    }
}

/// `f[e]`: the squared vertical distance at edge line X = 2e, the nearer of the two
/// columns it borders (the border lines only one).
fn edge_line_distances(vd: &[f64], f: &mut [f64]) {
    let cols = vd.len();
    f[0] = vd[0] * vd[0];
    for e in 1..cols {
        let d = vd[e - 1].min(vd[e]);
        f[e] = d * d;
    }
    f[cols] = vd[cols - 1] * vd[cols - 1];
}

/// The squared distance of each cell centre of the row to the nearest square, by a scan
/// of the nearby edge lines, into `d2row`; NaN marks the cells the scan left open for the
/// lower envelope, and the result says whether there are any.
fn local_scan(vd: &[f64], f: &[f64], d2row: &mut [f64]) -> bool {
    let cols = vd.len();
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
    open
}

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

/// Field row `j`'s values: the distance to the nearest square (from `d2row`, squared
/// half-pixels) or to the raster's outside, whichever is nearer, in map units rounded down.
fn store_row(r: &Raster, j: usize, d2row: &[f64], out: &mut [f32]) {
    let (rows, cols) = (r.rows, r.cols);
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

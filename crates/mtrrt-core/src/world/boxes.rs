//! Axis-aligned boxes (a raster's merged pixels, vector rectangles) in a uniform grid
//! of buckets, and the point-box and box-box distances.

/// Distance from (x, y) to the box `r` (0 inside or on it).
#[inline]
pub(super) fn box_distance(r: &[f64; 4], x: f64, y: f64) -> f64 {
    let dx = (r[0] - x).max(x - r[2]).max(0.0);
    let dy = (r[1] - y).max(y - r[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// Distance between two axis-aligned boxes (0 when they overlap or touch).
#[inline]
pub(super) fn box_box_distance(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let dx = (b[0] - a[2]).max(a[0] - b[2]).max(0.0);
    let dy = (b[1] - a[3]).max(a[1] - b[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// Bucket side of the box index, in field cells.
pub(super) const BUCKET_CELLS: f64 = 8.0;
/// Up to this many boxes, a point's distance is a scan of them all.
const BRUTE_FORCE_BOXES: usize = 48;

/// Axis-aligned boxes in a uniform grid of buckets; a box is listed in every bucket it overlaps.
#[derive(Debug, Clone)]
pub(super) struct BoxIndex {
    x0: f64,
    y0: f64,
    size: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    ids: Vec<u32>,
    pub(super) boxes: Vec<[f64; 4]>,
}

impl BoxIndex {
    /// Buckets of side about `size` (at most 2^14 a side) over `bounds`, each listing
    /// the boxes that overlap it.
    pub(super) fn new(bounds: [f64; 4], size: f64, boxes: Vec<[f64; 4]>) -> BoxIndex {
        let nx = (((bounds[2] - bounds[0]) / size).ceil() as usize).clamp(1, 1 << 14);
        let ny = (((bounds[3] - bounds[1]) / size).ceil() as usize).clamp(1, 1 << 14);
        let size = ((bounds[2] - bounds[0]) / nx as f64).max((bounds[3] - bounds[1]) / ny as f64);
        let mut ix = BoxIndex {
            x0: bounds[0],
            y0: bounds[1],
            size,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            ids: Vec::new(),
            boxes,
        };
        // Counting sort into buckets: count, prefix sums, fill.
        for b in &ix.boxes {
            let (i0, i1, j0, j1) = ix.span(b[0], b[1], b[2], b[3]);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    ix.start[j * nx + i + 1] += 1;
                }
            }
        }
        for k in 0..nx * ny {
            ix.start[k + 1] += ix.start[k];
        }
        let mut fill: Vec<u32> = ix.start[..nx * ny].to_vec();
        ix.ids = vec![0; ix.start[nx * ny] as usize];
        for (id, b) in ix.boxes.iter().enumerate() {
            let (i0, i1, j0, j1) = ix.span(b[0], b[1], b[2], b[3]);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let k = j * nx + i;
                    ix.ids[fill[k] as usize] = id as u32;
                    fill[k] += 1;
                }
            }
        }
        ix
    }

    #[inline]
    fn bucket_x(&self, x: f64) -> usize {
        (((x - self.x0) / self.size).max(0.0) as usize).min(self.nx - 1)
    }

    #[inline]
    fn bucket_y(&self, y: f64) -> usize {
        (((y - self.y0) / self.size).max(0.0) as usize).min(self.ny - 1)
    }

    /// Buckets (i0..=i1, j0..=j1) overlapping the box, clamped to the grid.
    #[inline]
    fn span(&self, xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> (usize, usize, usize, usize) {
        (
            self.bucket_x(xmin),
            self.bucket_x(xmax),
            self.bucket_y(ymin),
            self.bucket_y(ymax),
        )
    }

    #[inline]
    fn bucket(&self, i: usize, j: usize) -> &[u32] {
        let k = j * self.nx + i;
        &self.ids[self.start[k] as usize..self.start[k + 1] as usize]
    }

    /// min(cap, distance from (x, y) to the nearest box), searching rings of buckets
    /// outwards until no nearer box can remain.
    pub(super) fn point_distance(&self, x: f64, y: f64, cap: f64) -> f64 {
        let mut best = cap;
        if self.boxes.len() <= BRUTE_FORCE_BOXES {
            // A few boxes: a scan of all beats visiting rings of mostly empty buckets.
            for b in &self.boxes {
                best = best.min(box_distance(b, x, y));
            }
            return best;
        }
        let (bi, bj) = (self.bucket_x(x) as isize, self.bucket_y(y) as isize);
        let rings = self.nx.max(self.ny) as isize;
        for k in 0..=rings {
            // Every point of ring k is at least (k - 1) buckets away.
            if k > 0 && (k - 1) as f64 * self.size >= best {
                break;
            }
            let (j0, j1) = ((bj - k).max(0), (bj + k).min(self.ny as isize - 1));
            for j in j0..=j1 {
                let edge_row = j == bj - k || j == bj + k;
                let step = if edge_row { 1 } else { (2 * k).max(1) };
                let mut i = bi - k;
                while i <= bi + k {
                    if i >= 0 && i < self.nx as isize {
                        for &id in self.bucket(i as usize, j as usize) {
                            best = best.min(box_distance(&self.boxes[id as usize], x, y));
                        }
                    }
                    i += step;
                }
            }
        }
        best
    }

    /// Ids of the boxes in the buckets overlapping `[lo, hi]`, each once.
    pub(super) fn ids_near(&self, lo: [f64; 2], hi: [f64; 2], out: &mut Vec<u32>) {
        out.clear();
        let (i0, i1, j0, j1) = self.span(lo[0], lo[1], hi[0], hi[1]);
        for j in j0..=j1 {
            for i in i0..=i1 {
                out.extend_from_slice(self.bucket(i, j));
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

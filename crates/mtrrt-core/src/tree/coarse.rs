/// Which cells of a coarse grid over the map hold a point: "no point within r of p" in
/// nine lookups. A k-d tree's nearest query far from all its points is slow (its cells
/// reach into the empty space, and it visits every one nearer than the nearest point),
/// and most samples of a search are far from its tree. Points are only ever added.
#[derive(Debug, Clone)]
pub struct CoarseGrid {
    x0: f64,
    y0: f64,
    cell: f64,
    cols: usize,
    rows: usize,
    marked: Vec<bool>,
}

impl CoarseGrid {
    /// Cells can grow past this many only by growing in size.
    const MAX_CELLS: f64 = (1u64 << 22) as f64;

    /// A grid over `bounds` whose cells are at least `r` wide.
    pub fn new(bounds: [f64; 4], r: f64) -> Self {
        let (w, h) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let cell = r
            .max((w * h / Self::MAX_CELLS).sqrt())
            .max(f64::MIN_POSITIVE);
        let cols = ((w / cell).ceil() as usize).max(1);
        let rows = ((h / cell).ceil() as usize).max(1);
        CoarseGrid {
            x0: bounds[0],
            y0: bounds[1],
            cell,
            cols,
            rows,
            marked: vec![false; cols * rows],
        }
    }

    /// The cell of `p`, clamped to the grid (clamping never separates neighbours).
    fn cell_of(&self, p: [f64; 2]) -> (usize, usize) {
        let i = ((p[0] - self.x0) / self.cell).max(0.0) as usize;
        let j = ((p[1] - self.y0) / self.cell).max(0.0) as usize;
        (i.min(self.cols - 1), j.min(self.rows - 1))
    }

    pub fn mark(&mut self, p: [f64; 2]) {
        let (i, j) = self.cell_of(p);
        self.marked[j * self.cols + i] = true;
    }

    /// False only when no marked point lies within `r` of `p` (r as given to `new`).
    pub fn any_near(&self, p: [f64; 2]) -> bool {
        let (i, j) = self.cell_of(p);
        let (i0, i1) = (i.saturating_sub(1), (i + 1).min(self.cols - 1));
        for jj in j.saturating_sub(1)..=(j + 1).min(self.rows - 1) {
            let row = jj * self.cols;
            if self.marked[row + i0..=row + i1].contains(&true) {
                return true;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coarse_grid_never_misses_a_point_within_its_radius() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (bounds, r) = ([-3.0, 2.0, 97.0, 52.0], 4.5);
        let mut grid = CoarseGrid::new(bounds, r);
        // Points also outside the bounds: clamping must not hide them.
        let points: Vec<[f64; 2]> = (0..40)
            .map(|_| [rng.random_range(-10.0..105.0), rng.random_range(-5.0..60.0)])
            .collect();
        points.iter().for_each(|&p| grid.mark(p));
        let (mut near, mut ruled_out) = (0, 0);
        for _ in 0..20_000 {
            let q = [rng.random_range(-8.0..103.0), rng.random_range(-3.0..58.0)];
            let within = points.iter().any(|p| (p[0] - q[0]).hypot(p[1] - q[1]) <= r);
            assert!(
                grid.any_near(q) || !within,
                "missed a point within {r} of {q:?}"
            );
            near += usize::from(within);
            ruled_out += usize::from(!grid.any_near(q));
        }
        // Both cases occur, and the grid rules out most queries with nothing near.
        assert!(
            near > 500 && ruled_out > 5_000,
            "{near} near, {ruled_out} ruled out"
        );
    }
}

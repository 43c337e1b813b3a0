//! The route through free space that the smoother pursues first: weighted A* on a grid
//! of cells around the path, which may go round obstacles the other way than the tree.

use crate::robot::State;
use crate::validity::Validity;
use std::collections::BinaryHeap;
use std::f64::consts::SQRT_2;
use std::time::Instant;

/// The bounding box of `path` and `also`, grown by a quarter of its larger side and at
/// least `pad`: the region a route may take another way round in (a grid over the whole
/// map would cost a fast plan's whole budget to set up).
pub(super) fn around(path: &[State], also: [f64; 2], pad: f64) -> [f64; 4] {
    let mut r = [also[0], also[1], also[0], also[1]];
    for s in path {
        r = [r[0].min(s.x), r[1].min(s.y), r[2].max(s.x), r[3].max(s.y)];
    }
    let grow = (0.25 * (r[2] - r[0]).max(r[3] - r[1])).max(pad);
    [r[0] - grow, r[1] - grow, r[2] + grow, r[3] + grow]
}

/// Cells the free-space grid of `shortest_route` may have, about (it coarsens beyond).
const ROUTE_CELLS: f64 = 4096.0;

/// Weighted A*: the route found is at most this factor longer than the grid's shortest,
/// and far fewer cells are expanded where the way is not straight.
const ROUTE_GREED: f64 = 1.5;

/// The eight neighbours of a cell, as (column, row) offsets: straight ones first.
const NEIGHBOURS: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

/// An open A* node: its estimate f = cost so far + straight distance left.
#[derive(PartialEq)]
struct Open(f64, u32);
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    // Reversed: BinaryHeap pops the largest, A* wants the smallest estimate.
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// A short route from `a` to `b` through free space within `region` [x0, y0, x1, y1]:
/// weighted A* (within `ROUTE_GREED` of the shortest) over a grid of cells `cell` wide
/// (coarser in a large region) whose centres keep `margin` from the walls, eight
/// neighbours, no corner cutting; the cells of `a` and `b` count as free, and links that
/// could cross a wall corner are checked. Unlike the taut path, it need not go round
/// obstacles the way the tree branch did. None when there is no such route (or it is
/// blocked) or `deadline` passes.
pub(super) fn shortest_route<V: Validity>(
    valid: &V,
    region: [f64; 4],
    [a, b]: [[f64; 2]; 2],
    cell: f64,
    margin: f64,
    deadline: Instant,
) -> Option<Vec<[f64; 2]>> {
    let mut grid = Grid::new(valid, region, cell, margin);
    let (start, end) = (grid.index(a), grid.index(b));
    grid.state[start] = 1;
    grid.state[end] = 1;
    let came = grid.search(start, end, deadline)?;
    let route = grid.trace(&came, [a, b], start, end);
    (!grid.crosses_a_corner(&route)).then_some(route)
}

/// The grid `shortest_route` searches: cells `cell` wide from `origin`, `cols` by `rows`.
struct Grid<'a, V> {
    valid: &'a V,
    origin: [f64; 2],
    cell: f64,
    cols: usize,
    rows: usize,
    margin: f64,
    /// 0 = not looked at, 1 = free, 2 = blocked: a lookup only for cells A* reaches.
    state: Vec<u8>,
}

impl<'a, V: Validity> Grid<'a, V> {
    /// Over `region` [x0, y0, x1, y1], in cells at least `cell` wide and at most about
    /// `ROUTE_CELLS` of them, none looked at yet.
    fn new(valid: &'a V, region: [f64; 4], cell: f64, margin: f64) -> Self {
        let [x0, y0, x1, y1] = region;
        let cell = cell.max(((x1 - x0) * (y1 - y0) / ROUTE_CELLS).sqrt());
        let cols = ((x1 - x0) / cell).ceil().max(1.0) as usize;
        let rows = ((y1 - y0) / cell).ceil().max(1.0) as usize;
        Grid {
            valid,
            origin: [x0, y0],
            cell,
            cols,
            rows,
            margin,
            state: vec![0u8; cols * rows],
        }
    }

    /// The cell of `p`, or the nearest cell on the edge when `p` is outside.
    fn index(&self, p: [f64; 2]) -> usize {
        let [x0, y0] = self.origin;
        let i = (((p[0] - x0) / self.cell).max(0.0) as usize).min(self.cols - 1);
        let j = (((p[1] - y0) / self.cell).max(0.0) as usize).min(self.rows - 1);
        j * self.cols + i
    }

    fn centre(&self, c: usize) -> [f64; 2] {
        let [x0, y0] = self.origin;
        [
            x0 + ((c % self.cols) as f64 + 0.5) * self.cell,
            y0 + ((c / self.cols) as f64 + 0.5) * self.cell,
        ]
    }

    /// Cell `c`'s centre keeps the margin from the walls (looked up once).
    fn free(&mut self, c: usize) -> bool {
        if self.state[c] == 0 {
            self.state[c] = if self.valid.clearance_bound(self.centre(c)) >= self.margin {
                1
            } else {
                2
            };
        }
        self.state[c] == 1
    }

    /// The octile distance from cell `c` to cell `end`: exact on an empty grid, so that
    /// A* runs straight across open space instead of flooding it.
    fn left(&self, c: usize, end: usize) -> f64 {
        let (bi, bj) = (end % self.cols, end / self.cols);
        let (di, dj) = (
            (c % self.cols).abs_diff(bi) as f64,
            (c / self.cols).abs_diff(bj) as f64,
        );
        self.cell * (di.max(dj) + (SQRT_2 - 1.0) * di.min(dj))
    }

    /// The neighbour `(di, dj)` of cell `c` and the length of the link to it, when it is
    /// on the grid and free and, diagonally, both cells beside the link are free too.
    fn link(&mut self, c: usize, (di, dj): (isize, isize)) -> Option<(usize, f64)> {
        let cols = self.cols;
        let (i, j) = ((c % cols) as isize, (c / cols) as isize);
        let (ni, nj) = (i + di, j + dj);
        if ni < 0 || nj < 0 || ni >= cols as isize || nj >= self.rows as isize {
            return None;
        }
        let n = nj as usize * cols + ni as usize;
        let diagonal = di != 0 && dj != 0;
        if !self.free(n)
            || (diagonal
                && !(self.free(j as usize * cols + ni as usize)
                    && self.free(nj as usize * cols + i as usize)))
        {
            return None;
        }
        Some((
            n,
            if diagonal {
                self.cell * SQRT_2
            } else {
                self.cell
            },
        ))
    }

    /// Weighted A* from cell `start` to cell `end`: each cell's predecessor on the way
    /// found (`u32::MAX` for none). None when `end` is out of reach or `deadline` passes.
    fn search(&mut self, start: usize, end: usize, deadline: Instant) -> Option<Vec<u32>> {
        let mut cost = vec![f64::INFINITY; self.state.len()];
        let mut came = vec![u32::MAX; self.state.len()];
        let mut open = BinaryHeap::new();
        cost[start] = 0.0;
        open.push(Open(ROUTE_GREED * self.left(start, end), start as u32));
        let mut popped = 0u32;
        while let Some(Open(f, c)) = open.pop() {
            let c = c as usize;
            if c == end {
                return Some(came);
            }
            if f > cost[c] + ROUTE_GREED * self.left(c, end) + 1e-9 {
                continue; // a stale entry
            }
            popped += 1;
            if popped.is_multiple_of(64) && Instant::now() >= deadline {
                return None;
            }
            for offset in NEIGHBOURS {
                let Some((n, step)) = self.link(c, offset) else {
                    continue;
                };
                let g = cost[c] + step;
                if g < cost[n] {
                    cost[n] = g;
                    came[n] = c as u32;
                    open.push(Open(g + ROUTE_GREED * self.left(n, end), n as u32));
                }
            }
        }
        None
    }

    /// The way `search` found, from `a` through the centres of the cells between to `b`.
    fn trace(
        &self,
        came: &[u32],
        [a, b]: [[f64; 2]; 2],
        start: usize,
        end: usize,
    ) -> Vec<[f64; 2]> {
        let mut route = vec![b];
        let mut k = came[end];
        while k != u32::MAX && k as usize != start {
            route.push(self.centre(k as usize));
            k = came[k as usize];
        }
        route.push(a);
        route.reverse();
        route
    }

    /// Two free centres a step apart can still have a wall corner between them (the
    /// margin is less than half a diagonal): whether one of `route`'s links near a wall
    /// does.
    fn crosses_a_corner(&self, route: &[[f64; 2]]) -> bool {
        let sure = 0.5 * self.cell * SQRT_2;
        route.windows(2).any(|w| {
            (self.valid.clearance_bound(w[0]) < sure || self.valid.clearance_bound(w[1]) < sure)
                && !self.valid.segment_free(w[0], w[1])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::smooth::tests::walled;
    use crate::validity::WorldValidity;
    use std::time::Duration;

    #[test]
    fn the_route_takes_the_short_way_round_and_keeps_its_margin() {
        // A wall from below at x = 100..120 with a gap above y = 150, and a second wall
        // from above at x = 180..200 down to y = 100: the one way through is the gap,
        // then under the second wall. A* finds it from any start.
        let (world, robot) = walled(&[[100.0, 0.0, 120.0, 150.0], [180.0, 100.0, 200.0, 300.0]]);
        let valid = WorldValidity {
            world: &world,
            robot: &robot,
        };
        let (a, b, cell, margin) = ([50.0, 50.0], [250.0, 250.0], 10.0, 5.0);
        let far = Instant::now() + Duration::from_secs(60);
        let region = [0.0, 0.0, 300.0, 300.0];
        let route = shortest_route(&valid, region, [a, b], cell, margin, far).unwrap();
        assert_eq!((route[0], *route.last().unwrap()), (a, b));
        // Through the gap (y > 150 at x = 110) and under the second wall (y < 100 at x = 190).
        let y_at = |x: f64| {
            route
                .windows(2)
                .find(|w| (w[0][0] - x) * (w[1][0] - x) <= 0.0)
                .map(|w| 0.5 * (w[0][1] + w[1][1]))
                .unwrap()
        };
        assert!(y_at(110.0) > 150.0 && y_at(190.0) < 100.0);
        for (k, w) in route.windows(2).enumerate() {
            // Neighbouring cells (the ends stand in for their cells' centres).
            let step = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            assert!(step <= 1.5 * cell * 2f64.sqrt(), "{step} at {k}");
            if k + 2 < route.len() {
                assert!(valid.clearance_bound(w[1]) >= margin, "{:?}", w[1]);
            }
        }
        // Weighted A*: within 1.5x the length of the grid's shortest; the geodesic here is
        // about 60 + 220 + 200 = 480 long.
        let long: f64 = route
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum();
        assert!(long < 1.5 * 480.0, "{long}");
        // Walled off: no route; and a passed deadline gives none.
        let (world, robot) = walled(&[[100.0, 0.0, 120.0, 300.0]]);
        let closed = WorldValidity {
            world: &world,
            robot: &robot,
        };
        assert!(shortest_route(&closed, region, [a, b], cell, margin, far).is_none());
        let passed = Instant::now();
        assert!(shortest_route(&valid, region, [a, b], cell, margin, passed).is_none());
        // Outside the region nothing is free: a region below the gap has no route.
        let low = [0.0, 0.0, 300.0, 140.0];
        assert!(shortest_route(&valid, low, [a, [250.0, 50.0]], cell, margin, far).is_none());
    }
}

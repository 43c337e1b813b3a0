//! KPIECE1's exploration grid (Şucan & Kavraki, WAFR 2008), as OMPL's control::KPIECE1
//! keeps it: a grid over the (x, y) projection whose cells hold motions, each cell
//! ranked by importance = score / ((neighbours + 1) · coverage · selections).
//!
//! An exterior cell has fewer than 4 of its 4 side neighbours: the search's border.
//! A new cell's score is (1 + ln iteration) / (1 + steps to the goal); a selected
//! cell's score is then multiplied by a good or a bad factor, as its expansion went.
//! KPIECE1 expands from it alone; SST uses it for a share of its expansions.

use crate::robot::State;
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use rustc_hash::FxHashMap;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

struct Cell {
    motions: Vec<u32>,
    coverage: f64,
    selections: f64,
    score: f64,
    neighbours: u32,
    /// Bumped whenever the importance changes: older heap entries are stale.
    version: u32,
}

impl Cell {
    fn importance(&self) -> f64 {
        self.score / ((f64::from(self.neighbours) + 1.0) * self.coverage * self.selections)
    }
    fn exterior(&self) -> bool {
        self.neighbours < 4
    }
}

/// A heap entry: (importance, cell, version), highest importance first.
#[derive(PartialEq)]
struct Entry(f64, u32, u32);
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0
            .total_cmp(&other.0)
            .then_with(|| other.1.cmp(&self.1))
    }
}

/// KPIECE1's defaults (OMPL's): the probability of expanding a border cell, and the
/// factors of a cell's score after an expansion that added motions and one that failed.
pub const BORDER_FRACTION: f64 = 0.8;
pub const GOOD_SCORE: f64 = 0.9;
pub const BAD_SCORE: f64 = 0.45;

/// The score a cell starts with, made at `iteration` at a distance from the goal of
/// `steps` (fractional) times one step's reach.
pub fn new_cell_score(iteration: u64, steps: f64) -> f64 {
    (1.0 + (iteration.max(1) as f64).ln()) / (1.0 + steps)
}

pub struct CellGrid {
    size: f64,
    of: FxHashMap<(i64, i64), u32>,
    cells: Vec<Cell>,
    exterior: BinaryHeap<Entry>,
    interior: BinaryHeap<Entry>,
}

impl CellGrid {
    /// An empty grid of `size` × `size` cells.
    pub fn new(size: f64) -> Self {
        CellGrid {
            size,
            of: FxHashMap::default(),
            cells: Vec::new(),
            exterior: BinaryHeap::new(),
            interior: BinaryHeap::new(),
        }
    }

    pub fn len(&self) -> usize {
        self.cells.len()
    }

    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    pub fn exterior_cells(&self) -> usize {
        self.cells.iter().filter(|c| c.exterior()).count()
    }

    fn key(&self, s: &State) -> (i64, i64) {
        (
            (s.x / self.size).floor() as i64,
            (s.y / self.size).floor() as i64,
        )
    }

    fn push(&mut self, c: u32) {
        let cell = &mut self.cells[c as usize];
        cell.version += 1;
        let e = Entry(cell.importance(), c, cell.version);
        if cell.exterior() {
            self.exterior.push(e);
        } else {
            self.interior.push(e);
        }
    }

    /// Adds motion `n` (state `s`, reached in `duration`) to its cell, which starts with
    /// `score` if it is new; true if it is.
    pub fn add(&mut self, n: u32, s: &State, duration: f64, score: f64) -> bool {
        let key = self.key(s);
        if let Some(&c) = self.of.get(&key) {
            let cell = &mut self.cells[c as usize];
            cell.motions.push(n);
            cell.coverage += duration;
            self.push(c);
            return false;
        }
        let c = self.cells.len() as u32;
        let mut neighbours = 0;
        for d in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            if let Some(&m) = self.of.get(&(key.0 + d.0, key.1 + d.1)) {
                neighbours += 1;
                self.cells[m as usize].neighbours += 1;
                self.push(m);
            }
        }
        self.of.insert(key, c);
        self.cells.push(Cell {
            motions: vec![n],
            coverage: duration,
            selections: 1.0,
            score,
            neighbours,
            version: 0,
        });
        self.push(c);
        true
    }

    /// The cell of highest importance in the chosen class (the other if it is empty),
    /// counted as selected once more. None only while the grid is empty.
    pub fn select(&mut self, exterior: bool) -> Option<u32> {
        for first in [exterior, !exterior] {
            let heap = if first {
                &mut self.exterior
            } else {
                &mut self.interior
            };
            while let Some(&Entry(_, c, version)) = heap.peek() {
                let cell = &mut self.cells[c as usize];
                if cell.version == version && cell.exterior() == first {
                    cell.selections += 1.0;
                    return Some(c);
                }
                heap.pop();
            }
        }
        None
    }

    /// A motion of cell `c`, biased to the most recent (OMPL's halfNormalInt, focus 3).
    pub fn motion<R: Rng>(&self, c: u32, rng: &mut R) -> u32 {
        let motions = &self.cells[c as usize].motions;
        let z: f64 = StandardNormal.sample(rng);
        let back = (z.abs() / 3.0 * motions.len() as f64).floor() as usize;
        motions[motions.len() - 1 - back.min(motions.len() - 1)]
    }

    /// Multiplies cell `c`'s score by `factor` after an expansion from it.
    pub fn grade(&mut self, c: u32, factor: f64) {
        self.cells[c as usize].score *= factor;
        self.push(c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn at(x: f64, y: f64) -> State {
        State::new(x, y, 0.0, 0.0, 0.0)
    }

    #[test]
    fn the_border_goes_first_and_a_failing_cell_gives_way() {
        let mut grid = CellGrid::new(1.0);
        // A plus sign: the centre cell has all four neighbours, the arms one each.
        for (n, (x, y)) in [(0.5, 0.5), (1.5, 0.5), (-0.5, 0.5), (0.5, 1.5), (0.5, -0.5)]
            .into_iter()
            .enumerate()
        {
            assert!(grid.add(n as u32, &at(x, y), 1.0, 1.0));
        }
        assert!(!grid.add(5, &at(0.6, 0.6), 1.0, 1.0), "same cell as node 0");
        assert_eq!(grid.len(), 5);
        assert_eq!(grid.exterior_cells(), 4);
        assert_eq!(grid.select(false), Some(0), "the only interior cell");
        let first = grid.select(true).expect("an exterior cell");
        assert_ne!(first, 0);
        // Bad expansions lower its importance below the other arms'.
        grid.grade(first, 0.1);
        let next = grid.select(true).expect("an exterior cell");
        assert_ne!(next, first);
        // The centre cell's motions: the newest is picked most often.
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let newest = (0..100).filter(|_| grid.motion(0, &mut rng) == 5).count();
        assert!(newest > 50, "newest picked {newest} of 100");
    }
}

//! KPIECE1 (Şucan & Kavraki, "Kinodynamic motion planning by interior-exterior
//! cell exploration", WAFR 2008 / IEEE T-RO 2012), with OMPL's control-based
//! reading of it and a projection onto (x, y).
//!
//! The projection's grid of `cell_size` cells holds the tree's motions. Each
//! iteration selects a cell: an exterior one (fewer than 4 neighbours) with
//! probability `border_fraction`, else an interior one, the one of highest
//! importance score / ((neighbours + 1) · coverage · selections) in its class; then a
//! motion in it, biased to the most recent (half-normal); then holds a random control
//! for 1..=`max_steps` steps while the motion stays valid. A new cell starts with score
//! (1 + ln iteration) / (1 + distance to goal); the selected cell's score is multiplied
//! by `good_score` when the expansion added motions, else by `bad_score`. With
//! probability `goal_bias` one of the 30 motions closest to the goal is expanded instead:
//! the closest, whose distance then grows by 10 % so the others get their turn (OMPL's
//! CloseSamples).

use super::{stoppable, PlannerInfo, Search, BUDGETS, GOAL_BRAKING, MAX_STEPS};
use crate::controls::RandomControls;
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::ParamSpec;
use crate::robot::State;
use crate::tree::KinoTree;
use crate::validity::Validity;
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use rustc_hash::FxHashMap;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "kpiece",
    reference: "Sucan & Kavraki, WAFR 2008 (KPIECE1, as in OMPL's control::KPIECE1)",
    summary: "grid-guided exploration: expands from the least covered border cells of a projection",
    groups: &[BUDGETS, GOAL_BRAKING],
    params: &[
        // Off by default: cell scores already steer KPIECE1 away from dead ends, and the
        // filter's cost outweighed its gain on the dynamics suite (docs/PLANNERS.md).
        stoppable("off"),
        ParamSpec::real(
            "goal_bias",
            "probability of expanding one of the 30 motions closest to the goal (OMPL's default 0.05)",
            0.05,
            0.0,
            1.0,
        ),
        ParamSpec::real(
            "cell_size",
            "side of a projection cell in map units (0 = v_max dt, one step's reach)",
            0.0,
            0.0,
            1e12,
        ),
        MAX_STEPS,
        ParamSpec::real(
            "border_fraction",
            "probability of expanding an exterior (border) cell",
            0.8,
            0.0,
            1.0,
        ),
        ParamSpec::real(
            "good_score",
            "score factor of a cell whose expansion added motions",
            0.9,
            0.0,
            1.0,
        ),
        ParamSpec::real(
            "bad_score",
            "score factor of a cell whose expansion failed",
            0.45,
            0.0,
            1.0,
        ),
    ],
    anytime: false,
    solve: |s| solve(s),
};

struct Cell {
    key: (i64, i64),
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

struct Grid {
    size: f64,
    of: FxHashMap<(i64, i64), u32>,
    cells: Vec<Cell>,
    exterior: BinaryHeap<Entry>,
    interior: BinaryHeap<Entry>,
}

impl Grid {
    fn key(&self, s: &State) -> (i64, i64) {
        ((s.x / self.size).floor() as i64, (s.y / self.size).floor() as i64)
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

    /// Adds motion `n` (state `s`, reached in `duration`) to its cell; true if the cell is new.
    fn add(&mut self, n: u32, s: &State, duration: f64, score: f64) -> bool {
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
            key,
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

    /// The cell of highest importance in the chosen class (the other if it is empty).
    fn select(&mut self, exterior: bool) -> Option<u32> {
        for first in [exterior, !exterior] {
            let heap = if first {
                &mut self.exterior
            } else {
                &mut self.interior
            };
            while let Some(Entry(_, c, version)) = heap.peek() {
                let cell = &self.cells[*c as usize];
                if cell.version == *version && cell.exterior() == first {
                    return Some(*c);
                }
                heap.pop();
            }
        }
        None
    }
}

/// An index in [0, n) biased toward n − 1 (OMPL's halfNormalInt, focus 3).
fn recent_biased<R: Rng>(rng: &mut R, n: usize) -> usize {
    let z: f64 = StandardNormal.sample(rng);
    let back = (z.abs() / 3.0 * n as f64).floor() as usize;
    n - 1 - back.min(n - 1)
}

pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let p = search.params;
    let reach = search.model.max_speed() * search.model.dt();
    let size = match p.real("cell_size") {
        c if c > 0.0 => c,
        _ => reach,
    };
    let max_steps = p.count("max_steps");
    let (border, good, bad) = (
        p.real("border_fraction"),
        p.real("good_score"),
        p.real("bad_score"),
    );
    let goal_bias = p.real("goal_bias");
    let dt = search.model.dt();
    let goal = search.problem.goal;
    let score_of = |it: u64, s: &State| (1.0 + (it.max(1) as f64).ln()) / (1.0 + goal.excess(s).0 / reach);
    let mut controls = RandomControls { count: 1 };
    let mut tree = KinoTree::new(search.problem.start);
    let mut grid = Grid {
        size,
        of: FxHashMap::default(),
        cells: Vec::new(),
        exterior: BinaryHeap::new(),
        interior: BinaryHeap::new(),
    };
    grid.add(0, &search.problem.start, dt, score_of(1, &search.problem.start));
    // The 30 states closest to the goal are kept by `Search` (every node it adds).
    let mut solved = search.in_goal(&search.problem.start).then_some(0);
    let mut motion: Vec<State> = Vec::new();
    while solved.is_none() && search.next_iteration() {
        let biased = goal_bias > 0.0 && search.rng.random::<f64>() < goal_bias;
        let (cell, from) = if let Some(n) = biased.then(|| search.close_samples().pick()).flatten() {
            (None, n)
        } else {
            let exterior = search.rng.random::<f64>() < border;
            let c = grid.select(exterior).expect("the start's cell");
            let cell = &mut grid.cells[c as usize];
            cell.selections += 1.0;
            let k = recent_biased(&mut search.rng, cell.motions.len());
            (Some(c), cell.motions[k])
        };
        let start = tree.state(from);
        search.random_motion(&mut controls, &start, max_steps, &mut motion);
        let mut parent = from;
        for s in &motion {
            let n = search.add_node(&mut tree, *s, parent);
            let it = search.stats.iterations;
            grid.add(n, s, dt, score_of(it, s));
            if search.in_goal(s) {
                solved = Some(n);
            }
            parent = n;
        }
        if let Some(c) = cell {
            let factor = if motion.is_empty() { bad } else { good };
            grid.cells[c as usize].score *= factor;
            grid.push(c);
        }
    }
    let exterior = grid.cells.iter().filter(|c| c.exterior()).count();
    debug_assert!(grid.cells.iter().all(|c| grid.of[&c.key] < grid.cells.len() as u32));
    search.stats.extras = vec![
        ("cells", grid.cells.len() as f64),
        ("exterior_cells", exterior as f64),
        ("cell_size", size),
    ];
    search.finish(&tree, solved, || {
        vec![TreeDump::from_kino(TreeKind::Rooted, &tree)]
    })
}

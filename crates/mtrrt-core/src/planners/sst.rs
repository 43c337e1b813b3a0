//! SST (Li, Littlefield & Bekris, "Asymptotically optimal sampling-based
//! kinodynamic planning", IJRR 2016): Stable Sparse RRT, asymptotically
//! near-optimal and anytime.
//!
//! Each iteration: BestNear (`best_near`: the cheapest active node within
//! `selection_radius` of a sample, else the nearest), a Monte-Carlo propagation (a random
//! control held for 1..=`max_steps` steps), then the witness test (`witness_test`): the
//! new node is kept only if it is the cheapest within `pruning_radius` of its witness, and
//! the node it beats turns inactive; inactive leaves are pruned (`prune`). Cost is arc
//! length Σ|v|·dt. It keeps improving until a budget ends; the first solution's time and
//! every improvement are recorded. BestNear uses (x, y); witnesses live in a state metric
//! that also weighs heading and speed (one step's reach per radian, and per the speed
//! range), so a slow node is not pruned by a fast one on the same spot: goals at rest
//! need it.
//!
//! Beyond the paper, `approach_bias` of the iterations (once the tree is within 20 steps
//! of the goal) propagate from one of the states closest to the goal instead of
//! BestNear's. And `explore_share` of the other iterations propagate from a motion of
//! KPIECE1's exploration grid (`cells`: the most important border cell, as KPIECE1
//! selects it) instead: in corridor mazes the samples' Voronoi regions send BestNear to
//! the tree's dead ends, and the tree stalls. BestNear keeps the rest, so the tree still
//! grows as the paper's does.

use super::groups::{Motion, APPROACH, BUDGETS, GOAL_BIAS, MOTION, OBJECTIVE, STOPPING};
use crate::cost::Cost;
use super::{PlannerInfo, Search};
// The grid SST explores with keeps KPIECE1's defaults; a kept motion counts as a good
// expansion, one the witness test drops as a bad one.
use crate::cells::{new_cell_score, CellGrid, BAD_SCORE, BORDER_FRACTION, GOOD_SCORE};
use crate::controls::RandomControls;
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::{Fixed, Override, ParamSpec};
use crate::robot::State;
use crate::tree::{KinoTree, NO_PARENT};
use crate::validity::Validity;
use kiddo::float::kdtree::KdTree;
use kiddo::SquaredEuclidean;
use rand::Rng;
use crate::trig::sin_cos;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "sst",
    reference: "Li, Littlefield & Bekris, IJRR 2016 (Stable Sparse RRT)",
    summary: "anytime, asymptotically near-optimal: sparse tree of locally cheapest nodes",
    groups: &[&BUDGETS, &GOAL_BIAS, &APPROACH, &STOPPING, &MOTION, &OBJECTIVE],
    params: &[
        ParamSpec::length(
            "selection_radius",
            "delta_BN: BestNear picks the cheapest active node this close to the sample (0 = 2 v_max dt)",
        ),
        ParamSpec::length(
            "pruning_radius",
            "delta_s: one witness per this radius keeps the cheapest node near it (0 = v_max dt / 2)",
        ),
        ParamSpec::real(
            "explore_share",
            "probability that an iteration other than a goal approach propagates from a motion of the most important cell of KPIECE1's grid (a border cell 4 times in 5; cells of v_max dt) instead of from BestNear's node (1 never uses BestNear)",
            0.9,
            0.0,
            1.0,
        )
        .paper(Fixed::Real(0.0)),
    ],
    overrides: &[
        // OMPL's SST samples the goal 5 % of the time.
        Override {
            name: "goal_bias",
            default: Fixed::Real(0.05),
            paper: Fixed::Real(0.05),
        },
        Override {
            name: "approach_bias",
            default: Fixed::Real(0.4),
            paper: Fixed::Real(0.0),
        },
    ],
    anytime: true,
};

/// Tries at finding an active motion in a selected cell (most of its motions may
/// have been pruned or be inactive links of a chain).
const ACTIVE_TRIES: usize = 8;

/// The sparse tree: nodes with their cost-to-come, child counts and activity, and the
/// witnesses each keeping its representative (the cheapest node near it).
struct Sparse {
    tree: KinoTree,
    cost: Vec<f64>,
    children: Vec<u32>,
    active: Vec<bool>,
    witnesses: KdTree<f64, u64, 5, 32, u32>,
    representative: Vec<u32>,
    pruned: u64,
    /// Map units per radian (heading) and per unit of speed in the witness metric.
    reach: f64,
    speed_scale: f64,
}

/// A motion that passed the witness test: its end, cost, witness and the node it beats.
struct Kept {
    end: State,
    cost: f64,
    witness: u32,
    beaten: u32,
}

impl Sparse {
    fn new(start: State, reach: f64, speed_scale: f64) -> Self {
        let mut s = Sparse {
            tree: KinoTree::new(start),
            cost: vec![0.0],
            children: vec![0],
            active: vec![true],
            witnesses: KdTree::new(),
            representative: vec![0],
            pruned: 0,
            reach,
            speed_scale,
        };
        let key = s.key(&start);
        s.witnesses.add(&key, 0);
        s
    }

    /// A state in the witness metric.
    fn key(&self, s: &State) -> [f64; 5] {
        let (sn, cs) = sin_cos(s.theta);
        [s.x, s.y, self.reach * cs, self.reach * sn, self.speed_scale * s.v]
    }

    /// BestNear: the cheapest active node within `radius` of `x`, else the nearest.
    fn best_near(&self, x: [f64; 2], radius: f64) -> u32 {
        let mut near = None;
        self.tree.index().for_each_within(x, radius, |n, _| {
            if near.is_none_or(|m: u32| self.cost[n as usize] < self.cost[m as usize]) {
                near = Some(n);
            }
        });
        near.unwrap_or_else(|| self.tree.nearest(x).0)
    }

    /// The witness test of a motion ending at `end` with cost `cost`: its witness (a new
    /// one when none is within `pruning`) and that witness's representative, unless the
    /// representative is at least as cheap.
    fn witness_test(&mut self, end: State, cost: f64, pruning: f64) -> Option<Kept> {
        let q = self.key(&end);
        let nn = self.witnesses.nearest_one::<SquaredEuclidean>(&q);
        let witness = if nn.distance.sqrt() <= pruning {
            nn.item as u32
        } else {
            let w = self.representative.len() as u32;
            self.witnesses.add(&q, u64::from(w));
            self.representative.push(NO_PARENT);
            w
        };
        let beaten = self.representative[witness as usize];
        if beaten != NO_PARENT && self.cost[beaten as usize] <= cost {
            return None;
        }
        Some(Kept {
            end,
            cost,
            witness,
            beaten,
        })
    }

    /// Counts a new child of `parent`. A pruned node can be extended again (the goal
    /// approach picks among all states), and is then revived with its pruned ancestors.
    fn add_child(&mut self, parent: u32) {
        let mut n = parent;
        while self.children[n as usize] == PRUNED {
            self.children[n as usize] = 1;
            self.pruned -= 1;
            n = self.tree.parent[n as usize];
            if n == NO_PARENT {
                return;
            }
        }
        self.children[n as usize] += 1;
    }

    /// The node `beaten` turns inactive; inactive leaves go, up the branch.
    fn prune(&mut self, beaten: u32) {
        self.active[beaten as usize] = false;
        self.tree.retire(beaten);
        let mut n = beaten;
        while !self.active[n as usize] && self.children[n as usize] == 0 && n != 0 {
            let up = self.tree.parent[n as usize];
            self.children[up as usize] -= 1;
            self.children[n as usize] = PRUNED;
            self.pruned += 1;
            if up == NO_PARENT {
                break;
            }
            n = up;
        }
    }
}

/// The child count of a pruned node: it is never a leaf again, unless revived.
const PRUNED: u32 = u32::MAX;

/// The grid SST explores from, kept only when it is used (the paper's SST pays nothing).
struct Explorer {
    grid: CellGrid,
    share: f64,
}

pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let p = search.params;
    let reach = search.model.max_speed() * search.model.dt();
    let or = |r: f64, auto: f64| if r > 0.0 { r } else { auto };
    let selection = or(p.real("selection_radius"), 2.0 * reach);
    let pruning = or(p.real("pruning_radius"), 0.5 * reach);
    let max_steps = p.group::<Motion>().max_steps;
    let objective = p.group::<Cost>();
    let limits = search.problem.robot.limits;
    let speed_scale = reach / (limits.v_max - limits.v_min).max(f64::MIN_POSITIVE);
    let mut sparse = Sparse::new(search.problem.start, reach, speed_scale);
    let mut best: Option<(u32, f64)> = search.in_goal(&search.problem.start).then_some((0, 0.0));
    if best.is_some() {
        search.stats.solution_time_s = Some(search.elapsed());
    }
    let mut explorer = Explorer {
        grid: CellGrid::new(reach),
        share: p.real("explore_share"),
    };
    if explorer.share > 0.0 {
        let score = cell_score(&search, 1, &search.problem.start);
        explorer.grid.add(0, &search.problem.start, search.model.dt(), score);
    }
    let mut motion: Vec<State> = Vec::new();
    while search.next_iteration() {
        let mut cell = None;
        let Some(near) = expansion_node(&mut search, &sparse, &mut explorer, &mut cell, selection)
        else {
            continue;
        };
        let from = sparse.tree.state(near);
        // The valid prefix of a motion that collides is kept, as OMPL's SST does
        // (its control sampler propagates while valid).
        search.random_motion(&mut RandomControls { count: 1 }, &from, max_steps, &mut motion);
        let kept = motion.last().copied().and_then(|end| {
            let cost = sparse.cost[near as usize] + objective.chain(&from, &motion, search.model.dt());
            // A motion that cannot improve on the solution in hand is dropped.
            if best.is_some_and(|(_, c)| cost >= c) {
                return None;
            }
            sparse.witness_test(end, cost, pruning)
        });
        if let Some(c) = cell {
            explorer.grid.grade(c, if kept.is_some() { GOOD_SCORE } else { BAD_SCORE });
        }
        let Some(kept) = kept else { continue };
        let new = keep_motion(&mut search, &mut sparse, &mut explorer, &objective, near, &motion);
        sparse.representative[kept.witness as usize] = new;
        if kept.beaten != NO_PARENT {
            sparse.prune(kept.beaten);
        }
        if search.in_goal(&kept.end) && best.is_none_or(|(_, c)| kept.cost < c) {
            let t = search.elapsed();
            search.stats.solution_time_s.get_or_insert(t);
            search.stats.cost_history.push([t, kept.cost]);
            best = Some((new, kept.cost));
        }
    }
    search.stats.extras = vec![
        ("witnesses", sparse.representative.len() as f64),
        ("pruned_nodes", sparse.pruned as f64),
        ("active_nodes", sparse.active.iter().filter(|&&a| a).count() as f64),
        ("cells", explorer.grid.len() as f64),
        ("final_cost", best.map_or(f64::NAN, |(_, c)| c)),
    ];
    let goal = best.map(|(n, _)| n);
    let tree = sparse.tree;
    search.finish(&tree, goal, || {
        vec![TreeDump::from_kino(TreeKind::Rooted, &tree)]
    })
}

/// A new cell's score for the exploration grid.
fn cell_score<P: Propagator, V: Validity>(search: &Search<'_, P, V>, it: u64, s: &State) -> f64 {
    let reach = search.model.max_speed() * search.model.dt();
    new_cell_score(it, search.problem.goal.excess(s).0 / reach)
}

/// The node this iteration expands: with `approach_bias` one of the states closest to the
/// goal (as KPIECE1's goal bias does: position samples never pull the tree toward a goal
/// heading at rest; inactive states on the motion chains count too), with
/// `explore_share` an active motion of the grid's most important cell (its id in `cell`),
/// else BestNear's. None when the cell held no active motion.
fn expansion_node<P: Propagator, V: Validity>(
    search: &mut Search<'_, P, V>,
    sparse: &Sparse,
    explorer: &mut Explorer,
    cell: &mut Option<u32>,
    selection: f64,
) -> Option<u32> {
    let approach = search
        .approach_turn()
        .then(|| search.close_samples().pick())
        .flatten();
    if approach.is_some() {
        return approach;
    }
    if explorer.share > 0.0 && search.rng.random::<f64>() < explorer.share {
        let exterior = search.rng.random::<f64>() < BORDER_FRACTION;
        let c = explorer.grid.select(exterior).expect("the start's cell");
        *cell = Some(c);
        let found = (0..ACTIVE_TRIES)
            .map(|_| explorer.grid.motion(c, &mut search.rng))
            .find(|&n| sparse.active[n as usize]);
        if found.is_none() {
            explorer.grid.grade(c, BAD_SCORE);
        }
        return found;
    }
    let x = search.sample();
    Some(sparse.best_near(x, selection))
}

/// Adds `motion` from `near` to the tree: intermediate states are inactive nodes on the
/// chain, the last one active. Returns the last.
fn keep_motion<P: Propagator, V: Validity>(
    search: &mut Search<'_, P, V>,
    sparse: &mut Sparse,
    explorer: &mut Explorer,
    objective: &Cost,
    near: u32,
    motion: &[State],
) -> u32 {
    let dt = search.model.dt();
    let mut parent = near;
    let last = motion.len() - 1;
    for (k, s) in motion.iter().enumerate() {
        let n = search.add_node(&mut sparse.tree, *s, parent);
        if explorer.share > 0.0 {
            let score = cell_score(search, search.stats.iterations, s);
            explorer.grid.add(n, s, dt, score);
        }
        sparse.add_child(parent);
        let before = sparse.tree.state(parent);
        let c = sparse.cost[parent as usize] + objective.edge(&before, s, dt);
        sparse.cost.push(c);
        sparse.children.push(0);
        sparse.active.push(k == last);
        if k != last {
            sparse.tree.retire(n);
        }
        parent = n;
    }
    parent
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain 0 → 1 → 2 with node `n`'s child counted as `keep_motion` counts it.
    fn chain() -> Sparse {
        let mut s = Sparse::new(State::new(0.0, 0.0, 0.0, 0.0, 0.0), 1.0, 1.0);
        for k in 1..3u32 {
            s.tree.push(State::new(f64::from(k), 0.0, 0.0, 0.0, 0.0), k - 1, 0);
            s.add_child(k - 1);
            s.cost.push(f64::from(k));
            s.children.push(0);
            s.active.push(k == 2);
        }
        s
    }

    #[test]
    fn pruning_walks_up_the_inactive_branch_and_extending_revives_it() {
        let mut s = chain();
        s.prune(2);
        assert_eq!(s.children, vec![0, PRUNED, PRUNED]);
        assert_eq!(s.pruned, 2);
        // The goal approach may extend the pruned node 2 again: 2 and 1 come back.
        s.add_child(2);
        assert_eq!(s.children, vec![1, 1, 1]);
        assert_eq!(s.pruned, 0);
    }
}

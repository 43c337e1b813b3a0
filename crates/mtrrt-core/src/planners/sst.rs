//! SST (Li, Littlefield & Bekris, "Asymptotically optimal sampling-based
//! kinodynamic planning", IJRR 2016): Stable Sparse RRT, asymptotically
//! near-optimal and anytime.
//!
//! Each iteration: BestNear (the cheapest active node within `selection_radius`
//! of a sample, else the nearest), a Monte-Carlo propagation (a random control held
//! for 1..=`max_steps` steps), then the witness test: the new node is kept only if
//! it is the cheapest within `pruning_radius` of its witness, and the node it beats
//! turns inactive; inactive leaves are pruned. Cost is arc length Σ|v|·dt. It keeps
//! improving until a budget ends; the first solution's time and every improvement
//! are recorded. BestNear uses (x, y); witnesses live in a state metric that also
//! weighs heading and speed (one step's reach per radian, and per the speed range), so
//! a slow node is not pruned by a fast one on the same spot: goals at rest need it.
//! Beyond the paper, `approach_bias` of the iterations (once the tree is within 20
//! steps of the goal) propagate from one of the states closest to the goal instead of
//! BestNear's; 0 is the paper's SST. And `explore_share` of the other iterations
//! propagate from a motion of KPIECE1's exploration grid (`cells`: the most important
//! border cell, as KPIECE1 selects it) instead of BestNear's: in corridor mazes the
//! samples' Voronoi regions send BestNear to the tree's dead ends, and the tree stalls
//! (0/20 on maze-long in 2 s). 0 is the paper's SST; BestNear keeps the rest, so the
//! tree still grows as the paper's does.

use super::{PlannerInfo, Search, BUDGETS, MAX_STEPS, STOPPING};
// The grid SST explores with keeps KPIECE1's defaults; a kept motion counts as a good
// expansion, one the witness test drops as a bad one.
use crate::cells::{new_cell_score, CellGrid, BAD_SCORE, BORDER_FRACTION, GOOD_SCORE};
use crate::controls::RandomControls;
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::ParamSpec;
use crate::robot::State;
use crate::tree::{KinoTree, NO_PARENT};
use kiddo::float::kdtree::KdTree;
use kiddo::SquaredEuclidean;
use crate::validity::Validity;
use rand::Rng;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "sst",
    reference: "Li, Littlefield & Bekris, IJRR 2016 (Stable Sparse RRT)",
    summary: "anytime, asymptotically near-optimal: sparse tree of locally cheapest nodes",
    groups: &[BUDGETS, STOPPING],
    params: &[
        ParamSpec::real(
            "goal_bias",
            "probability of sampling inside the goal disk (OMPL's default 0.05)",
            0.05,
            0.0,
            1.0,
        ),
        ParamSpec::real(
            "selection_radius",
            "delta_BN: BestNear picks the cheapest active node this close to the sample (0 = 2 v_max dt)",
            0.0,
            0.0,
            1e12,
        ),
        ParamSpec::real(
            "pruning_radius",
            "delta_s: one witness per this radius keeps the cheapest node near it (0 = v_max dt / 2)",
            0.0,
            0.0,
            1e12,
        ),
        MAX_STEPS,
        ParamSpec::real(
            "approach_bias",
            "probability that an iteration makes its random motion from one of the 30 states closest to the goal, once one is within 20 steps of it (OMPL's CloseSamples; SST paper: 0)",
            0.4,
            0.0,
            1.0,
        ),
        ParamSpec::real(
            "explore_share",
            "probability that an iteration other than a goal approach propagates from a motion of the most important cell of KPIECE1's grid (a border cell 4 times in 5; cells of v_max dt) instead of from BestNear's node (SST paper: 0; 1 never uses BestNear)",
            EXPLORE_SHARE,
            0.0,
            1.0,
        ),
    ],
    anytime: true,
    solve: |s| solve(s),
};

/// The default `explore_share` (docs/PLANNERS.md has the sweep).
const EXPLORE_SHARE: f64 = 0.9;
/// Tries at finding an active motion in a selected cell (most of its motions may
/// have been pruned or be inactive links of a chain).
const ACTIVE_TRIES: usize = 8;

pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let p = search.params;
    let reach = search.model.max_speed() * search.model.dt();
    let selection = match p.real("selection_radius") {
        r if r > 0.0 => r,
        _ => 2.0 * reach,
    };
    let pruning = match p.real("pruning_radius") {
        r if r > 0.0 => r,
        _ => 0.5 * reach,
    };
    let max_steps = p.count("max_steps");
    let explore_share = p.real("explore_share");
    let mut controls = RandomControls { count: 1 };
    let mut tree = KinoTree::new(search.problem.start);
    let mut cost = vec![0.0f64];
    let mut children = vec![0u32];
    let mut active = vec![true];
    let limits = search.problem.robot.limits;
    let speed_scale = reach / (limits.v_max - limits.v_min).max(f64::MIN_POSITIVE);
    let key = |s: &State| {
        let (sn, cs) = s.theta.sin_cos();
        [s.x, s.y, reach * cs, reach * sn, speed_scale * s.v]
    };
    let mut witnesses: KdTree<f64, u64, 5, 32, u32> = KdTree::new();
    let mut representative: Vec<u32> = vec![0];
    witnesses.add(&key(&search.problem.start), 0);
    let mut best: Option<(u32, f64)> = search.in_goal(&search.problem.start).then_some((0, 0.0));
    if best.is_some() {
        search.stats.solution_time_s = Some(search.elapsed());
    }
    let dt = search.model.dt();
    let goal = search.problem.goal;
    let cell_score = |it: u64, s: &State| new_cell_score(it, goal.excess(s).0 / reach);
    // Kept only when it is used: the paper's SST (`explore_share` 0) pays nothing for it.
    let exploring = explore_share > 0.0;
    let mut grid = CellGrid::new(reach);
    if exploring {
        grid.add(0, &search.problem.start, dt, cell_score(1, &search.problem.start));
    }
    let mut motion: Vec<State> = Vec::new();
    let mut pruned = 0u64;
    while search.next_iteration() {
        // With `approach_bias`, some iterations propagate from one of the states closest
        // to the goal instead (as KPIECE1's goal bias does): position samples never pull
        // the tree toward a goal heading at rest. Inactive states on the motion chains
        // count too: with active ones alone parking fell from 20/20 to 17/20.
        let approach = search
            .approach_turn()
            .then(|| search.close_samples().pick())
            .flatten();
        let mut cell = None;
        let explored = match approach {
            None if exploring && search.rng.random::<f64>() < explore_share => {
                let exterior = search.rng.random::<f64>() < BORDER_FRACTION;
                let c = grid.select(exterior).expect("the start's cell");
                cell = Some(c);
                let found = (0..ACTIVE_TRIES)
                    .map(|_| grid.motion(c, &mut search.rng))
                    .find(|&n| active[n as usize]);
                if found.is_none() {
                    grid.grade(c, BAD_SCORE);
                    continue;
                }
                found
            }
            _ => approach,
        };
        let near = explored.unwrap_or_else(|| {
            let x = search.sample();
            // BestNear.
            let mut near = None;
            tree.index().for_each_within(x, selection, |n, _| {
                if near.is_none_or(|m: u32| cost[n as usize] < cost[m as usize]) {
                    near = Some(n);
                }
            });
            near.unwrap_or_else(|| tree.nearest(x).0)
        });
        let from = tree.state(near);
        // The valid prefix of a motion that collides is kept, as OMPL's SST does
        // (its control sampler propagates while valid).
        let kept = 'expand: {
            search.random_motion(&mut controls, &from, max_steps, &mut motion);
            let Some(&end) = motion.last() else {
                break 'expand None;
            };
            let new_cost =
                cost[near as usize] + motion.iter().map(|s| s.v.abs()).sum::<f64>() * dt;
            if best.is_some_and(|(_, c)| new_cost >= c) {
                break 'expand None; // cannot improve on the solution in hand
            }
            // Witness test.
            let q = key(&end);
            let nn = witnesses.nearest_one::<SquaredEuclidean>(&q);
            let witness = if nn.distance.sqrt() <= pruning {
                nn.item as u32
            } else {
                let w = representative.len() as u32;
                witnesses.add(&q, u64::from(w));
                representative.push(NO_PARENT);
                w
            };
            let rep = representative[witness as usize];
            if rep != NO_PARENT && cost[rep as usize] <= new_cost {
                break 'expand None;
            }
            Some((end, new_cost, witness, rep))
        };
        if let Some(c) = cell {
            grid.grade(c, if kept.is_some() { GOOD_SCORE } else { BAD_SCORE });
        }
        let Some((end, new_cost, witness, rep)) = kept else {
            continue;
        };
        // Keep the motion: intermediate states are inactive nodes on the chain.
        let mut parent = near;
        let last = motion.len() - 1;
        for (k, s) in motion.iter().enumerate() {
            let n = search.add_node(&mut tree, *s, parent);
            if exploring {
                grid.add(n, s, dt, cell_score(search.stats.iterations, s));
            }
            children[parent as usize] += 1;
            let c = cost[parent as usize] + s.v.abs() * dt;
            cost.push(c);
            children.push(0);
            active.push(k == last);
            if k != last {
                tree.retire(n);
            }
            parent = n;
        }
        let new = parent;
        representative[witness as usize] = new;
        if rep != NO_PARENT {
            // The beaten node turns inactive; inactive leaves go, up the branch.
            active[rep as usize] = false;
            tree.retire(rep);
            let mut n = rep;
            while !active[n as usize] && children[n as usize] == 0 && n != 0 {
                let up = tree.parent[n as usize];
                children[up as usize] -= 1;
                children[n as usize] = u32::MAX; // pruned: never a leaf again
                pruned += 1;
                if up == NO_PARENT {
                    break;
                }
                n = up;
            }
        }
        if search.in_goal(&end) && best.is_none_or(|(_, c)| new_cost < c) {
            let t = search.elapsed();
            search.stats.solution_time_s.get_or_insert(t);
            search.stats.cost_history.push([t, new_cost]);
            best = Some((new, new_cost));
        }
    }
    search.stats.extras = vec![
        ("witnesses", representative.len() as f64),
        ("pruned_nodes", pruned as f64),
        ("active_nodes", active.iter().filter(|&&a| a).count() as f64),
        ("cells", grid.len() as f64),
        (
            "final_cost",
            best.map_or(f64::NAN, |(_, c)| c),
        ),
    ];
    let goal = best.map(|(n, _)| n);
    search.finish(&tree, goal, || {
        vec![TreeDump::from_kino(TreeKind::Rooted, &tree)]
    })
}

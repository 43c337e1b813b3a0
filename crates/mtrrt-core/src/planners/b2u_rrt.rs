//! B2U-RRT, the paper's stronger baseline: bidirectional, then unidirectional.
//!
//! While the trees are apart, every sample grows both: the start tree with the
//! control-grid Extend (with `sight_filter`, when its nearest node sees the sample; with
//! `sample_gap`, mostly not when the sample crowds that node), the goal tree geometrically (straight steps of
//! `goal_tree_step`, footprint-checked). Once a node of one comes within lambda
//! of the other, the goal tree stops and its nodes become an equal-weight GMM: with
//! probability `heuristic_probability` a sample is drawn from it. With `guide =
//! branch` (the default) only the branch from the meeting node to the goal does; the
//! paper uses the whole tree. No two-point
//! boundary value problem is solved: the start tree must drive the whole way.

use super::{connect_radius, gmm_sigma, PlannerInfo, Search, BUDGETS, EXTEND, GOAL_BIAS, GUIDANCE, STOPPING};
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::ParamSpec;
use crate::sampling::Gmm;
use crate::tree::{Forest, NO_PARENT};
use crate::validity::Validity;
use rand::Rng;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "b2u-rrt",
    reference: "MT-RRT paper, Section V baseline (bidirectional-to-unidirectional RRT)",
    summary: "start and goal trees until they meet, then the goal tree guides the start tree",
    groups: &[BUDGETS, GOAL_BIAS, EXTEND, GUIDANCE, STOPPING],
    params: &[
        ParamSpec::real(
            "goal_tree_step",
            "step of the geometric goal tree (0 = v_max dt)",
            0.0,
            0.0,
            1e12,
        ),
        ParamSpec::choice(
            "guide",
            "which goal-tree nodes become the GMM: branch, those from the meeting node to the goal; tree, all (paper)",
            "branch",
            &["branch", "tree"],
        ),
        ParamSpec::real(
            "heuristic_probability",
            "share of heuristic samples once the trees have met",
            0.3,
            0.0,
            1.0,
        ),
    ],
    anytime: false,
    solve: |s| solve(s),
};

pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let p = search.params;
    let lambda = connect_radius(p.real("connect_radius"), &search.model);
    let step = if p.real("goal_tree_step") > 0.0 {
        p.real("goal_tree_step")
    } else {
        search.model.max_speed() * search.model.dt()
    };
    let sigma = gmm_sigma(p, &search.model);
    let share = p.real("heuristic_probability");
    // Guiding along one branch needs the trees to meet in sight, not through a wall.
    let branch = p.text("guide") == "branch";
    let mut start = search.rooted_tree(search.problem.start);
    let mut goal_tree = Forest::new();
    let (gt, root) = goal_tree.new_tree(search.problem.goal.centre, 0);
    // The root's pose: one at which the footprint fits on the goal centre.
    let heading = search.goal_pose_heading().or(search.problem.goal.heading.map(|(h, _)| h));
    goal_tree.set_root_heading(root, heading.unwrap_or(0.0));
    search.stats.nodes += 1; // the goal tree's root
    let mut goal = search.in_goal(&search.problem.start).then_some(0);
    let mut meeting: Option<u32> = None;

    // Bidirectional phase.
    while goal.is_none() && meeting.is_none() && search.next_iteration() {
        if search.approach_turn() {
            goal = search.approach_goal(&mut start);
            continue;
        }
        let x = search.sample();
        if let Some(n) = search.extend(&mut start, x) {
            if search.in_goal(&start.state(n)) {
                goal = Some(n);
                break;
            }
            let q = start.state(n).position();
            if let Some((m, d)) = goal_tree.nearest(q) {
                if d < lambda && (!branch || search.segment_free(q, goal_tree.position(m))) {
                    meeting = Some(m);
                    break;
                }
            }
        }
        let (near, d) = goal_tree.nearest(x).expect("the goal tree has its root");
        let from = goal_tree.position(near);
        let k = if d > step { step / d } else { 1.0 };
        let to = [
            from[0] + (x[0] - from[0]) * k,
            from[1] + (x[1] - from[1]) * k,
        ];
        // A multi-step Extend above may have used the node budget up.
        if !search.has_node_room() {
            continue;
        }
        if d > 0.0 && search.segment_free(from, to) {
            let m = goal_tree.add_node(gt, near, to, search.stats.iterations);
            search.stats.nodes += 1;
            let (s_near, s_d) = start.nearest(to);
            if s_d < lambda
                && (!branch || search.segment_free(to, start.state(s_near).position()))
            {
                meeting = Some(m);
            }
        } else if d > 0.0 {
            search.invalid(from, to);
        }
    }

    // Unidirectional phase: the goal tree's nodes become an equal-weight GMM: all of
    // them (the paper), or the branch from the meeting node to the goal — the way the
    // goal tree found, without its dead ends.
    let switched_at = search.stats.iterations;
    let mut guide_nodes = 0;
    if let (None, Some(met)) = (goal, meeting) {
        let means: Vec<[f64; 2]> = if branch {
            std::iter::successors(Some(met), |&n| {
                Some(goal_tree.parent[n as usize]).filter(|&up| up != NO_PARENT)
            })
            .map(|n| goal_tree.position(n))
            .collect()
        } else {
            goal_tree
                .nodes(gt)
                .iter()
                .map(|&n| goal_tree.position(n))
                .collect()
        };
        guide_nodes = means.len();
        let gmm = Gmm::new(means, sigma);
        while goal.is_none() && search.next_iteration() {
            if search.approach_turn() {
                goal = search.approach_goal(&mut start);
                continue;
            }
            let x = if search.rng.random::<f64>() < share {
                gmm.sample(&mut search.rng)
            } else {
                search.sample()
            };
            if let Some(n) = search.extend(&mut start, x) {
                if search.in_goal(&start.state(n)) {
                    goal = Some(n);
                }
            }
        }
    }

    let met = meeting.is_some();
    search.stats.extras = vec![
        ("trees_met", f64::from(u8::from(met))),
        (
            "switch_iteration",
            if met { switched_at as f64 } else { -1.0 },
        ),
        ("goal_tree_nodes", goal_tree.nodes(gt).len() as f64),
        ("guide_nodes", guide_nodes as f64),
        ("rooted_nodes", start.len() as f64),
    ];
    search.finish(&start, goal, || {
        let mut trees = vec![TreeDump::from_kino(TreeKind::Rooted, &start)];
        trees.extend(TreeDump::from_forest(TreeKind::Goal, &goal_tree));
        trees
    })
}

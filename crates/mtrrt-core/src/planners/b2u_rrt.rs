//! B2U-RRT, the paper's stronger baseline: bidirectional, then unidirectional.
//!
//! While the trees are apart, every sample grows both: the start tree with the
//! control-grid Extend, the goal tree geometrically (straight steps of
//! `goal_tree_step`, footprint-checked). Once a node of one comes within lambda
//! of the other, the goal tree stops and its branch from the meeting node back to
//! the goal becomes the heuristic: with probability `heuristic_probability` a
//! sample is drawn from a Gaussian (sigma_x, sigma_y) around the branch node the
//! start tree should reach next, and the target moves along the branch as the
//! start tree comes within lambda of it. No two-point boundary value problem is
//! solved: the start tree must drive the whole way with Extend.

use super::{Planner, Search};
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::sampling::Gmm;
use crate::tree::{Forest, KinoTree};
use rand::Rng;

/// The bidirectional-to-unidirectional baseline.
pub struct B2uRrt;

impl Planner for B2uRrt {
    fn name(&self) -> &'static str {
        "b2u-rrt"
    }

    fn solve(&self, mut search: Search) -> Outcome {
        let lambda = search.params.connect_radius;
        let limits = search.problem.robot.limits;
        let step = if search.params.goal_tree_step > 0.0 {
            search.params.goal_tree_step
        } else {
            limits.v_max.abs().max(limits.v_min.abs()) * limits.dt
        };
        let mut start = KinoTree::new(search.problem.start);
        let mut goal_tree = Forest::new();
        let (gt, _) = goal_tree.new_tree(search.problem.goal.centre);
        search.stats.nodes += 1; // the goal tree's root
        let mut goal = search.in_goal(&search.problem.start).then_some(0);
        let mut meeting: Option<u32> = None;

        // Bidirectional phase.
        while goal.is_none() && meeting.is_none() && search.next_iteration() {
            let x = search.sample();
            if let Some(n) = search.extend(&mut start, x) {
                if search.in_goal(&start.state(n)) {
                    goal = Some(n);
                    break;
                }
                let p = start.state(n).position();
                if let Some((m, d)) = goal_tree.nearest(p) {
                    if d < lambda {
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
            if d > 0.0 && search.segment_free(from, to) {
                let m = goal_tree.add_node(gt, near, to);
                search.stats.nodes += 1;
                if start.nearest(to).1 < lambda {
                    meeting = Some(m);
                }
            } else if d > 0.0 {
                search.stats.invalid_connections += 1;
            }
        }

        // Unidirectional phase: the goal tree's nodes become an equal-weight GMM.
        let switched_at = search.stats.iterations;
        if let (None, Some(_)) = (goal, meeting) {
            let means: Vec<[f64; 2]> = goal_tree
                .nodes(gt)
                .iter()
                .map(|&n| goal_tree.position(n))
                .collect();
            let gmm = Gmm::new(
                means,
                [search.params.gmm_sigma_x, search.params.gmm_sigma_y],
            );
            while goal.is_none() && search.next_iteration() {
                let x = if search.rng.random::<f64>() < search.params.heuristic_probability {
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

        let goal_nodes = goal_tree.nodes(gt).len() as f64;
        let mut trees = vec![TreeDump::from_kino(TreeKind::Rooted, &start)];
        trees.extend(TreeDump::from_forest(TreeKind::Goal, &goal_tree));
        let extras = vec![
            ("trees_met", f64::from(u8::from(meeting.is_some()))),
            (
                "switch_iteration",
                if meeting.is_some() {
                    switched_at as f64
                } else {
                    -1.0
                },
            ),
            ("goal_tree_nodes", goal_nodes),
            ("rooted_nodes", start.len() as f64),
        ];
        let mut out = search.finish(&start, goal, trees);
        out.stats.extras = extras;
        out
    }
}

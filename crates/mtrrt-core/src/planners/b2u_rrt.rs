//! B2U-RRT, the paper's stronger baseline: bidirectional, then unidirectional.
//!
//! While the trees are apart, every sample grows both: the start tree with the
//! control-grid Extend, the goal tree geometrically (straight steps of `goal_tree_step`,
//! footprint-checked). Once a node of one comes within lambda of the other, the goal tree
//! stops and its nodes become an equal-weight GMM: with probability
//! `heuristic_probability` a sample is drawn from it. With `guide = branch` (the default)
//! only the branch from the meeting node to the goal does, and the trees must meet in
//! sight; the paper uses the whole tree. No two-point boundary value problem is solved:
//! the start tree must drive the whole way.

use super::groups::{Guidance, APPROACH, BUDGETS, EXTEND, GOAL_BIAS, GUIDANCE, STOPPING, ANYTIME, OBJECTIVE};
use super::{PlannerInfo, Search};
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::{Fixed, ParamSpec};
use crate::sampling::Gmm;
use crate::tree::{Forest, KinoTree, NO_PARENT};
use crate::validity::Validity;
use rand::Rng;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "b2u-rrt",
    reference: "MT-RRT paper, Section V baseline (bidirectional-to-unidirectional RRT)",
    summary: "start and goal trees until they meet, then the goal tree guides the start tree",
    groups: &[&BUDGETS, &GOAL_BIAS, &EXTEND, &APPROACH, &GUIDANCE, &STOPPING, &OBJECTIVE, &ANYTIME],
    params: &[
        ParamSpec::length(
            "goal_tree_step",
            "step of the geometric goal tree (0 = v_max dt)",
        ),
        ParamSpec::choice(
            "guide",
            "which goal-tree nodes become the GMM: branch, those from the meeting node to the goal (the trees must meet in sight); tree, all",
            "branch",
            &["branch", "tree"],
        )
        .paper(Fixed::Text("tree")),
        ParamSpec::real(
            "heuristic_probability",
            "share of heuristic samples once the trees have met",
            0.3,
            0.0,
            1.0,
        ),
    ],
    overrides: &[],
    anytime: false,
};

/// The two trees and what the search has found so far.
struct Trees {
    start: KinoTree,
    goal_tree: Forest,
    /// The goal tree's id in `goal_tree`.
    gt: u32,
    lambda: f64,
    step: f64,
    branch: bool,
}

pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let p = search.params;
    let reach = search.model.max_speed() * search.model.dt();
    let guidance = p.group::<Guidance>();
    let share = p.real("heuristic_probability");
    let step = p.real("goal_tree_step");
    let mut goal_tree = Forest::new();
    let (at, heading) = search.goal_pose();
    let (gt, root) = goal_tree.new_tree(at, 0);
    goal_tree.set_root_heading(root, heading);
    search.stats.nodes += 1; // the goal tree's root
    let mut t = Trees {
        start: search.rooted_tree(search.problem.start),
        goal_tree,
        gt,
        lambda: guidance.lambda(reach),
        step: if step > 0.0 { step } else { reach },
        branch: p.text("guide") == "branch",
    };
    let mut goal = search.in_goal(&search.problem.start).then_some(0);
    let mut meeting = None;
    if goal.is_none() {
        (goal, meeting) = t.bidirectional(&mut search);
    }
    let switched_at = search.stats.iterations;
    let mut guide_nodes = 0;
    if let (None, Some(met)) = (goal, meeting) {
        let means = t.guide_means(met);
        guide_nodes = means.len();
        let gmm = Gmm::new(means, guidance.sigma(reach));
        goal = t.unidirectional(&mut search, &gmm, share);
    }
    let met = meeting.is_some();
    search.stats.extras = vec![
        ("trees_met", f64::from(u8::from(met))),
        (
            "switch_iteration",
            if met { switched_at as f64 } else { -1.0 },
        ),
        ("goal_tree_nodes", t.goal_tree.nodes(gt).len() as f64),
        ("guide_nodes", guide_nodes as f64),
        ("rooted_nodes", t.start.len() as f64),
    ];
    search.finish(&t.start, goal, || {
        let mut trees = vec![TreeDump::from_kino(TreeKind::Rooted, &t.start)];
        trees.extend(TreeDump::from_forest(TreeKind::Goal, &t.goal_tree));
        trees
    })
}

impl Trees {
    /// Grows both trees until they meet (the goal-tree node where they did) or the start
    /// tree reaches the goal (its node).
    fn bidirectional<P: Propagator, V: Validity>(
        &mut self,
        search: &mut Search<'_, P, V>,
    ) -> (Option<u32>, Option<u32>) {
        while search.next_iteration() {
            if search.approach_turn() {
                if let Some(g) = search.approach_goal(&mut self.start) {
                    return (Some(g), None);
                }
                continue;
            }
            let x = search.sample();
            if let Some(n) = search.extend(&mut self.start, x) {
                if search.in_goal(&self.start.state(n)) {
                    return (Some(n), None);
                }
                let q = self.start.state(n).position();
                if let Some((m, d)) = self.goal_tree.nearest(q) {
                    if d < self.lambda && self.meet_in_sight(search, q, self.goal_tree.position(m)) {
                        return (None, Some(m));
                    }
                }
            }
            // A multi-step Extend above may have used the node budget up.
            if !search.has_node_room() {
                continue;
            }
            if let Some(m) = self.grow_goal_tree(search, x) {
                return (None, Some(m));
            }
        }
        (None, None)
    }

    /// One straight step of the goal tree toward `x`; the new node if the start tree is
    /// then within lambda of it.
    fn grow_goal_tree<P: Propagator, V: Validity>(
        &mut self,
        search: &mut Search<'_, P, V>,
        x: [f64; 2],
    ) -> Option<u32> {
        let (near, d) = self.goal_tree.nearest(x).expect("the goal tree has its root");
        let from = self.goal_tree.position(near);
        let k = if d > self.step { self.step / d } else { 1.0 };
        let to = [
            from[0] + (x[0] - from[0]) * k,
            from[1] + (x[1] - from[1]) * k,
        ];
        if d <= 0.0 {
            return None;
        }
        if !search.segment_free(from, to) {
            search.invalid(from, to);
            return None;
        }
        let m = self
            .goal_tree
            .add_node(self.gt, near, to, search.stats.iterations);
        search.stats.nodes += 1;
        let (s_near, s_d) = self.start.nearest(to);
        (s_d < self.lambda && self.meet_in_sight(search, to, self.start.state(s_near).position()))
            .then_some(m)
    }

    /// With `guide = branch` the trees must meet in sight, not through a wall.
    fn meet_in_sight<P: Propagator, V: Validity>(
        &self,
        search: &mut Search<'_, P, V>,
        a: [f64; 2],
        b: [f64; 2],
    ) -> bool {
        !self.branch || search.segment_free(a, b)
    }

    /// The GMM's means: the goal tree's nodes (the paper), or the branch from the meeting
    /// node to the goal, the way the goal tree found without its dead ends.
    fn guide_means(&self, met: u32) -> Vec<[f64; 2]> {
        let g = &self.goal_tree;
        if self.branch {
            std::iter::successors(Some(met), |&n| {
                Some(g.parent[n as usize]).filter(|&up| up != NO_PARENT)
            })
            .map(|n| g.position(n))
            .collect()
        } else {
            g.nodes(self.gt).iter().map(|&n| g.position(n)).collect()
        }
    }

    /// The start tree alone, toward GMM samples with probability `share`.
    fn unidirectional<P: Propagator, V: Validity>(
        &mut self,
        search: &mut Search<'_, P, V>,
        gmm: &Gmm,
        share: f64,
    ) -> Option<u32> {
        while search.next_iteration() {
            if search.approach_turn() {
                if let Some(g) = search.approach_goal(&mut self.start) {
                    return Some(g);
                }
                continue;
            }
            let x = if search.rng.random::<f64>() < share {
                gmm.sample(&mut search.rng)
            } else {
                search.sample()
            };
            if let Some(n) = search.extend(&mut self.start, x) {
                if search.in_goal(&self.start.state(n)) {
                    return Some(n);
                }
            }
        }
        None
    }
}

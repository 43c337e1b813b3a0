//! The Connect-Nodes stage (Alg. 4 lines 4–13) and the trees planted before it: a sample
//! extends the rooted tree, joins a heuristic tree, or plants a new one.

use super::Run;
use crate::model::Propagator;
use crate::sampling;
use crate::validity::Validity;

/// Draws per initial tree: in a map that is mostly wall some miss.
const PLANT_TRIES: usize = 32;

impl<P: Propagator, V: Validity> Run<'_, '_, P, V> {
    /// RandomGenerate: with `goal_tree` a heuristic tree at the goal, then `initial_trees`
    /// at random free states. Set-up honours the time limit and Ctrl-C like the search.
    pub(super) fn random_generate(&mut self) {
        let bounds = self.search.problem.world.bounds();
        if self.set.goal_tree {
            let (goal, heading) = self.search.goal_pose();
            let root_near = self.nearest_rooted_if_near(goal);
            let g = self.plant(goal, root_near);
            self.forest.set_root_heading(g, heading);
            self.goal.plant(g, &self.forest);
        }
        for _ in 0..self.set.initial_trees {
            if !self.search.within_budget() || !self.search.has_node_room() {
                return;
            }
            for _ in 0..PLANT_TRIES {
                let p = sampling::uniform(&mut self.search.rng, bounds);
                if self.search.position_free(p, 0.0) {
                    let root_near = self.nearest_rooted_if_near(p);
                    self.plant(p, root_near);
                    break;
                }
            }
        }
    }

    /// Plants a heuristic tree at `p`; `root_near` is the rooted tree's nearest node to
    /// it and its distance if one is within lambda.
    pub(super) fn plant(&mut self, p: [f64; 2], root_near: Option<(u32, f64)>) -> u32 {
        let (_, n) = self.forest.new_tree(p, self.search.stats.iterations);
        self.counts.created += 1;
        self.search.stats.nodes += 1;
        self.detect_from_heuristic(n, root_near);
        n
    }

    /// Connect-Nodes: within `local` of the rooted tree a sample extends it (with
    /// `sight_filter` only in sight of its nearest node, with `sample_gap` mostly not when
    /// it crowds that node); beyond, with `contact = sight`, from its nearest node when in
    /// sight of it. Else it pulls the goal tree toward itself and joins the nearest
    /// heuristic tree within lambda, or plants one. Returns the goal node if one was reached.
    pub(super) fn connect_nodes(&mut self, x: [f64; 2]) -> Option<u32> {
        let nearest = self.nearest_rooted_if_near(x);
        if let Some((near, d)) = nearest {
            if d < self.set.local {
                // As in RRT; handing such samples to the heuristic trees instead makes
                // them denser where the rooted tree already is.
                if self.search.filters_by_sight() && !self.root_sees(near, x) {
                    return None;
                }
                if self.search.crowded(d) {
                    return None;
                }
                // The node to extend is the nearest by the Extend's metric (by pose with
                // the pose `metric`); lambda is a distance by position.
                let near = if self.search.weighs_heading() {
                    self.search.node_to_extend(&self.root, x).0
                } else {
                    near
                };
                return self.extend_root(near, x);
            }
        }
        // Beyond it only in sight of its nearest node, so that a long Extend is not spent
        // against a wall; the Extend starts at that node, the one seen to be in sight.
        if self.set.sight {
            let nearest =
                nearest.or_else(|| self.sight_join_pays().then(|| self.root.nearest(x)));
            if let Some((near, _)) = nearest {
                if self.joins_in_sight(near, x) {
                    return self.extend_root(near, x);
                }
            }
        }
        self.steer_goal_tree(x);
        let root_near = nearest.filter(|&(_, d)| d < self.set.lambda);
        self.add_to_forest(x, root_near);
        None
    }

    /// Adds sample `x` to the nearest heuristic tree within lambda (by a free edge), or
    /// plants a new tree there; nothing when `x` crowds a heuristic node (dense trees add
    /// no guidance, and every new node's contact query scans all nodes within lambda).
    fn add_to_forest(&mut self, x: [f64; 2], root_near: Option<(u32, f64)>) {
        match self.forest.nearest(x) {
            Some((_, d)) if d < self.set.spacing => {}
            Some(_) if !self.search.has_node_room() => {}
            Some((near, d)) if d < self.set.lambda => {
                let from = self.forest.position(near);
                if self.search.segment_free(from, x) {
                    let n = self.add_heuristic(near, x);
                    self.detect_from_heuristic(n, root_near);
                } else {
                    self.search.invalid(from, x);
                    self.counts.invalid_heuristic += 1;
                }
            }
            _ => {
                if self.search.has_node_room() && self.search.position_free(x, 0.0) {
                    self.plant(x, root_near);
                }
            }
        }
    }

    /// A new heuristic node at `p`, joined to `parent` (in its tree) by a free edge.
    pub(super) fn add_heuristic(&mut self, parent: u32, p: [f64; 2]) -> u32 {
        let tree = self.forest.tree_of[parent as usize];
        let n = self
            .forest
            .add_node(tree, parent, p, self.search.stats.iterations);
        self.search.stats.nodes += 1;
        if self.holds_goal(tree) {
            self.goal.add(n, &self.forest);
        }
        n
    }

    /// The rooted tree's nearest node to `p` and its distance, or None when no node is
    /// within `local` of it. Most samples are that far, and the coarse grid says so at a
    /// fraction of a nearest query's cost.
    pub(super) fn nearest_rooted_if_near(&mut self, p: [f64; 2]) -> Option<(u32, f64)> {
        for k in self.marked..self.root.len() {
            self.near_root.mark(self.root.state(k as u32).position());
        }
        self.marked = self.root.len();
        self.near_root.any_near(p).then(|| self.root.nearest(p))
    }

    /// Whether to try a sight join for a sample beyond lambda that the coarse grid placed
    /// far from the rooted tree. Each try costs a full nearest query and a segment check;
    /// in the open many succeed, on a maze almost none, so a share of such samples gets
    /// one, as the `TryGate` sets it.
    fn sight_join_pays(&mut self) -> bool {
        self.join_gate.pays()
    }

    /// A sight join's check (`root_sees`), tallied for `sight_join_pays`.
    fn joins_in_sight(&mut self, near: u32, x: [f64; 2]) -> bool {
        self.counts.sight_joins_tried += 1;
        let free = self.root_sees(near, x);
        self.counts.sight_joins += u64::from(free);
        self.join_gate.record(free);
        free
    }

    /// True when the segment from the rooted node `near` to `x` is free (one collision check).
    fn root_sees(&mut self, near: u32, x: [f64; 2]) -> bool {
        self.search
            .segment_free(self.root.state(near).position(), x)
    }
}

//! How a heuristic tree met by the rooted tree guides it: the paper's fixed budget of
//! Extends toward GMM samples of the tree (`guidance = gmm`, eq. 2–3), or a walk over
//! the tree from the contact that covers its nodes one by one (`guidance = follow`).

use super::Run;
use crate::model::Propagator;
use crate::sampling::Gmm;
use crate::validity::Validity;
use rand::seq::index::sample as sample_indices;
use rustc_hash::FxHashSet;
use std::collections::VecDeque;

/// How guided Extends toward one heuristic node ended.
pub(super) enum Reach {
    /// This new rooted node covers it.
    Covered(u32),
    /// This new rooted node is in the goal.
    Goal(u32),
    /// `stall_after` Extends in a row covered nothing.
    Stalled,
    /// A budget ended.
    OutOfBudget,
}

impl<P: Propagator, V: Validity> Run<'_, '_, P, V> {
    /// The paper's guidance: a fixed budget of Extends toward GMM samples.
    pub(super) fn gmm_guidance(&mut self, tree: u32) -> Option<u32> {
        let gmm = self.heuristic_gmm(tree);
        for _ in 0..self.set.guided_extensions {
            if !self.search.next_iteration() {
                break;
            }
            self.counts.guided += 1;
            let x = gmm.sample(&mut self.search.rng);
            let (near, _) = self.search.node_to_extend(&self.root, x);
            if let Some(goal) = self.extend_root(near, x) {
                return Some(goal);
            }
        }
        None
    }

    /// HeuristicState's distribution: kappa nodes of `tree`, drawn at random, as
    /// equal-weight components.
    fn heuristic_gmm(&mut self, tree: u32) -> Gmm {
        let nodes = self.forest.nodes(tree);
        let kappa = match self.set.gmm_nodes {
            0 => nodes.len(),
            k => k.min(nodes.len()),
        };
        let means = sample_indices(&mut self.search.rng, nodes.len(), kappa)
            .into_iter()
            .map(|i| self.forest.position(nodes[i]))
            .collect();
        Gmm::new(means, self.set.sigma)
    }

    /// Follows the heuristic tree from the contact, node by node in breadth-first
    /// order (a walk that visits only as far as the rooted tree gets), until every node
    /// is covered or the rooted tree stalls. The tree that holds the goal node is
    /// followed along its path to the goal only (`follow_goal_route`).
    ///
    /// Extends toward a node alternate between two starts. The first is the rooted
    /// tree's nearest node, as in the paper's Extend; on a map of walls it often lies
    /// behind one. The second is an anchor: the node that covered the target's parent
    /// (the contact's rooted node for the first target), moved to each new node that
    /// gets nearer. The heuristic edge from the parent is free, so the anchor is on the
    /// right side of the walls. A node that stalls is skipped, with the branch beyond
    /// it; the walk goes on with the rest.
    pub(super) fn follow_tree(&mut self, contact: u32, rooted: u32) -> Option<u32> {
        let tree = self.forest.tree_of[contact as usize];
        if let Some(g) = self
            .goal
            .node
            .filter(|&g| self.forest.tree_of[g as usize] == tree)
        {
            return self.follow_goal_route(contact, g, rooted);
        }
        let mut stalled = 0;
        let mut seen: FxHashSet<u32> = FxHashSet::default();
        let mut queue = VecDeque::from([(contact, rooted)]);
        seen.insert(contact);
        while let Some((target, anchor)) = queue.pop_front() {
            let covering = match self.cover_node(target, anchor, &mut stalled) {
                Reach::Covered(n) => n,
                Reach::Goal(goal) => return Some(goal),
                Reach::OutOfBudget => return None,
                Reach::Stalled => continue,
            };
            for m in self.forest.neighbours(target) {
                if seen.insert(m) {
                    queue.push_back((m, covering));
                }
            }
        }
        None
    }

    /// Covers heuristic node `target`: at once if a rooted node is within `cover`, else
    /// by `reach_target` from `anchor`, alternating with the nearest. After a stall the
    /// count starts again for the next node.
    pub(super) fn cover_node(&mut self, target: u32, anchor: u32, stalled: &mut u64) -> Reach {
        let t = self.forest.position(target);
        if let Some(n) = self.covering(t) {
            self.counts.covered += 1;
            return Reach::Covered(n);
        }
        let reach = self.reach_target(t, anchor, stalled, true);
        if matches!(reach, Reach::Stalled) {
            *stalled = 0;
        }
        reach
    }

    /// The rooted tree's nearest node to `t` if it is within `cover` of it.
    pub(super) fn covering(&self, t: [f64; 2]) -> Option<u32> {
        let (n, d) = self.root.nearest(t);
        (d <= self.set.cover).then_some(n)
    }

    /// Guided Extends toward heuristic node position `t` until a new rooted node lands
    /// within `cover` of it: from the `anchor` (moved to each new node that gets nearer
    /// `t`), alternating with the rooted tree's nearest node to the sample if `alternate`.
    pub(super) fn reach_target(
        &mut self,
        t: [f64; 2],
        mut anchor: u32,
        stalled: &mut u64,
        alternate: bool,
    ) -> Reach {
        let (cover, sigma, stall_after) = (self.set.cover, self.set.sigma, self.set.stall_after);
        let dist = |p: [f64; 2]| ((p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2)).sqrt();
        let mut anchor_d = dist(self.root.state(anchor).position());
        // Without `alternate`, every Extend starts at the anchor.
        let mut from_anchor = !alternate;
        loop {
            if *stalled >= stall_after {
                return Reach::Stalled;
            }
            if !self.search.next_iteration() {
                return Reach::OutOfBudget;
            }
            self.counts.guided += 1;
            let x = Gmm::new(vec![t], sigma).sample(&mut self.search.rng);
            let near = if from_anchor {
                anchor
            } else {
                self.search.node_to_extend(&self.root, x).0
            };
            let before = self.root.len();
            if let Some(goal) = self.extend_root(near, x) {
                return Reach::Goal(goal);
            }
            if self.root.len() > before {
                let q = (self.root.len() - 1) as u32;
                let d = dist(self.root.state(q).position());
                if d <= cover {
                    self.counts.covered += 1;
                    *stalled = 0;
                    return Reach::Covered(q);
                }
                if from_anchor && d < anchor_d {
                    (anchor, anchor_d) = (q, d);
                }
            }
            if alternate {
                from_anchor = !from_anchor;
            }
            *stalled += 1;
        }
    }
}

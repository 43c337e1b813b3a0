//! C_Tree, incremental: each new node is checked against the other trees (radius lambda)
//! and contacts queue up; and the Connect-Trees stage (Alg. 4 lines 14–27) that handles
//! them: two heuristic trees merge, a heuristic tree met by the rooted tree guides it.

use super::guidance::Reach;
use super::{Contact, Run};
use crate::model::Propagator;
use crate::validity::Validity;

impl<P: Propagator, V: Validity> Run<'_, '_, P, V> {
    /// Extends the rooted tree from `near` toward `x` and queues the new node's contacts
    /// with the nearest node of each heuristic tree within lambda; returns the node if it
    /// reached the goal.
    pub(super) fn extend_root(&mut self, near: u32, x: [f64; 2]) -> Option<u32> {
        let n = self.search.extend_from(&mut self.root, near, x)?;
        if self.search.in_goal(&self.root.state(n)) {
            return Some(n);
        }
        if self.forest.live_trees() == 0 {
            return None;
        }
        let p = self.root.state(n).position();
        self.sight_of_goal(n, p);
        for (m, _) in self.forest.nearest_per_tree(p, self.set.lambda, None) {
            if self.in_contact(p, self.forest.position(m)) {
                self.contacts.push_back(Contact::Rooted {
                    heuristic: m,
                    rooted: n,
                });
            }
        }
        None
    }

    /// With `goal_tree`: a new rooted node closer to the goal centre than any before
    /// starts a run for the goal when it sees it, at any distance (one segment check per
    /// record). A record behind a wall still counts, so a later node in sight but farther
    /// away does not check: that keeps the checks few. At most one run is queued or under
    /// way at a time.
    fn sight_of_goal(&mut self, n: u32, p: [f64; 2]) {
        if !(self.set.goal_tree && self.set.sight) {
            return;
        }
        let q = self.search.goal_pose().0;
        let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        if d >= self.goal.best {
            return;
        }
        self.goal.best = d;
        if !self.goal.run_queued && d >= self.set.lambda && self.search.segment_free(p, q) {
            self.goal.run_queued = true;
            self.contacts.push_back(Contact::GoalInSight { rooted: n });
        }
    }

    /// True when a contact between points a and b counts (with `contact = sight`, only
    /// when the segment between them is free).
    fn in_contact(&mut self, a: [f64; 2], b: [f64; 2]) -> bool {
        if !self.set.sight || self.search.segment_free(a, b) {
            return true;
        }
        self.counts.blocked_contacts += 1;
        false
    }

    /// C_Tree for a new heuristic-tree node: against the rooted tree and the other heuristic
    /// trees. `root_near`: the rooted tree's nearest node to it and its distance if one is
    /// within lambda, which the caller has already looked up (the rooted tree has not grown
    /// since).
    pub(super) fn detect_from_heuristic(&mut self, n: u32, root_near: Option<(u32, f64)>) {
        let p = self.forest.position(n);
        if let Some((r, d)) = root_near {
            if d < self.set.lambda && self.in_contact(self.root.state(r).position(), p) {
                self.contacts.push_back(Contact::Rooted {
                    heuristic: n,
                    rooted: r,
                });
                return;
            }
        }
        let own = self.forest.tree_of[n as usize];
        for (m, _) in self.forest.nearest_per_tree(p, self.set.lambda, Some(own)) {
            self.contacts.push_back(Contact::Heuristic { a: n, b: m });
        }
    }

    /// Connect-Trees: handles one contact; returns the goal node if one was reached.
    pub(super) fn connect_trees(&mut self, c: Contact) -> Option<u32> {
        match c {
            Contact::Rooted { heuristic, rooted } => self.guide_root(heuristic, rooted),
            Contact::GoalInSight { rooted } => {
                // Guided Extends toward samples around the goal, all from the node that
                // sees it (moved along as the run gets nearer). New records during the
                // run queue no further runs.
                let t = self.search.goal_pose().0;
                let reach = self.reach_target(t, rooted, &mut 0, false);
                self.goal.run_queued = false;
                match reach {
                    Reach::Goal(goal) => Some(goal),
                    _ => None,
                }
            }
            Contact::Heuristic { a, b } => {
                self.merge_trees(a, b);
                None
            }
        }
    }

    /// The heuristic tree of node `heuristic` guides the rooted tree from its node
    /// `rooted`, then it is deleted, but for the goal tree while part of its route is left.
    fn guide_root(&mut self, heuristic: u32, rooted: u32) -> Option<u32> {
        let tree = self.forest.tree_of[heuristic as usize];
        if !self.forest.is_alive(tree) {
            return None;
        }
        let holds_goal = self.holds_goal(tree);
        let goal = if self.set.follow {
            self.follow_tree(heuristic, rooted)
        } else {
            self.gmm_guidance(tree)
        };
        // The rest of the route to the goal stays for the next contact to take up.
        if goal.is_none() && holds_goal && self.set.follow && self.route.pending {
            return None;
        }
        self.forest.remove_tree(tree);
        if holds_goal {
            self.goal.remove();
        }
        self.counts.consumed += 1;
        goal
    }

    /// Two heuristic trees in contact are joined by the edge between the two close nodes
    /// if it is free, the smaller merged into the larger; a blocked pair is not tried again.
    fn merge_trees(&mut self, a: u32, b: u32) {
        let (ta, tb) = (
            self.forest.tree_of[a as usize],
            self.forest.tree_of[b as usize],
        );
        if ta == tb || !self.forest.is_alive(ta) || !self.forest.is_alive(tb) {
            return;
        }
        let key = (a.min(b), a.max(b));
        if self.blocked.contains(&key) {
            return;
        }
        let (pa, pb) = (self.forest.position(a), self.forest.position(b));
        if !self.search.segment_free(pa, pb) {
            self.blocked.insert(key);
            self.search.invalid(pa, pb);
            self.counts.invalid_heuristic += 1;
            return;
        }
        if self.holds_goal(ta) || self.holds_goal(tb) {
            let other = if self.holds_goal(ta) { tb } else { ta };
            for &m in self.forest.nodes(other) {
                self.goal.add(m, &self.forest);
            }
        }
        self.forest.merge(a, b);
        self.counts.merged += 1;
    }
}

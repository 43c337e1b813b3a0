//! The goal tree (`goal_tree = on`): a heuristic tree planted at the goal that grows toward
//! far samples as a geometric RRT from the goal would, and whose path to the goal the
//! rooted tree walks once it meets the tree. The walk stops at a node it cannot cover
//! and a later contact takes it up from there once the rooted tree has come within reach
//! of that node; meanwhile a share of the iterations work at that node.

use super::gate::TryGate;
use super::guidance::Reach;
use super::Run;
use crate::model::Propagator;
use crate::sampling::Gmm;
use crate::tree::{Forest, PointIndex};
use crate::validity::Validity;
use rand::Rng;
use rustc_hash::{FxHashMap, FxHashSet};

/// While the walk to the goal is stalled at a node, this share of the sampling
/// iterations extend the rooted tree toward samples around that node.
const STALL_BIAS: f64 = 0.3;

/// Iterations of the stall bias at one stalled node, in units of `stall_after`, before the
/// walk gives it up and passes over it (a corner the robot can never come within a step
/// of would otherwise hold the route, and a share of the iterations, for good; fewer
/// gives a maze's corners up too soon).
const STALL_TURNS: u64 = 160;

/// The goal tree while it lives, and the rooted tree's approach to the goal.
pub(super) struct GoalTree {
    /// The heuristic node planted at the goal.
    pub node: Option<u32>,
    /// The positions of the goal tree's nodes (with the trees merged into it).
    pub index: PointIndex,
    /// Which samples get a goal steer (`steer_goal_tree`).
    steer_gate: TryGate,
    /// The rooted tree's closest approach to the goal centre so far.
    pub best: f64,
    /// A run for the goal is queued or under way (`Contact::GoalInSight`).
    pub run_queued: bool,
}

impl GoalTree {
    pub(super) fn new() -> Self {
        GoalTree {
            node: None,
            index: PointIndex::new(),
            steer_gate: TryGate::new(),
            best: f64::INFINITY,
            run_queued: false,
        }
    }

    /// The goal tree is planted: node `g` of the forest.
    pub(super) fn plant(&mut self, g: u32, forest: &Forest) {
        self.node = Some(g);
        self.add(g, forest);
    }

    /// Forest node `n` joins the goal tree.
    pub(super) fn add(&mut self, n: u32, forest: &Forest) {
        self.index.insert(n, |m| forest.position(m));
    }

    /// The goal tree was deleted.
    pub(super) fn remove(&mut self) {
        self.node = None;
        self.index = PointIndex::new();
    }
}

/// The memory of the walks along the goal tree's route.
#[derive(Default)]
pub(super) struct Route {
    /// Heuristic nodes covered, with the rooted node that covered them.
    covered: FxHashMap<u32, u32>,
    /// Nodes a walk stalled at.
    stalled: FxHashSet<u32>,
    /// Nodes given up on (passed over, see `extend_toward_stall`).
    passed: FxHashSet<u32>,
    /// Iterations a walk that covered nothing makes the next one wait, and the iteration
    /// before which the next one waits.
    backoff: u64,
    retry_at: u64,
    /// The last walk left part of the route to walk (it stopped at a stalled node, or
    /// waits out the back-off): only then does the goal tree outlive the walk.
    pub pending: bool,
    /// The node the walk last stalled at, until a rooted node comes within `cover` of it,
    /// and the iterations the stall bias has spent at it.
    stalled_at: Option<u32>,
    stall_turns: u64,
}

impl<P: Propagator, V: Validity> Run<'_, '_, P, V> {
    /// True when `tree` is the live tree that holds the goal node.
    pub(super) fn holds_goal(&self, tree: u32) -> bool {
        self.goal.node.map(|g| self.forest.tree_of[g as usize]) == Some(tree)
    }

    /// Grows the goal tree one lambda from its nearest node toward `x`, when `x` lies
    /// beyond lambda of it, the new node keeps the spacing and the edge is free. The goal
    /// tree then spreads through the free space at a segment check a sample, and the
    /// rooted tree meets it sooner. In narrow corridors a lambda-long edge is nearly
    /// always blocked, so the tries are rationed by their success rate (`TryGate`),
    /// before the nearest query they save.
    pub(super) fn steer_goal_tree(&mut self, x: [f64; 2]) {
        if self.goal.node.is_none() || !self.search.has_node_room() || !self.goal.steer_gate.pays()
        {
            return;
        }
        let Some((d2, site)) = self.goal.index.nearest_site(x) else {
            return;
        };
        let d = d2.sqrt();
        let lambda = self.set.lambda;
        if d <= lambda {
            return;
        }
        let near = self.goal.index.site_head(site);
        debug_assert!(self.holds_goal(self.forest.tree_of[near as usize]));
        let from = self.forest.position(near);
        let k = lambda / d;
        let y = [from[0] + k * (x[0] - from[0]), from[1] + k * (x[1] - from[1])];
        if matches!(self.forest.nearest(y), Some((_, e)) if e < self.set.spacing) {
            return;
        }
        let free = self.search.segment_free(from, y);
        self.counts.goal_steers_tried += 1;
        self.goal.steer_gate.record(free);
        if !free {
            self.search.invalid(from, y);
            self.counts.invalid_heuristic += 1;
            return;
        }
        let n = self.add_heuristic(near, y);
        self.counts.goal_steers += 1;
        let root_near = self.nearest_rooted_if_near(y).filter(|&(_, e)| e < lambda);
        self.detect_from_heuristic(n, root_near);
    }

    /// Follows the goal tree's path from `contact` to the goal node `g`. A walk that
    /// covers no new node makes the next one wait, twice as long each time (from
    /// `stall_after` iterations): on a maze the rooted tree touches the goal tree again and
    /// again behind the same corner, and every walk would spend `stall_after` Extends there.
    pub(super) fn follow_goal_route(&mut self, contact: u32, g: u32, rooted: u32) -> Option<u32> {
        if self.search.stats.iterations < self.route.retry_at {
            self.route.pending = true;
            return None;
        }
        let route = self.forest.path(contact, g);
        let known = self.route.covered.len();
        let goal = self.follow_route(&route, rooted);
        if goal.is_none() {
            if self.route.covered.len() > known {
                self.route.backoff = 0;
            } else {
                self.route.backoff = (2 * self.route.backoff).max(self.set.stall_after);
                self.route.retry_at = self.search.stats.iterations + self.route.backoff;
            }
        }
        goal
    }

    /// Follows the heuristic nodes of `route` in order from `anchor`, stopping at a node
    /// that stalls (on a maze the next node is round the corner that stalled it). Nodes
    /// covered before are passed at once, from the rooted node that covered them; a node
    /// that stalled before lets the walk on only once a rooted node has come within reach
    /// of it.
    fn follow_route(&mut self, route: &[u32], mut anchor: u32) -> Option<u32> {
        let mut stalled = 0;
        self.route.pending = false;
        let mut at = 0;
        while at < route.len() {
            let target = route[at];
            at += 1;
            if let Some(&n) = self.route.covered.get(&target) {
                anchor = n;
                continue;
            }
            if self.route.passed.contains(&target) {
                continue;
            }
            if self.route.stalled.contains(&target) {
                // The stall bias stays at the node that stalled a walk last.
                let Some(n) = self.covering(self.forest.position(target)) else {
                    self.route.pending = true;
                    return None;
                };
                self.counts.covered += 1;
                self.route.covered.insert(target, n);
                anchor = n;
                continue;
            }
            match self.cover_node(target, anchor, &mut stalled) {
                Reach::Covered(n) => {
                    self.route.covered.insert(target, n);
                    anchor = n;
                }
                Reach::Goal(goal) => return Some(goal),
                Reach::OutOfBudget => return None,
                Reach::Stalled => {
                    self.route.stalled.insert(target);
                    self.stall_at(target);
                    return None;
                }
            }
        }
        None
    }

    /// True (with probability `STALL_BIAS`) when the walk to the goal is stalled and this
    /// iteration should work at the node it stalled at. No random number is drawn while
    /// nothing is stalled, so runs that never stall are the same as without it.
    pub(super) fn stall_turn(&mut self) -> bool {
        self.route.stalled_at.is_some() && self.search.rng.random::<f64>() < STALL_BIAS
    }

    /// An Extend of the rooted tree from its nearest node toward a sample around the node
    /// the walk to the goal stalled at. The walk's own Extends (from the anchor, then the
    /// nearest, toward that node) have failed `stall_after` times; samples spread over a
    /// step around it come at the corner from the sides, as uniform samples would, but
    /// here and not all over the map. Returns the goal node if one was reached.
    pub(super) fn extend_toward_stall(&mut self) -> Option<u32> {
        let node = self.route.stalled_at?;
        let t = self.forest.position(node);
        let spread = self.set.cover;
        let x = Gmm::new(vec![t], [spread, spread]).sample(&mut self.search.rng);
        let (near, _) = self.search.node_to_extend(&self.root, x);
        let goal = self.extend_root(near, x);
        let covered = self.covering(t).is_some();
        let r = &mut self.route;
        r.stall_turns += 1;
        if covered {
            r.stalled_at = None;
        } else if r.stall_turns >= STALL_TURNS * self.set.stall_after {
            // Given up: the next walk passes over it, at once.
            r.stalled.remove(&node);
            r.passed.insert(node);
            r.stalled_at = None;
            r.retry_at = 0;
            r.backoff = 0;
        }
        goal
    }

    /// Marks `node` as the one the walk to the goal is stalled at.
    fn stall_at(&mut self, node: u32) {
        if self.route.stalled_at != Some(node) {
            self.route.stalled_at = Some(node);
            self.route.stall_turns = 0;
        }
        self.route.pending = true;
    }
}

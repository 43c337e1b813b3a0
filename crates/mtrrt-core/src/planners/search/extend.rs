//! The control-grid Extend of a rooted tree (paper Alg. 2) with the choices around it:
//! which node is extended, which samples are dropped, how many steps one Extend takes,
//! and the braking filter on every new state.

use super::Search;
use crate::braking::{brakes_safely, braking_into};
use crate::extend::cheapest;
use crate::model::Propagator;
use crate::robot::State;
use crate::tree::KinoTree;
use crate::validity::Validity;
use rand::Rng;

/// The share of crowded samples (`sample_gap`) that still extend their nearest node: with
/// none, a node pressed into a corner gets no new states near it.
const CROWDED_KEEP: f64 = 0.2;

impl<P: Propagator, V: Validity> Search<'_, P, V> {
    /// True when a sample extends its nearest node only in sight of it (`sight_filter`,
    /// for a disk robot under the position metric).
    pub fn filters_by_sight(&self) -> bool {
        self.extender.sight_filter
    }

    /// True (four times in five) when a sample `d` from its nearest node (by position)
    /// lies where the tree already is (`sample_gap`), so that it is dropped without an
    /// Extend: on a corridor maze most uniform samples land inside the covered corridor,
    /// and their Extends only make the tree denser, which draws the next samples nearer
    /// still. A random number is drawn only for a crowded sample.
    pub fn crowded(&mut self, d: f64) -> bool {
        d < self.extender.sample_gap && self.rng.random::<f64>() >= CROWDED_KEEP
    }

    /// True when the node to extend is chosen by pose (`metric`).
    pub fn weighs_heading(&self) -> bool {
        self.extender.heading_rho > 0.0
    }

    /// The node of `tree` to extend toward `target`, with its distance by position: the
    /// nearest by position (the paper), or for a tree with a pose index the nearest by
    /// pose to `target` with a heading drawn uniformly (a sample's heading is what pulls a
    /// box toward fitting a door).
    pub fn node_to_extend(&mut self, tree: &KinoTree, target: [f64; 2]) -> (u32, f64) {
        if tree.has_pose_index() {
            let theta = self
                .rng
                .random_range(-std::f64::consts::PI..std::f64::consts::PI);
            return tree.nearest_pose(target, theta);
        }
        tree.nearest(target)
    }

    /// Alg. 2: extends the rooted `tree` from the node nearest `target`; None without an
    /// Extend when, with `sight_filter`, that node does not see `target`, or when `target`
    /// is crowded (`sample_gap`).
    pub fn extend(&mut self, tree: &mut KinoTree, target: [f64; 2]) -> Option<u32> {
        let (near, d) = if self.filters_by_sight() {
            tree.nearest_if(target, |q| self.segment_free(q, target))?
        } else {
            self.node_to_extend(tree, target)
        };
        if self.crowded(d) {
            return None;
        }
        self.extend_from(tree, near, target)
    }

    /// Alg. 2 from node `near_id`: the cheapest control, if its arc is free.
    pub fn extend_from(
        &mut self,
        tree: &mut KinoTree,
        near_id: u32,
        target: [f64; 2],
    ) -> Option<u32> {
        let near = tree.state(near_id);
        self.stats.extend_calls += 1;
        let first = self.cheapest_from(&near, target);
        // A step past an anytime restart's bound fails the node as a collision would,
        // so that a node that can only lead past it retires.
        let pruned = !self.within_bound(tree, near_id, &near, &first);
        self.stats.collision_checks += u64::from(!pruned);
        if !pruned && self.admissible(&near, &first) {
            return Some(self.grow(tree, near_id, first, target));
        }
        if !pruned {
            self.stats.rooted_invalid += 1;
            self.invalid(near.position(), first.position());
        }
        let f = &mut tree.failures[near_id as usize];
        *f = f.saturating_add(1);
        let retire_after = self.extender.retire_after;
        if retire_after > 0 && *f >= retire_after {
            tree.retire(near_id);
        }
        None
    }

    /// The cheapest candidate from `near` toward `target`.
    fn cheapest_from(&mut self, near: &State, target: [f64; 2]) -> State {
        let ex = &mut self.extender;
        cheapest(
            &self.model,
            &mut ex.grid,
            &mut self.rng,
            near,
            target,
            &ex.weights,
        )
    }

    /// The step from `from` to `to` is free and (with `stoppable`) `to` can brake to rest
    /// without collision.
    pub(super) fn admissible(&mut self, from: &State, to: &State) -> bool {
        self.valid.arc_free(from, to, self.model.dt())
            && (!self.stopping.stoppable
                || brakes_safely(
                    &self.model,
                    &self.valid,
                    to,
                    &mut self.braking,
                    &mut self.stats.collision_checks,
                ))
    }

    /// With `brake_to_goal`: when braking `s` to rest passes through the goal region,
    /// the number of braking states up to the first in it (left in `self.braking`).
    pub(super) fn braking_into_goal(&mut self, s: &State) -> Option<usize> {
        if !self.stopping.brake_to_goal {
            return None;
        }
        braking_into(
            &self.model,
            &self.valid,
            &self.problem.goal,
            s,
            &mut self.braking,
            &mut self.stats.collision_checks,
        )
    }

    /// `n` if it is in the goal, else the end of its braking chain when that reaches
    /// the goal (the chain joins `tree`).
    fn goal_from(&mut self, tree: &mut KinoTree, n: u32) -> Option<u32> {
        let s = tree.state(n);
        if self.in_goal(&s) {
            return Some(n);
        }
        let k = self.braking_into_goal(&s)?;
        if k > self.node_room() {
            return None;
        }
        let chain = std::mem::take(&mut self.braking);
        let mut at = n;
        for st in &chain[..k] {
            at = self.add_node(tree, *st, at);
        }
        self.braking = chain;
        Some(at)
    }

    /// Adds `first` under `parent`, then keeps stepping toward `target` with the
    /// cheapest control (up to `extend_steps` steps in all) while each step gets
    /// closer and stays admissible. Returns the goal node once one is reached, else the
    /// last node.
    fn grow(&mut self, tree: &mut KinoTree, parent: u32, first: State, target: [f64; 2]) -> u32 {
        let mut at = self.add_node(tree, first, parent);
        if let Some(g) = self.goal_from(tree, at) {
            return g;
        }
        let gap = |p: &State| ((p.x - target[0]).powi(2) + (p.y - target[1]).powi(2)).sqrt();
        for _ in 1..self.extender.steps {
            if !self.step_within_budget() {
                break;
            }
            let s = tree.state(at);
            let next = self.cheapest_from(&s, target);
            if gap(&next) >= gap(&s) || self.node_room() == 0 {
                break;
            }
            self.stats.collision_checks += 1;
            if !self.within_bound(tree, at, &s, &next) || !self.admissible(&s, &next) {
                break;
            }
            at = self.add_node(tree, next, at);
            if let Some(g) = self.goal_from(tree, at) {
                return g;
            }
        }
        at
    }
}

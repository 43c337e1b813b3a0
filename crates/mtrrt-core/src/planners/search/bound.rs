//! The cost bound of an anytime restart (`planners::anytime`): samples are drawn only
//! where a path through them could still beat the best cost (informed sampling, as in
//! Informed RRT*), and the rooted tree keeps only states whose cost-to-come plus a lower
//! bound of the cost to the goal is below it.

use super::Search;
use crate::cost::{Cost, Objective};
use crate::model::Propagator;
use crate::robot::State;
use crate::sampling::{self, Ellipse};
use crate::tree::KinoTree;
use crate::validity::Validity;

/// Tries of the rejection sampler before a sample is taken as it is.
const TRIES: usize = 64;

/// A restart's bound: the best cost so far and how to bound costs below.
pub(super) struct CostBound {
    cost: Cost,
    best: f64,
    max_speed: f64,
    /// Where samples may help: the ellipse of the best cost's distance budget, when it is
    /// smaller than the map (else uniform samples are filtered).
    ellipse: Option<Ellipse>,
    /// Cost-to-come of the rooted tree's nodes, by index. A node that joined the tree
    /// other than through `add_node` (MT-RRT's merged trees) gets the lower bound of its
    /// cost from the start instead.
    come: Vec<f64>,
}

impl CostBound {
    /// The distance a path costing `cost` can cover at most.
    fn reach_of(&self, cost: f64) -> f64 {
        match self.cost.objective {
            Objective::Duration => cost * self.max_speed,
            Objective::Length => cost,
        }
    }
}

impl<P: Propagator, V: Validity> Search<'_, P, V> {
    /// This search with the cost bound `best` under its objective: see the module doc.
    pub fn bounded(mut self, best: f64) -> Self {
        let cost = self.cost;
        let max_speed = self.model.max_speed();
        let mut bound = CostBound {
            cost,
            best,
            max_speed,
            ellipse: None,
            come: vec![0.0],
        };
        let goal = &self.problem.goal;
        let sum = bound.reach_of(best) + goal.radius;
        let b = self.problem.world.bounds();
        let map_area = (b[2] - b[0]) * (b[3] - b[1]);
        bound.ellipse = Ellipse::new(self.problem.start.position(), goal.centre, sum)
            .filter(|e| e.area() < map_area);
        self.bound = Some(bound);
        self
    }

    /// A lower bound of the cost from `p` into the goal disk.
    fn cost_to_goal(&self, bound: &CostBound, p: [f64; 2]) -> f64 {
        bound
            .cost
            .lower_bound(self.problem.goal.distance(p), bound.max_speed)
    }

    /// True when a path through `p` may beat the bound (always, without one).
    fn informed(&self, p: [f64; 2]) -> bool {
        let Some(bound) = &self.bound else {
            return true;
        };
        let s = self.problem.start.position();
        let from_start = bound
            .cost
            .lower_bound((p[0] - s[0]).hypot(p[1] - s[1]), bound.max_speed);
        from_start + self.cost_to_goal(bound, p) < bound.best
    }

    /// A uniform sample of the map, inside the bound's ellipse when it has one, that is
    /// informed and (when `free`) where the robot's centre fits; the last one drawn after
    /// `TRIES` (a map that is nearly all wall still gets samples).
    pub(super) fn informed_sample(&mut self, free: impl Fn(&[f64; 2]) -> bool) -> [f64; 2] {
        let b = self.problem.world.bounds();
        let inside = |p: &[f64; 2]| p[0] >= b[0] && p[0] < b[2] && p[1] >= b[1] && p[1] < b[3];
        let ellipse = self.bound.as_ref().and_then(|c| c.ellipse);
        let mut p = [0.0; 2];
        for _ in 0..TRIES {
            p = match &ellipse {
                Some(e) => e.sample(&mut self.rng),
                None => sampling::uniform(&mut self.rng, b),
            };
            if inside(&p) && free(&p) && self.informed(p) {
                return p;
            }
        }
        if !inside(&p) {
            p = sampling::uniform(&mut self.rng, b);
        }
        p
    }

    /// True when `to`, reached from node `parent` (state `from`) of the rooted `tree`,
    /// may still lead to a solution cheaper than the bound (always, without one).
    pub(super) fn within_bound(
        &mut self,
        tree: &KinoTree,
        parent: u32,
        from: &State,
        to: &State,
    ) -> bool {
        let Some(come) = self.cost_to_come(tree, parent) else {
            return true;
        };
        let dt = self.model.dt();
        let bound = self.bound.as_ref().expect("cost_to_come needs a bound");
        come + bound.cost.edge(from, to, dt) + self.cost_to_goal(bound, to.position()) < bound.best
    }

    /// The cost-to-come of node `n` of the rooted `tree`, filling in the nodes that
    /// joined it since; None without a bound.
    fn cost_to_come(&mut self, tree: &KinoTree, n: u32) -> Option<f64> {
        let start = self.problem.start.position();
        let bound = self.bound.as_mut()?;
        let (cost, speed) = (bound.cost, bound.max_speed);
        let known = bound.come.len();
        bound.come.extend((known..=n as usize).map(|i| {
            let p = tree.state(i as u32).position();
            cost.lower_bound((p[0] - start[0]).hypot(p[1] - start[1]), speed)
        }));
        Some(bound.come[n as usize])
    }

    /// Records the cost-to-come of node `n`, just added under `parent`.
    pub(super) fn note_cost_to_come(&mut self, tree: &KinoTree, parent: u32, n: u32) {
        let Some(come) = self.cost_to_come(tree, parent) else {
            return;
        };
        if n > 0 {
            self.cost_to_come(tree, n - 1); // the nodes that joined in between
        }
        let dt = self.model.dt();
        let bound = self.bound.as_mut().expect("cost_to_come needs a bound");
        let edge = bound.cost.edge(&tree.state(parent), &tree.state(n), dt);
        debug_assert_eq!(bound.come.len(), n as usize);
        bound.come.push(come + edge);
    }
}

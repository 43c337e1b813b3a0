//! RRT with the control-grid Extend (paper Alg. 1).

use super::{Planner, Search};
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::tree::KinoTree;

/// The paper's RRT baseline.
pub struct Rrt;

impl Planner for Rrt {
    fn name(&self) -> &'static str {
        "rrt"
    }

    fn solve(&self, mut search: Search) -> Outcome {
        let mut tree = KinoTree::new(search.problem.start);
        let mut goal = search.in_goal(&search.problem.start).then_some(0);
        while goal.is_none() && search.next_iteration() {
            let target = search.sample();
            if let Some(n) = search.extend(&mut tree, target) {
                if search.in_goal(&tree.state(n)) {
                    goal = Some(n);
                }
            }
        }
        let trees = vec![TreeDump::from_kino(TreeKind::Rooted, &tree)];
        search.finish(&tree, goal, trees)
    }
}

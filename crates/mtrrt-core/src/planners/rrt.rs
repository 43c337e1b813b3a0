//! RRT with the control-grid Extend (paper Alg. 1).

use super::groups::{APPROACH, BUDGETS, EXTEND, GOAL_BIAS, STOPPING, ANYTIME, OBJECTIVE};
use super::{PlannerInfo, Search};
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::validity::Validity;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "rrt",
    reference: "MT-RRT paper, Alg. 1 (RRT with the control-grid Extend and Cost, Alg. 2-3)",
    summary: "one tree from the start, extended toward uniform samples",
    groups: &[&BUDGETS, &GOAL_BIAS, &EXTEND, &APPROACH, &STOPPING, &OBJECTIVE, &ANYTIME],
    params: &[],
    overrides: &[],
    anytime: false,
};

pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let mut tree = search.rooted_tree(search.problem.start);
    let mut goal = search.in_goal(&search.problem.start).then_some(0);
    while goal.is_none() && search.next_iteration() {
        if search.approach_turn() {
            goal = search.approach_goal(&mut tree);
            continue;
        }
        let target = search.sample();
        if let Some(n) = search.extend(&mut tree, target) {
            if search.in_goal(&tree.state(n)) {
                goal = Some(n);
            }
        }
    }
    search.finish(&tree, goal, || {
        vec![TreeDump::from_kino(TreeKind::Rooted, &tree)]
    })
}

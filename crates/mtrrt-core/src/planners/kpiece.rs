//! KPIECE1 (Şucan & Kavraki, "Kinodynamic motion planning by interior-exterior
//! cell exploration", WAFR 2008 / IEEE T-RO 2012), with OMPL's control-based
//! reading of it and a projection onto (x, y).
//!
//! The projection's grid of `cell_size` cells holds the tree's motions. Each
//! iteration selects a cell: an exterior one (fewer than 4 neighbours) with
//! probability `border_fraction`, else an interior one, the one of highest
//! importance score / ((neighbours + 1) · coverage · selections) in its class; then a
//! motion in it, biased to the most recent (half-normal); then holds a random control
//! for 1..=`max_steps` steps while the motion stays valid. A new cell starts with score
//! (1 + ln iteration) / (1 + distance to goal); the selected cell's score is multiplied
//! by `good_score` when the expansion added motions, else by `bad_score`. With
//! probability `close_bias` (OMPL's goal bias) one of the 30 motions closest to the goal
//! is expanded instead: the closest, whose distance then grows by 10 % so the others get
//! their turn (OMPL's CloseSamples). Unlike the other planners' `approach_bias`, it acts
//! from the first iteration, not only once the tree is near the goal.

use super::groups::{BUDGETS, MOTION, STOPPING, ANYTIME, OBJECTIVE};
use super::{groups::Motion, PlannerInfo, Search};
use crate::cells::{new_cell_score, CellGrid, BAD_SCORE, BORDER_FRACTION, GOOD_SCORE};
use crate::controls::RandomControls;
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::{Fixed, Override, ParamSpec};
use crate::robot::State;
use crate::tree::KinoTree;
use crate::validity::Validity;
use rand::Rng;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "kpiece",
    reference: "Sucan & Kavraki, WAFR 2008 (KPIECE1, as in OMPL's control::KPIECE1)",
    summary: "grid-guided exploration: expands from the least covered border cells of a projection",
    groups: &[&BUDGETS, &STOPPING, &MOTION, &OBJECTIVE, &ANYTIME],
    params: &[
        ParamSpec::real(
            "close_bias",
            "probability of expanding one of the 30 motions closest to the goal instead of a cell's (OMPL's goal bias)",
            0.05,
            0.0,
            1.0,
        ),
        ParamSpec::length(
            "cell_size",
            "side of a projection cell in map units (0 = v_max dt, one step's reach)",
        ),
        ParamSpec::real(
            "border_fraction",
            "probability of expanding an exterior (border) cell",
            BORDER_FRACTION,
            0.0,
            1.0,
        ),
        ParamSpec::real(
            "good_score",
            "score factor of a cell whose expansion added motions",
            GOOD_SCORE,
            0.0,
            1.0,
        ),
        ParamSpec::real(
            "bad_score",
            "score factor of a cell whose expansion failed",
            BAD_SCORE,
            0.0,
            1.0,
        ),
    ],
    // Cell scores already steer KPIECE1 away from dead ends, and the braking filter's cost
    // outweighs its gain on the dynamics suite.
    overrides: &[Override {
        name: "stoppable",
        default: Fixed::Text("off"),
        paper: Fixed::Text("off"),
    }],
    anytime: false,
};

pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let p = search.params;
    let reach = search.model.max_speed() * search.model.dt();
    let size = match p.real("cell_size") {
        c if c > 0.0 => c,
        _ => reach,
    };
    let max_steps = p.group::<Motion>().max_steps;
    let (border, good, bad) = (
        p.real("border_fraction"),
        p.real("good_score"),
        p.real("bad_score"),
    );
    let close_bias = p.real("close_bias");
    let dt = search.model.dt();
    let goal = search.problem.goal;
    let score_of = |it: u64, s: &State| new_cell_score(it, goal.excess(s).0 / reach);
    let mut controls = RandomControls { count: 1 };
    let mut tree = KinoTree::new(search.problem.start);
    let mut grid = CellGrid::new(size);
    grid.add(0, &search.problem.start, dt, score_of(1, &search.problem.start));
    // The 30 states closest to the goal are kept by `Search` (every node it adds).
    let mut solved = search.in_goal(&search.problem.start).then_some(0);
    let mut motion: Vec<State> = Vec::new();
    while solved.is_none() && search.next_iteration() {
        let biased = close_bias > 0.0 && search.rng.random::<f64>() < close_bias;
        let (cell, from) = if let Some(n) = biased.then(|| search.close_samples().pick()).flatten() {
            (None, n)
        } else {
            let exterior = search.rng.random::<f64>() < border;
            let c = grid.select(exterior).expect("the start's cell");
            (Some(c), grid.motion(c, &mut search.rng))
        };
        let start = tree.state(from);
        search.random_motion(&mut controls, &start, max_steps, &mut motion);
        let mut parent = from;
        for s in &motion {
            // Adding a motion of ~10^5 states costs as much as propagating it did.
            if !search.step_within_budget() {
                break;
            }
            let n = search.add_node(&mut tree, *s, parent);
            let it = search.stats.iterations;
            grid.add(n, s, dt, score_of(it, s));
            if search.in_goal(s) {
                solved = Some(n);
            }
            parent = n;
        }
        if let Some(c) = cell {
            grid.grade(c, if motion.is_empty() { bad } else { good });
        }
    }
    search.stats.extras = vec![
        ("cells", grid.len() as f64),
        ("exterior_cells", grid.exterior_cells() as f64),
        ("cell_size", size),
    ];
    search.finish(&tree, solved, || {
        vec![TreeDump::from_kino(TreeKind::Rooted, &tree)]
    })
}

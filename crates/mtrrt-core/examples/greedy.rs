//! A planner outside the registry, to show what one is made of: RRT that aims at the
//! goal centre with probability `aim`. Run it with `cargo run --example greedy`.

use mtrrt_core::outcome::{Outcome, TreeDump, TreeKind};
use mtrrt_core::params::{ParamSpec, Params, Preset};
use mtrrt_core::planners::groups::{BUDGETS, EXTEND};
use mtrrt_core::planners::Search;
use mtrrt_core::{model::Propagator, validity::Validity};
use rand::Rng;

/// Its own parameter; the groups it reads are budgets and the Extend.
static OWN: [ParamSpec; 1] = [ParamSpec::real(
    "aim",
    "probability of aiming at the goal",
    0.2,
    0.0,
    1.0,
)];

/// The greedy planner's parameters at their defaults.
pub fn params() -> Params {
    Params::preset("greedy", &[&BUDGETS, &EXTEND], &OWN, &[], Preset::Default)
}

/// The loop: the shared `Search` does the Extend, the budgets and the bookkeeping.
pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let aim = search.params.real("aim");
    let mut tree = search.rooted_tree(search.problem.start);
    let mut goal = search.in_goal(&search.problem.start).then_some(0);
    while goal.is_none() && search.next_iteration() {
        let x = if search.rng.random::<f64>() < aim {
            search.problem.goal.centre
        } else {
            search.sample()
        };
        if let Some(n) = search.extend(&mut tree, x) {
            if search.in_goal(&tree.state(n)) {
                goal = Some(n);
            }
        }
    }
    search.finish(&tree, goal, || {
        vec![TreeDump::from_kino(TreeKind::Rooted, &tree)]
    })
}

#[allow(dead_code)] // the tests include this file for `params` and `solve` alone
fn main() {
    use mtrrt_core::model::Unicycle;
    use mtrrt_core::validity::WorldValidity;
    use mtrrt_core::{Footprint, GoalRegion, Options, Problem, Robot, Shapes, State, World};
    let shapes = Shapes {
        rectangles: vec![[95.0, 0.0, 105.0, 85.0]],
        ..Default::default()
    };
    let world = World::new([0.0, 0.0, 200.0, 120.0], None, &shapes).expect("a valid world");
    let robot = Robot::new(Footprint::Disk { radius: 4.0 }, mtrrt_core::BUNDLED_LIMITS)
        .expect("a valid robot");
    let start = State::new(20.0, 20.0, 0.0, 0.0, 0.0);
    let goal = GoalRegion::disk([180.0, 20.0], 10.0);
    let problem = Problem::new(&world, &robot, start, goal).expect("a valid problem");
    let params = params();
    let model = Unicycle {
        limits: robot.limits,
    };
    let valid = WorldValidity {
        world: &world,
        robot: &robot,
    };
    let mut cancel = || false;
    let search = Search::new(
        &problem,
        model,
        valid,
        &params,
        Options::seed(1),
        &mut cancel,
    );
    let out = solve(search);
    println!(
        "greedy: {} after {} iterations, path of {} states",
        out.status.name(),
        out.stats.iterations,
        out.path.len()
    );
}

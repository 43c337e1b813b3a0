//! Every planner solves a small map, returns a consistent path, and is reproducible.

use mtrrt_core::robot::propagate;
use mtrrt_core::{
    solve, Footprint, GoalRegion, PlannerParams, Problem, Robot, Shapes, State, World,
    BUNDLED_LIMITS, PLANNERS,
};

fn world() -> World {
    // A 200 x 120 room with a wall across the middle and a gap at the top.
    let shapes = Shapes {
        rectangles: vec![[95.0, 0.0, 105.0, 85.0]],
        ..Default::default()
    };
    World::new([0.0, 0.0, 200.0, 120.0], None, &shapes).unwrap()
}

fn robot() -> Robot {
    Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).unwrap()
}

const GOAL: GoalRegion = GoalRegion {
    centre: [180.0, 20.0],
    radius: 10.0,
    heading: None,
};
const START: State = State {
    x: 20.0,
    y: 20.0,
    theta: 0.0,
    v: 0.0,
    omega: 0.0,
};

#[test]
fn each_planner_solves_and_its_path_is_consistent() {
    let w = world();
    let r = robot();
    let goal = GOAL;
    let p = Problem::new(&w, &r, START, goal).unwrap();
    let params = PlannerParams::default();
    for name in PLANNERS {
        let out = solve(&p, name, &params, 3, &mut || false).unwrap();
        assert!(out.solved(), "{name}: {:?}", out.status);
        assert_eq!(out.path.len(), out.controls.len() + 1);
        assert_eq!(out.path[0], p.start);
        for (k, c) in out.controls.iter().enumerate() {
            let e = propagate(&out.path[k], c[0], c[1], c[2]);
            let n = out.path[k + 1];
            assert!(
                (e.x - n.x).abs() < 1e-9 && (e.y - n.y).abs() < 1e-9,
                "{name} segment {k}"
            );
            assert!(
                w.motion_free(&r, &out.path[k], c[0], c[1], c[2]),
                "{name} segment {k} collides"
            );
        }
        assert!(goal.contains(out.path.last().unwrap()));
        let again = solve(&p, name, &params, 3, &mut || false).unwrap();
        assert_eq!(again.path, out.path, "{name} is not reproducible");
        assert_eq!(again.stats.iterations, out.stats.iterations);
    }
}

#[test]
fn budgets_and_cancel_stop_the_search() {
    let w = world();
    let r = robot();
    let goal = GOAL;
    let p = Problem::new(&w, &r, START, goal).unwrap();
    let params = PlannerParams {
        max_iterations: 10,
        ..Default::default()
    };
    for name in PLANNERS {
        let out = solve(&p, name, &params, 1, &mut || false).unwrap();
        assert!(!out.solved());
        assert!(out.stats.iterations <= 10);
        let params = PlannerParams::default();
        let out = solve(&p, name, &params, 1, &mut || true).unwrap();
        assert_eq!(out.status, mtrrt_core::Status::Cancelled, "{name}");
    }
}

#[test]
fn bad_problems_are_rejected_with_the_field_named() {
    let w = world();
    let r = robot();
    let goal = GOAL;
    let e = Problem::new(&w, &r, State::new(100.0, 20.0, 0.0, 0.0, 0.0), goal)
        .unwrap_err()
        .to_string();
    assert!(e.contains("start") && e.contains("collision"), "{e}");
    let e = Problem::new(&w, &r, State::new(-5.0, 20.0, 0.0, 0.0, 0.0), goal)
        .unwrap_err()
        .to_string();
    assert!(e.contains("start") && e.contains("outside"), "{e}");
    let g = GoalRegion {
        centre: [100.0, 50.0],
        ..goal
    };
    let e = Problem::new(&w, &r, START, g).unwrap_err().to_string();
    assert!(e.contains("goal") && e.contains("collision"), "{e}");
    let g = GoalRegion {
        radius: -1.0,
        ..goal
    };
    let e = Problem::new(&w, &r, START, g).unwrap_err().to_string();
    assert!(e.contains("goal_radius") && e.contains("-1"), "{e}");
    let e = solve(
        &Problem::new(&w, &r, START, goal).unwrap(),
        "prm",
        &PlannerParams::default(),
        0,
        &mut || false,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("prm"), "{e}");
}

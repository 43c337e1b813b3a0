//! `anytime = on`: the planners that stop at their first solution keep improving it until
//! the time budget ends, never returning a costlier path than their first.

use mtrrt_core::cost::measure;
use mtrrt_core::robot::propagate;
use mtrrt_core::{
    params_for, solve, Footprint, GoalRegion, Options, Outcome, ParamValue, Preset, Problem, Robot,
    Shapes, State, World, BUNDLED_LIMITS,
};

/// A 300 x 200 room with a wall from below and one from above: a way that winds.
fn world() -> World {
    let shapes = Shapes {
        rectangles: vec![[90.0, 0.0, 100.0, 130.0], [190.0, 70.0, 200.0, 200.0]],
        ..Default::default()
    };
    World::new([0.0, 0.0, 300.0, 200.0], None, &shapes).unwrap()
}

/// The disk every test plans for.
fn robot() -> Robot {
    Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).unwrap()
}

/// The goal every test plans to: past both walls.
fn goal() -> GoalRegion {
    GoalRegion::disk([270.0, 40.0], 10.0)
}

const START: State = State {
    x: 30.0,
    y: 30.0,
    theta: 0.0,
    v: 0.0,
    omega: 0.0,
    steer: 0.0,
    trailer: 0.0,
};

fn run(p: &Problem, planner: &str, anytime: &str, time_limit: f64, seed: u64) -> Outcome {
    let params = params_for(
        planner,
        Preset::Default,
        [
            ("anytime", ParamValue::Text(anytime.into())),
            ("time_limit", ParamValue::Number(time_limit)),
        ],
    )
    .unwrap();
    solve(p, &params, Options::seed(seed), &mut || false).unwrap()
}

#[test]
fn improvement_never_costs_more_and_every_step_is_the_models() {
    let (w, r) = (world(), robot());
    let p = Problem::new(&w, &r, START, goal()).unwrap();
    let mut improved = 0;
    for planner in ["rrt", "b2u-rrt", "mt-rrt", "kpiece"] {
        for seed in 0..2 {
            let first = run(&p, planner, "off", 600.0, seed);
            assert!(first.solved(), "{planner} {seed}");
            // A debug build: a budget that fits several restarts of this small map.
            let out = run(&p, planner, "on", 3.0, seed);
            assert!(out.solved(), "{planner} {seed}");
            let dt = BUNDLED_LIMITS.dt;
            let history = &out.stats.cost_history;
            // The first entry is the first solution, the same as without anytime.
            assert_eq!(
                history[0][1],
                measure(&first.path, dt).duration,
                "{planner}"
            );
            assert_eq!(out.stats.solution_time_s, Some(history[0][0]));
            for h in history.windows(2) {
                assert!(
                    h[1][1] < h[0][1] && h[1][0] >= h[0][0],
                    "{planner} {history:?}"
                );
            }
            let end = measure(&out.path, dt);
            assert_eq!(history.last().unwrap()[1], end.duration);
            assert_eq!(out.stats.duration_s, Some(end.duration));
            improved += usize::from(history.len() > 1);
            assert_eq!(out.path[0], START);
            assert!(goal().contains(out.path.last().unwrap()));
            assert_eq!(out.controls.len() + 1, out.path.len());
            for (s, c) in out.path.windows(2).zip(&out.controls) {
                let again = propagate(&s[0], s[1].v, s[1].omega, dt);
                assert!((again.x - s[1].x).abs() < 1e-9 && (again.y - s[1].y).abs() < 1e-9);
                assert_eq!([c[0], c[1]], [s[1].v, s[1].omega]);
                let (dv, dw) = (s[1].v - s[0].v, s[1].omega - s[0].omega);
                assert!(dv.abs() <= BUNDLED_LIMITS.a_v * dt + 1e-9);
                assert!(dw.abs() <= BUNDLED_LIMITS.a_omega * dt + 1e-9);
                assert!(w.arc_free(&r, &s[0], &s[1], dt), "{planner}: {s:?}");
            }
        }
    }
    // Winding round two walls, a first solution is never the quickest: most runs improve.
    assert!(improved >= 6, "{improved} of 8 runs improved");
}

#[test]
fn the_iteration_budget_covers_every_restart() {
    let (w, r) = (world(), robot());
    let p = Problem::new(&w, &r, START, goal()).unwrap();
    let first = run(&p, "rrt", "off", 600.0, 3);
    let budget = 3 * first.stats.iterations;
    let params = params_for(
        "rrt",
        Preset::Default,
        [
            ("anytime", ParamValue::Text("on".into())),
            ("time_limit", ParamValue::Number(600.0)),
            ("max_iterations", ParamValue::Whole(budget)),
        ],
    )
    .unwrap();
    let out = solve(&p, &params, Options::seed(3), &mut || false).unwrap();
    assert!(out.solved());
    assert!(
        out.stats.iterations <= budget,
        "{} > {budget}",
        out.stats.iterations
    );
    assert!(out.stats.iterations > first.stats.iterations);
}

#[test]
fn cancelling_ends_the_improvement() {
    let (w, r) = (world(), robot());
    let p = Problem::new(&w, &r, START, goal()).unwrap();
    let params = params_for(
        "mt-rrt",
        Preset::Default,
        [
            ("anytime", ParamValue::Text("on".into())),
            ("time_limit", ParamValue::Number(600.0)),
        ],
    )
    .unwrap();
    // Cancel after the first solution's run has polled a while: the improvement stops at
    // the next poll, long before the 600 s budget.
    let started = std::time::Instant::now();
    let mut polls = 0;
    let out = solve(&p, &params, Options::seed(1), &mut || {
        polls += 1;
        started.elapsed().as_secs_f64() > 2.0
    })
    .unwrap();
    assert!(out.solved());
    assert!(polls > 0);
    assert!(out.stats.elapsed_s < 60.0, "{}", out.stats.elapsed_s);
}

//! Planners and the example planner run on any robot model and any planner loop built on
//! `Search`: nothing outside the model's own file changes for a new one.

#[path = "../examples/greedy.rs"]
mod greedy;

use mtrrt_core::model::{ControlWindow, Propagator, Unicycle};
use mtrrt_core::planners::Search;
use mtrrt_core::robot::propagate;
use mtrrt_core::validity::WorldValidity;
use mtrrt_core::{
    solve_with, Footprint, GoalRegion, Options, Preset, Problem, Robot, Shapes, State, World,
    BUNDLED_LIMITS, PLANNERS,
};

fn world() -> World {
    let shapes = Shapes {
        rectangles: vec![[95.0, 0.0, 105.0, 85.0]],
        ..Default::default()
    };
    World::new([0.0, 0.0, 200.0, 120.0], None, &shapes).unwrap()
}

/// A unicycle that only drives forward at no more than half the bundled speed: a model
/// written here, outside the crate, as a new model would be written in its own file.
struct HalfSpeed;

impl Propagator for HalfSpeed {
    fn dt(&self) -> f64 {
        BUNDLED_LIMITS.dt
    }

    fn window(&self, s: &State) -> ControlWindow {
        let w = Unicycle {
            limits: BUNDLED_LIMITS,
        }
        .window(s);
        let cap = 0.5 * BUNDLED_LIMITS.v_max;
        ControlWindow {
            v: [w.v[0].min(cap), w.v[1].min(cap)],
            omega: w.omega,
        }
    }

    fn propagate(&self, s: &State, v: f64, omega: f64) -> State {
        propagate(s, v, omega, self.dt())
    }

    fn max_speed(&self) -> f64 {
        0.5 * BUNDLED_LIMITS.v_max
    }
}

#[test]
fn every_planner_plans_for_a_model_it_has_never_seen() {
    let w = world();
    let r = Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).unwrap();
    let goal = GoalRegion::disk([180.0, 20.0], 10.0);
    let p = Problem::new(&w, &r, State::new(20.0, 20.0, 0.0, 0.0, 0.0), goal).unwrap();
    for info in PLANNERS {
        let mut params = info.preset(Preset::Default);
        params
            .set("time_limit", &mtrrt_core::ParamValue::Number(600.0))
            .unwrap();
        let valid = WorldValidity {
            world: &w,
            robot: &r,
        };
        let out = solve_with(&p, HalfSpeed, valid, &params, Options::seed(3), &mut || {
            false
        })
        .unwrap();
        assert!(out.solved(), "{} on the half-speed model", info.name);
        let top = out.path.iter().map(|s| s.v).fold(0.0, f64::max);
        assert!(
            top <= 10.0 + 1e-12,
            "{}: v = {top} above the model's cap",
            info.name
        );
    }
}

#[test]
fn the_greedy_example_plans_and_is_the_one_architecture_md_shows() {
    let w = world();
    let r = Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).unwrap();
    let goal = GoalRegion::disk([180.0, 20.0], 10.0);
    let p = Problem::new(&w, &r, State::new(20.0, 20.0, 0.0, 0.0, 0.0), goal).unwrap();
    let params = greedy::params();
    let model = Unicycle {
        limits: BUNDLED_LIMITS,
    };
    let valid = WorldValidity {
        world: &w,
        robot: &r,
    };
    let mut cancel = || false;
    let out = greedy::solve(Search::new(
        &p,
        model,
        valid,
        &params,
        Options::seed(1),
        &mut cancel,
    ));
    assert!(out.solved(), "greedy: {}", out.status.name());
    // The planner part of the example, as the architecture notes quote it.
    let source = include_str!("../examples/greedy.rs");
    let planner = source
        .split("#[allow(dead_code)]")
        .next()
        .unwrap()
        .trim_end();
    let doc = include_str!("../../../docs/ARCHITECTURE.md");
    assert!(
        doc.contains(planner),
        "docs/ARCHITECTURE.md must quote crates/mtrrt-core/examples/greedy.rs up to main()"
    );
}

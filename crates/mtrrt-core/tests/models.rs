//! Planners and the example planner run on any robot model and any planner loop built on
//! `Search`: nothing outside the model's own file changes for a new one.

#[path = "../examples/greedy.rs"]
mod greedy;

use mtrrt_core::model::{Bicycle, ControlWindow, Hitch, Model, Propagator, Steering, Unicycle};
use mtrrt_core::planners::Search;
use mtrrt_core::robot::propagate;
use mtrrt_core::smooth::certify;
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
#[derive(Clone, Copy)]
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
            turn: w.turn,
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

/// A car 10 long and 5 wide, its rear axle 2 from the back, wheelbase 6: turning
/// radius 6 / tan(0.6) = 8.8. It reverses at up to half its forward speed.
fn car() -> Robot {
    let limits = mtrrt_core::Limits {
        v_min: -10.0,
        v_max: 20.0,
        omega_max: 20.0 * 0.6f64.tan() / 6.0,
        a_v: 20.0,
        a_omega: 0.0,
        dt: 0.5,
    };
    let steering = Steering {
        wheelbase: 6.0,
        steer_max: 0.6,
        steer_rate: 1.0,
    };
    let body = Footprint::Polygon {
        vertices: vec![[-2.0, -2.5], [8.0, -2.5], [8.0, 2.5], [-2.0, 2.5]],
    };
    Robot::new(body, limits)
        .and_then(|r| r.with_model(Model::Bicycle(Bicycle { limits, steering })))
        .unwrap()
}

/// Every planner's path is a car's: certified step by step against the bicycle, its
/// steering within the lock and turned by at most steer_rate·dt a step.
fn assert_drives_like_a_car(name: &str, robot: &Robot, p: &Problem, out: &mtrrt_core::Outcome) {
    let Model::Bicycle(model) = robot.model else {
        panic!("not a car")
    };
    let valid = WorldValidity {
        world: p.world,
        robot,
    };
    certify(&model, &valid, &p.start, &p.goal, &out.path).unwrap_or_else(|e| panic!("{name}: {e}"));
    for w in out.path.windows(2) {
        assert!(w[1].steer.abs() <= 0.6 + 1e-12, "{name}: {:?}", w[1]);
        assert!(
            (w[1].steer - w[0].steer).abs() <= 0.5 + 1e-12,
            "{name}: {w:?}"
        );
        assert!((w[1].omega - w[1].v * w[1].steer.tan() / 6.0).abs() < 1e-9);
    }
}

/// Around the wall and into a bay open only to the west, 11 wide and 5 deep past the
/// car: facing west means backing in.
fn bay() -> World {
    let shapes = Shapes {
        rectangles: vec![
            [95.0, 0.0, 105.0, 85.0],
            [150.0, 30.0, 200.0, 34.0],
            [150.0, 45.0, 200.0, 49.0],
        ],
        ..Default::default()
    };
    World::new([0.0, 0.0, 200.0, 120.0], None, &shapes).unwrap()
}

fn car_run(p: &Problem, planner: &str, iterations: f64) -> mtrrt_core::Outcome {
    let mut params = mtrrt_core::planner(planner)
        .unwrap()
        .preset(Preset::Default);
    params
        .set("time_limit", &mtrrt_core::ParamValue::Number(600.0))
        .unwrap();
    params
        .set(
            "max_iterations",
            &mtrrt_core::ParamValue::Number(iterations),
        )
        .unwrap();
    mtrrt_core::solve(p, &params, Options::seed(2), &mut || false).unwrap()
}

#[test]
fn every_planner_plans_for_a_car() {
    let (robot, w) = (car(), bay());
    let goal = GoalRegion::disk([185.0, 39.5], 6.0);
    let p = Problem::new(&w, &robot, State::new(20.0, 20.0, 0.0, 0.0, 0.0), goal).unwrap();
    for info in PLANNERS {
        let out = car_run(&p, info.name, 2e6);
        assert!(out.solved(), "{}: {}", info.name, out.status.name());
        assert_drives_like_a_car(info.name, &robot, &p, &out);
    }
}

#[test]
fn a_car_backs_into_a_bay_that_faces_away() {
    let (robot, w) = (car(), bay());
    let goal = GoalRegion {
        heading: Some((std::f64::consts::PI, 0.4)),
        speed: Some(2.0),
        ..GoalRegion::disk([185.0, 39.5], 4.0)
    };
    let p = Problem::new(&w, &robot, State::new(20.0, 20.0, 0.0, 0.0, 0.0), goal).unwrap();
    for planner in ["rrt", "b2u-rrt"] {
        let out = car_run(&p, planner, 2e5);
        assert!(out.solved(), "{planner}: {}", out.status.name());
        assert_drives_like_a_car(planner, &robot, &p, &out);
        let last = out.path.last().unwrap();
        assert!(last.v <= 0.0 && last.x > 170.0, "{planner}: {last:?}");
        assert!(
            out.path.iter().any(|s| s.v < 0.0),
            "{planner}: never reversed"
        );
    }
}

/// The car towing a trailer 9 behind its rear axle, the trailer's body 7 long and 4
/// wide about its axle (its front 1 short of the car's back), jack-knifing beyond 1 rad.
fn car_and_trailer() -> Robot {
    let hitch = Hitch {
        length: 9.0,
        jackknife: 1.0,
    };
    let body = Footprint::Polygon {
        vertices: vec![[-2.0, -2.0], [5.0, -2.0], [5.0, 2.0], [-2.0, 2.0]],
    };
    car().with_trailer(hitch, body).unwrap()
}

#[test]
fn every_planner_plans_for_a_car_and_trailer() {
    let (robot, w) = (car_and_trailer(), world());
    let Model::Trailer(model) = robot.model else {
        panic!("not a trailer")
    };
    let trailer = robot.trailer.as_deref().unwrap();
    let goal = GoalRegion::disk([180.0, 20.0], 8.0)
        .with_trailer_heading(0.0, 0.5)
        .unwrap();
    let start = State {
        trailer: 0.0,
        ..State::new(20.0, 20.0, 0.0, 0.0, 0.0)
    };
    let p = Problem::new(&w, &robot, start, goal).unwrap();
    for info in PLANNERS {
        let out = car_run(&p, info.name, 2e6);
        assert!(out.solved(), "{}: {}", info.name, out.status.name());
        let valid = WorldValidity {
            world: &w,
            robot: &robot,
        };
        certify(&model, &valid, &p.start, &p.goal, &out.path)
            .unwrap_or_else(|e| panic!("{}: {e}", info.name));
        // The trailer's own body, placed from each state by hand, fits and never jack-knifes.
        for s in &out.path {
            let psi = mtrrt_core::robot::wrap_angle(s.theta - s.trailer);
            assert!(psi.abs() <= 1.0 + 1e-12, "{}: {s:?}", info.name);
            let (sb, cb) = s.trailer.sin_cos();
            let axle = State::new(s.x - 9.0 * cb, s.y - 9.0 * sb, s.trailer, 0.0, 0.0);
            assert!(w.pose_free(&trailer.body, &axle), "{}: {s:?}", info.name);
        }
        let last = out.path.last().unwrap();
        assert!(last.trailer.abs() <= 0.5 + 1e-12, "{}: {last:?}", info.name);
    }
}

#[test]
fn a_trailer_needs_a_car_and_a_sound_hitch() {
    let unicycle = Robot::new(Footprint::Disk { radius: 1.0 }, BUNDLED_LIMITS).unwrap();
    let hitch = Hitch {
        length: 9.0,
        jackknife: 1.0,
    };
    let body = Footprint::Disk { radius: 1.0 };
    let e = unicycle
        .with_trailer(hitch, body.clone())
        .unwrap_err()
        .to_string();
    assert!(e.contains("robot.trailer") && e.contains("unicycle"), "{e}");
    let e = car()
        .with_trailer(
            Hitch {
                length: 0.0,
                ..hitch
            },
            body.clone(),
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("robot.trailer.hitch"), "{e}");
    // A start that has already jack-knifed is refused.
    let (robot, w) = (car_and_trailer(), world());
    let start = State {
        trailer: 1.5,
        ..State::new(20.0, 20.0, 0.0, 0.0, 0.0)
    };
    let e = Problem::new(&w, &robot, start, GoalRegion::disk([180.0, 20.0], 8.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("start") && e.contains("jack-knifed"), "{e}");
}

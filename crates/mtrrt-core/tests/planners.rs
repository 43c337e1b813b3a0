//! Every planner solves a small map, returns a consistent path, and is reproducible.

use mtrrt_core::robot::propagate;
use mtrrt_core::{
    params_for, solve, Footprint, GoalRegion, Options, Outcome, ParamValue, Preset, Problem, Robot,
    Shapes, State, World, BUNDLED_LIMITS, PLANNERS,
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
    speed: None,
    turn_rate: None,
    trailer_heading: None,
};
const START: State = State {
    x: 20.0,
    y: 20.0,
    theta: 0.0,
    v: 0.0,
    omega: 0.0,
    steer: 0.0,
    trailer: 0.0,
};

/// `planner` with `pairs` on seeds 0..`seeds`, each run required to solve. The budget is
/// Extends, not time (a debug build is slow), so the time limit is 600 s.
fn solved_runs(
    p: &Problem,
    planner: &str,
    pairs: &[(&str, ParamValue)],
    seeds: u64,
) -> Vec<Outcome> {
    let mut all = pairs.to_vec();
    all.push(("time_limit", ParamValue::Number(600.0)));
    let params = params_for(planner, Preset::Default, all).unwrap();
    (0..seeds)
        .map(|seed| {
            let out = solve(p, &params, Options::seed(seed), &mut || false).unwrap();
            assert!(out.solved(), "{planner} {pairs:?}, seed {seed}");
            out
        })
        .collect()
}

/// Two measures of each run, each summed over the runs.
fn sums<T: Copy + Default + std::ops::Add<Output = T>>(
    runs: &[Outcome],
    measure: impl Fn(&Outcome) -> (T, T),
) -> (T, T) {
    runs.iter()
        .fold((T::default(), T::default()), |(a, b), out| {
            let (x, y) = measure(out);
            (a + x, b + y)
        })
}

/// `planner`'s default of `name`, as text.
fn default_of(planner: &str, name: &str) -> String {
    match params_for(planner, Preset::Default, [])
        .unwrap()
        .value(name)
    {
        Some(ParamValue::Text(t)) => t.clone(),
        other => panic!("{planner} {name}: {other:?}"),
    }
}

/// `planner`'s default of `name`, as a number.
fn default_number(planner: &str, name: &str) -> f64 {
    match params_for(planner, Preset::Default, [])
        .unwrap()
        .value(name)
    {
        Some(ParamValue::Number(x)) => *x,
        other => panic!("{planner} {name}: {other:?}"),
    }
}

/// A stats extra by name.
fn extra(out: &Outcome, name: &str) -> f64 {
    out.stats.extras.iter().find(|e| e.0 == name).unwrap().1
}

#[test]
fn each_planner_solves_and_its_path_is_consistent() {
    let w = world();
    let r = robot();
    let goal = GOAL;
    let p = Problem::new(&w, &r, START, goal).unwrap();
    for info in PLANNERS {
        let name = info.name;
        let params = params_for(name, Preset::Default, []).unwrap();
        let out = solve(&p, &params, Options::seed(3), &mut || false).unwrap();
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
        assert!(!out.approximate);
        assert_eq!(out.stats.goal_distance, 0.0);
        let again = solve(&p, &params, Options::seed(3), &mut || false).unwrap();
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
    for info in PLANNERS {
        let name = info.name;
        let params = params_for(
            name,
            Preset::Default,
            [("max_iterations", ParamValue::Whole(3))],
        )
        .unwrap();
        let out = solve(&p, &params, Options::seed(1), &mut || false).unwrap();
        assert!(!out.solved());
        assert!(out.stats.iterations <= 3);
        // Unsolved: an approximate path to the closest state, with its distance.
        assert!(out.approximate && !out.path.is_empty());
        assert_eq!(out.path[0], p.start);
        let end = out.path.last().unwrap();
        let d = ((end.x - 180.0).hypot(end.y - 20.0) - 10.0).max(0.0);
        assert!((out.stats.goal_distance - d).abs() < 1e-9, "{name}");
        assert!(out.stats.trajectory_length.is_none() && out.stats.solution_time_s.is_none());
        let params = params_for(name, Preset::Default, []).unwrap();
        let out = solve(&p, &params, Options::seed(1), &mut || true).unwrap();
        assert_eq!(out.status, mtrrt_core::Status::Cancelled, "{name}");
        let params = params_for(
            name,
            Preset::Default,
            [("max_nodes", ParamValue::Whole(12))],
        )
        .unwrap();
        let out = solve(&p, &params, Options::seed(1), &mut || false).unwrap();
        assert_eq!(out.status, mtrrt_core::Status::NodeLimit, "{name}");
        assert!(out.stats.nodes <= 12, "{name}: {}", out.stats.nodes);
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
    // Inside the wall, the whole goal disk with it.
    let g = GoalRegion {
        centre: [100.0, 50.0],
        radius: 2.0,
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
    let e = params_for("prm", Preset::Default, [])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("prm") && e.contains("mt-rrt") && e.contains("sst"),
        "{e}"
    );
    let e = params_for(
        "rrt",
        Preset::Default,
        [("gmm_nodes", ParamValue::Whole(5))],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("gmm_nodes") && e.contains("rrt"), "{e}");
}

#[test]
fn every_declared_parameter_is_read_and_every_preset_value_is_in_range() {
    let w = world();
    let r = robot();
    let p = Problem::new(&w, &r, START, GOAL).unwrap();
    for info in PLANNERS {
        for preset in Preset::ALL {
            let params = info.preset(preset);
            for spec in info.all_params() {
                let value = params.value(spec.name).unwrap();
                spec.check(value).unwrap_or_else(|e| {
                    panic!("{} {}: {} {e}", info.name, preset.name(), spec.name)
                });
            }
            solve(&p, &params, Options::seed(1), &mut || false).unwrap();
            assert_eq!(
                params.unread(),
                Vec::<&str>::new(),
                "{} never reads these",
                info.name
            );
        }
    }
}

#[test]
fn registry_is_consistent() {
    use mtrrt_core::params::Range;
    let mut names = Vec::new();
    for info in PLANNERS {
        assert!(!names.contains(&info.name), "{} twice", info.name);
        names.push(info.name);
        let params = info.defaults();
        let mut seen = Vec::new();
        for spec in info.all_params() {
            assert!(
                !seen.contains(&spec.name),
                "{}: {} twice",
                info.name,
                spec.name
            );
            seen.push(spec.name);
            // Every default is inside its own range.
            spec.check(&spec.default.value())
                .unwrap_or_else(|e| panic!("{}: {e}", info.name));
            if let Range::Choice(words) = spec.range {
                assert!(!words.is_empty());
            }
        }
        assert_eq!(params.names(), seen);
    }
}

#[test]
fn heuristic_and_goal_tree_headings_are_the_edges_swept() {
    // A rectangle robot: heuristic (MT-RRT) and goal (B2U) tree nodes store the
    // heading faced along the edge into them, which is what the segment check swept.
    let w = world();
    let r = Robot::new(
        Footprint::Rectangle {
            length: 8.0,
            width: 4.0,
        },
        BUNDLED_LIMITS,
    )
    .unwrap();
    let p = Problem::new(&w, &r, START, GOAL).unwrap();
    for name in ["mt-rrt", "b2u-rrt"] {
        let mut edges = 0;
        for budget in [30u64, 100, 300] {
            let mut params = params_for(
                name,
                Preset::Default,
                [("max_iterations", ParamValue::Whole(budget))],
            )
            .unwrap();
            if name == "mt-rrt" {
                // Samples join the rooted tree within lambda only, so heuristic trees grow
                // (in sight, long Extends would take most samples here).
                params
                    .set("contact", &ParamValue::Text("distance".into()))
                    .unwrap();
                params.set("extend_steps", &ParamValue::Whole(1)).unwrap();
            }
            let out = solve(&p, &params, Options::seed(5), &mut || false).unwrap();
            for t in out
                .trees
                .iter()
                .filter(|t| t.kind != mtrrt_core::TreeKind::Rooted)
            {
                for (i, &par) in t.parents.iter().enumerate() {
                    if par < 0 {
                        continue;
                    }
                    let (a, b) = (t.states[par as usize], t.states[i]);
                    let heading = (b.y - a.y).atan2(b.x - a.x);
                    assert!((heading - b.theta).abs() < 1e-12, "{name}: node {i}");
                    edges += 1;
                }
            }
        }
        assert!(edges > 0, "{name}: no geometric edges to test");
    }
}

#[test]
fn mt_rrt_runs_straight_for_a_goal_tree_in_sight() {
    // An empty room: the first rooted node sees the goal tree's root, and the run from it
    // reaches the goal with a handful of Extends; without the goal tree it takes samples.
    let w = World::new([0.0, 0.0, 400.0, 120.0], None, &Shapes::default()).unwrap();
    let r = robot();
    let goal = GoalRegion {
        centre: [380.0, 60.0],
        ..GOAL
    };
    let start = State { y: 60.0, ..START };
    let p = Problem::new(&w, &r, start, goal).unwrap();
    let extends = |goal_tree: &str, seed: u64| {
        let params = params_for(
            "mt-rrt",
            Preset::Default,
            [("goal_tree", ParamValue::Text(goal_tree.into()))],
        )
        .unwrap();
        let out = solve(&p, &params, Options::seed(seed), &mut || false).unwrap();
        assert!(out.solved(), "goal_tree {goal_tree}, seed {seed}");
        out.stats.extend_calls
    };
    let (mut quick, mut with, mut without) = (0, 0, 0);
    for seed in 0..5 {
        let e = extends("on", seed);
        // A run may first follow a merged heuristic tree that holds the goal node.
        quick += usize::from(e <= 12);
        with += e;
        without += extends("off", seed);
    }
    assert!(
        quick >= 4,
        "only {quick} of 5 seeds ran straight for the goal"
    );
    assert!(
        4 * with < without,
        "{with} Extends with the goal tree, {without} without"
    );
}

/// An open hall of `size` with `walls`, for the bundled robot: the start 20 units in
/// from the bottom-left corner, the goal at (`goal_x`, 20).
fn hall(size: [f64; 2], walls: Vec<[f64; 4]>, goal_x: f64) -> (World, Robot, State, GoalRegion) {
    let shapes = Shapes {
        rectangles: walls,
        ..Default::default()
    };
    let w = World::new([0.0, 0.0, size[0], size[1]], None, &shapes).unwrap();
    let start = State {
        x: 20.0,
        y: 20.0,
        ..START
    };
    let goal = GoalRegion {
        centre: [goal_x, 20.0],
        ..GOAL
    };
    (w, robot(), start, goal)
}

/// A 400 × 300 hall with two walls from the floor: the start in a narrow room open at its
/// far end, the goal behind the second wall.
fn two_walls() -> (World, Robot, State, GoalRegion) {
    hall(
        [400.0, 300.0],
        vec![[40.0, 0.0, 50.0, 270.0], [200.0, 0.0, 210.0, 250.0]],
        370.0,
    )
}

/// A serpentine of 10-unit corridors between `walls` 4-unit walls, each open at
/// alternate ends, for a disk of radius 2 with 10-unit steps (the hard suite's mazes):
/// the world, the robot, a start in the first corridor and a goal in the last.
fn serpentine(walls: usize) -> (World, Robot, State, GoalRegion) {
    let rectangles = (0..walls)
        .map(|k| {
            let y = 10.0 + 14.0 * k as f64;
            if k % 2 == 0 {
                [0.0, y, 86.0, y + 4.0]
            } else {
                [14.0, y, 100.0, y + 4.0]
            }
        })
        .collect();
    let shapes = Shapes {
        rectangles,
        ..Default::default()
    };
    let height = 10.0 + 14.0 * walls as f64;
    let w = World::new([0.0, 0.0, 100.0, height], None, &shapes).unwrap();
    let r = Robot::new(Footprint::Disk { radius: 2.0 }, BUNDLED_LIMITS).unwrap();
    let start = State {
        x: 5.0,
        y: 5.0,
        ..START
    };
    let goal = GoalRegion {
        centre: [50.0, height - 5.0],
        radius: 4.0,
        ..GOAL
    };
    (w, r, start, goal)
}

#[test]
fn sst_explores_a_serpentine_through_its_border_cells() {
    // The samples' Voronoi regions send BestNear to the walls of the first corridors; the
    // border cells of KPIECE1's grid lead along them.
    let (w, r, start, goal) = serpentine(6);
    let p = Problem::new(&w, &r, start, goal).unwrap();
    let solved = |share: f64| {
        (0..6)
            .filter(|&seed| {
                let params = params_for(
                    "sst",
                    Preset::Default,
                    [
                        ("explore_share", ParamValue::Number(share)),
                        ("max_iterations", ParamValue::Whole(40_000)),
                    ],
                )
                .unwrap();
                let out = solve(&p, &params, Options::seed(seed), &mut || false).unwrap();
                out.solved()
            })
            .count()
    };
    let default = default_number("sst", "explore_share");
    assert!(default > 0.0, "explore_share is on by default");
    let (with, without) = (solved(default), solved(0.0));
    assert!(
        with >= 5 && without < with,
        "solved {with}/6 with the grid, {without}/6 without"
    );
}

#[test]
fn rrt_drops_the_samples_that_their_nearest_node_does_not_see() {
    // In a serpentine most samples lie beyond a wall from their nearest node: without the
    // filter each one costs an Extend that runs into that wall.
    let (w, r, start, goal) = serpentine(6);
    let p = Problem::new(&w, &r, start, goal).unwrap();
    let totals = |filter: &str| {
        let pairs = [("sight_filter", ParamValue::Text(filter.into()))];
        sums(&solved_runs(&p, "rrt", &pairs, 6), |out| {
            (out.stats.extend_calls, out.stats.rooted_invalid)
        })
    };
    assert_eq!(default_of("rrt", "sight_filter"), "on");
    let (on, off) = (totals("on"), totals("off"));
    assert!(
        2 * on.0 < off.0 && 4 * on.1 < off.1,
        "(Extends, invalid) with the filter {on:?}, without {off:?}"
    );
}

#[test]
fn a_sample_where_the_tree_already_is_is_mostly_dropped() {
    // In a serpentine of corridors about one step wide, most uniform samples land inside
    // the covered corridor; their Extends only made the tree denser.
    let (w, r, start, goal) = serpentine(6);
    let p = Problem::new(&w, &r, start, goal).unwrap();
    for planner in ["rrt", "b2u-rrt", "mt-rrt"] {
        let totals = |gap: f64| {
            let pairs = [("sample_gap", ParamValue::Number(gap))];
            sums(&solved_runs(&p, planner, &pairs, 6), |out| {
                (out.stats.extend_calls, out.stats.nodes)
            })
        };
        assert_eq!(default_number(planner, "sample_gap"), 0.25);
        let (on, off) = (totals(0.25), totals(0.0));
        assert!(
            4 * on.0 < 3 * off.0 && 4 * on.1 < 3 * off.1,
            "{planner}: (Extends, nodes) with the gap {on:?}, without {off:?}"
        );
    }
}

#[test]
fn mt_rrt_takes_the_goal_trees_route_through_a_serpentine() {
    // A long serpentine: the goal tree spans the corridors early, and the rooted tree,
    // too fast for the turns, stalls on its route at the corners; the walk resumes there
    // and the stall bias works at them. Without the goal tree only uniform samples lead on.
    let (w, r, start, goal) = serpentine(10);
    let p = Problem::new(&w, &r, start, goal).unwrap();
    let extends = |goal_tree: &str| -> Vec<u64> {
        let pairs = [
            ("goal_tree", ParamValue::Text(goal_tree.into())),
            // Without the filters, which make both cheaper here and narrow the gap.
            ("sight_filter", ParamValue::Text("off".into())),
            ("sample_gap", ParamValue::Number(0.0)),
        ];
        solved_runs(&p, "mt-rrt", &pairs, 8)
            .iter()
            .map(|out| out.stats.extend_calls)
            .collect()
    };
    let (with, without) = (extends("on"), extends("off"));
    let total = |a: &[u64]| a.iter().sum::<u64>();
    let wins = with.iter().zip(&without).filter(|(a, b)| a < b).count();
    assert!(
        4 * total(&with) < 3 * total(&without) && wins >= 6,
        "with the goal tree {with:?}, without {without:?}"
    );
}

#[test]
fn mt_rrt_grows_its_goal_tree_toward_far_samples() {
    // The start in a narrow room open at its far end, the goal behind a second wall: the
    // rooted tree sees little of the hall, so most samples reach the heuristic trees. Each
    // also pulls the goal tree one lambda toward itself, so the tree spreads over the hall
    // and meets the rooted tree sooner, with fewer rooted nodes than without it.
    let (w, r, start, goal) = two_walls();
    let p = Problem::new(&w, &r, start, goal).unwrap();
    let totals = |goal_tree: &str| {
        let pairs = [("goal_tree", ParamValue::Text(goal_tree.into()))];
        sums(&solved_runs(&p, "mt-rrt", &pairs, 16), |out| {
            (extra(out, "rooted_nodes"), extra(out, "goal_steers"))
        })
    };
    assert_eq!(default_of("mt-rrt", "goal_tree"), "on");
    let (on, off) = (totals("on"), totals("off"));
    assert_eq!(off.1, 0.0, "no goal steers without a goal tree");
    assert!(
        on.1 > 0.0 && on.0 < 0.8 * off.0,
        "(rooted nodes, goal steers) with the goal tree {on:?}, without {off:?}"
    );
}

/// A cancel hook that says stop from its `n`-th call on.
fn stop_at_call(n: u32) -> impl FnMut() -> bool {
    let mut calls = 0;
    move || {
        calls += 1;
        calls >= n
    }
}

#[test]
fn a_stop_is_seen_within_a_step_whatever_the_parameters_allow() {
    // The heaviest iteration the ranges allow: the largest control grid, the most steps
    // an Extend may take, the longest Monte-Carlo motion. The clock and the cancel hook
    // must be read between steps, not every 64 samples.
    let w = world();
    let r = robot();
    let p = Problem::new(&w, &r, START, GOAL).unwrap();
    for info in PLANNERS {
        let name = info.name;
        let reads = |k: &str| info.all_params().any(|spec| spec.name == k);
        let heavy = [
            ("n_v", 100),
            ("n_omega", 100),
            ("extend_steps", 100_000),
            ("max_steps", 100_000),
        ];
        let pairs = heavy
            .into_iter()
            .filter(|(k, _)| reads(k))
            .map(|(k, v)| (k, ParamValue::Whole(v)));
        let params = params_for(name, Preset::Default, pairs).unwrap();
        let out = solve(&p, &params, Options::seed(1), &mut stop_at_call(2)).unwrap();
        assert_eq!(out.status, mtrrt_core::Status::Cancelled, "{name}");
        assert!(
            out.stats.iterations <= 2,
            "{name}: {}",
            out.stats.iterations
        );
        assert!(
            out.stats.collision_checks <= 200,
            "{name}: {} checks after the stop",
            out.stats.collision_checks
        );
    }
}

#[test]
fn the_node_budget_holds_while_trees_are_planted_and_counts_every_root() {
    let w = world();
    let r = robot();
    let p = Problem::new(&w, &r, START, GOAL).unwrap();
    let pairs = [
        ("initial_trees", ParamValue::Whole(1 << 20)),
        ("max_nodes", ParamValue::Whole(1000)),
    ];
    let params = params_for("mt-rrt", Preset::Default, pairs).unwrap();
    let out = solve(&p, &params, Options::seed(1), &mut || false).unwrap();
    assert_eq!(out.status, mtrrt_core::Status::NodeLimit);
    assert!(out.stats.nodes <= 1000, "{}", out.stats.nodes);
    // Two trees from the start (B2U-RRT's goal tree has a root too): one node is no budget.
    let one = params_for(
        "b2u-rrt",
        Preset::Default,
        [("max_nodes", ParamValue::Whole(1))],
    );
    assert!(one.unwrap_err().to_string().contains("max_nodes"));
    let two = params_for(
        "b2u-rrt",
        Preset::Default,
        [("max_nodes", ParamValue::Whole(2))],
    );
    let out = solve(&p, &two.unwrap(), Options::seed(1), &mut || false).unwrap();
    assert!(out.stats.nodes <= 2, "{}", out.stats.nodes);
}

#[test]
fn a_goal_is_accepted_wherever_the_footprint_fits_in_its_region() {
    // The centre by the border: a disk of radius 2 does not fit on (99.5, 50), but does
    // at (90, 50), inside the goal disk of radius 10. Every planner reaches the region.
    let open = World::new([0.0, 0.0, 100.0, 100.0], None, &Shapes::default()).unwrap();
    let disk = Robot::new(Footprint::Disk { radius: 2.0 }, BUNDLED_LIMITS).unwrap();
    let goal = GoalRegion::new([99.5, 50.0], 10.0, None, None, None, None).unwrap();
    let start = State::new(20.0, 50.0, 0.0, 0.0, 0.0);
    let p = Problem::new(&open, &disk, start, goal).unwrap();
    let [x, y, _] = p.goal_pose;
    assert!(goal.contains(&State::new(x, y, 0.0, 0.0, 0.0)) && x < 98.0);
    for info in PLANNERS {
        let params = params_for(info.name, Preset::Default, []).unwrap();
        let out = solve(&p, &params, Options::seed(2), &mut || false).unwrap();
        assert!(out.solved(), "{}", info.name);
        assert!(goal.contains(out.path.last().unwrap()), "{}", info.name);
    }
    // A 20 x 2 box in a corridor 10 wide: the goal heading (0.6 rad) does not fit, but a
    // heading its tolerance (0.7) admits, near 0, does.
    let shapes = Shapes {
        rectangles: vec![[0.0, 0.0, 100.0, 45.0], [0.0, 55.0, 100.0, 100.0]],
        ..Default::default()
    };
    let corridor = World::new([0.0, 0.0, 100.0, 100.0], None, &shapes).unwrap();
    let boxy = Footprint::Rectangle {
        length: 20.0,
        width: 2.0,
    };
    let boxy = Robot::new(boxy, BUNDLED_LIMITS).unwrap();
    let goal = GoalRegion::new([50.0, 50.0], 1.0, Some(0.6), Some(0.7), None, None).unwrap();
    let p = Problem::new(&corridor, &boxy, start, goal).unwrap();
    assert!(goal.contains(&State::new(50.0, 50.0, p.goal_pose[2], 0.0, 0.0)));
    let nowhere = GoalRegion::new([50.0, 50.0], 1.0, Some(1.5), Some(0.2), None, None).unwrap();
    let e = Problem::new(&corridor, &boxy, start, nowhere).unwrap_err();
    assert!(
        e.to_string().contains("everywhere in the goal region"),
        "{e}"
    );
}

#[test]
fn every_planners_path_is_certified_as_the_smoother_checks_its_input() {
    let w = world();
    let r = robot();
    let p = Problem::new(&w, &r, START, GOAL).unwrap();
    let model = mtrrt_core::model::Unicycle { limits: r.limits };
    let valid = mtrrt_core::validity::WorldValidity {
        world: &w,
        robot: &r,
    };
    for info in PLANNERS {
        let params = params_for(info.name, Preset::Default, []).unwrap();
        let out = solve(&p, &params, Options::seed(3), &mut || false).unwrap();
        assert!(out.solved(), "{}", info.name);
        let certified = mtrrt_core::smooth::certify(&model, &valid, &START, &GOAL, &out.path);
        assert_eq!(certified, Ok(()), "{}", info.name);
        let mut broken = out.path.clone();
        broken.remove(broken.len() / 2);
        assert!(mtrrt_core::smooth::certify(&model, &valid, &START, &GOAL, &broken).is_err());
    }
}

#[test]
fn contacts_queued_while_planting_wait_for_the_budget() {
    // Planting many trees queues a contact for each tree met; once the budget ends during
    // planting, none of them may still be worked through (merges, segment checks).
    let w = world();
    let r = robot();
    let p = Problem::new(&w, &r, START, GOAL).unwrap();
    let pairs = [("initial_trees", ParamValue::Whole(100_000))];
    let params = params_for("mt-rrt", Preset::Default, pairs).unwrap();
    let out = solve(&p, &params, Options::seed(1), &mut stop_at_call(400)).unwrap();
    assert_eq!(out.status, mtrrt_core::Status::Cancelled);
    let extra = |name: &str| out.stats.extras.iter().find(|e| e.0 == name).unwrap().1;
    assert!(extra("heuristic_trees_created") > 100.0);
    assert_eq!(extra("heuristic_trees_merged"), 0.0);
    assert_eq!(extra("invalid_heuristic_connections"), 0.0);
}

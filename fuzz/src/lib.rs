//! Fuzz cases for mtrrt-core's input-facing side, shared by the cargo-fuzz targets and
//! the `soak` driver (random bytes without libFuzzer). Each case turns bytes into inputs
//! the way a hostile file or caller could, and must never panic: bad input is an `Err`.

use mtrrt_core::{
    params_for, solve, Footprint, GoalRegion, Limits, Options, ParamValue, Preset, Problem, Raster, Robot,
    Shapes, State, World, PLANNERS,
};

/// Reads values out of fuzz bytes; past the end it reads zeros.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    pub fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((b, rest)) => {
                self.0 = rest;
                *b
            }
            None => 0,
        }
    }

    /// A small whole number below `n`.
    pub fn below(&mut self, n: usize) -> usize {
        (usize::from(self.u8()) << 8 | usize::from(self.u8())) % n.max(1)
    }

    /// An f64 that is often tame and sometimes hostile (NaN, inf, huge, tiny, raw bits).
    pub fn f64(&mut self) -> f64 {
        match self.u8() % 8 {
            0 => f64::from_bits(u64::from_le_bytes(std::array::from_fn(|_| self.u8()))),
            1 => [
                f64::NAN,
                f64::INFINITY,
                -f64::INFINITY,
                1e308,
                -1e308,
                1e155,
                1e-300,
                0.0,
            ][usize::from(self.u8() % 8)],
            2 => f64::from(self.u8() as i8) * 1e12,
            _ => f64::from(i16::from_le_bytes([self.u8(), self.u8()])) / 64.0,
        }
    }
}

fn limits(b: &mut Bytes) -> Limits {
    Limits {
        v_min: b.f64(),
        v_max: b.f64(),
        omega_max: b.f64(),
        a_v: b.f64(),
        a_omega: b.f64(),
        dt: b.f64(),
    }
}

fn footprint(b: &mut Bytes) -> Footprint {
    match b.u8() % 3 {
        0 => Footprint::Disk { radius: b.f64() },
        1 => Footprint::Rectangle {
            length: b.f64(),
            width: b.f64(),
        },
        _ => Footprint::Polygon {
            vertices: (0..b.below(8)).map(|_| [b.f64(), b.f64()]).collect(),
        },
    }
}

fn robot(b: &mut Bytes) -> Option<Robot> {
    let fp = footprint(b);
    let lim = if b.u8() % 2 == 0 {
        mtrrt_core::BUNDLED_LIMITS
    } else {
        limits(b)
    };
    Robot::new(fp, lim).ok()
}

/// World construction from hostile bounds, raster and shapes; then queries on it.
pub fn world_case(data: &[u8]) {
    let mut b = Bytes(data);
    let rows = b.below(40);
    let cols = b.below(40);
    let cells: Vec<bool> = (0..rows * cols).map(|_| b.u8() % 4 == 0).collect();
    let resolution = if b.u8() % 2 == 0 { 1.0 } else { b.f64() };
    let origin = [b.f64(), b.f64()];
    let mut bounds = [b.f64(), b.f64(), b.f64(), b.f64()];
    if b.u8() % 2 == 0 {
        // Mostly consistent with the raster, so building gets past the checks.
        bounds = [
            origin[0],
            origin[1],
            origin[0] + cols as f64 * resolution,
            origin[1] + rows as f64 * resolution,
        ];
    }
    let shapes = Shapes {
        rectangles: (0..b.below(4))
            .map(|_| [b.f64(), b.f64(), b.f64(), b.f64()])
            .collect(),
        circles: (0..b.below(4))
            .map(|_| [b.f64(), b.f64(), b.f64()])
            .collect(),
        polygons: (0..b.below(3))
            .map(|_| (0..b.below(7)).map(|_| [b.f64(), b.f64()]).collect())
            .collect(),
    };
    let raster = Raster {
        cells: &cells,
        rows,
        cols,
        resolution,
        origin,
    };
    let with_raster = b.u8() % 2 == 0;
    let mut polls = 0;
    let built = World::build(bounds, with_raster.then_some(&raster), &shapes, &mut || {
        polls += 1;
        false
    });
    let Ok(world) = built else { return };
    let Some(r) = robot(&mut b) else { return };
    let wb = world.bounds();
    for _ in 0..8 {
        let (u, v) = (f64::from(b.u8()) / 255.0, f64::from(b.u8()) / 255.0);
        let s = State::new(
            wb[0] + u * (wb[2] - wb[0]),
            wb[1] + v * (wb[3] - wb[1]),
            b.f64(),
            0.0,
            0.0,
        );
        let _ = world.pose_free(&r, &s);
        let _ = world.clearance(&r, &s);
        let (vel, om, t) = (b.f64(), b.f64(), b.f64().abs().min(10.0));
        if vel.is_finite() && om.is_finite() && t.is_finite() {
            let _ = world.motion_free(&r, &s, vel.clamp(-1e6, 1e6), om.clamp(-1e3, 1e3), t);
        }
    }
}

const NAMES: [&str; 18] = [
    "max_iterations",
    "time_limit",
    "goal_bias",
    "n_v",
    "n_omega",
    "w1",
    "w2",
    "connect_radius",
    "gmm_nodes",
    "gmm_sigma_x",
    "gmm_sigma_y",
    "guidance",
    "initial_trees",
    "guided_extensions",
    "goal_tree_step",
    "heuristic_probability",
    "lambda",
    "",
];

/// One small scene for every plan case (built once: building is `world_case`'s job).
fn world() -> &'static World {
    static WORLD: std::sync::OnceLock<World> = std::sync::OnceLock::new();
    WORLD.get_or_init(|| {
        let shapes = Shapes {
            rectangles: vec![[4.0, 0.0, 5.0, 6.0]],
            circles: vec![[7.0, 7.0, 1.0]],
            ..Default::default()
        };
        World::new([0.0, 0.0, 10.0, 10.0], None, &shapes).expect("a valid scene")
    })
}

/// What the Python loaders hand the core: parameters, robot, start and goal, a short plan.
pub fn native_case(data: &[u8]) {
    let mut b = Bytes(data);
    let mut pairs: Vec<(&str, ParamValue)> = Vec::new();
    for _ in 0..b.below(6) {
        let name = NAMES[b.below(NAMES.len())];
        let value = match b.u8() % 4 {
            0 => ParamValue::Text(["follow", "gmm", "abc", ""][b.below(4)].to_string()),
            1 => ParamValue::Whole(u64::from(b.u8()) << (b.u8() % 64)),
            _ => ParamValue::Number(b.f64()),
        };
        pairs.push((name, value));
    }
    let planner = ["rrt", "b2u-rrt", "mt-rrt", "sst", "kpiece", "nope"][b.below(6)];
    let params = params_for(planner, Preset::Default, pairs);
    let _ = mtrrt_core::polygon::convex_ccw(
        "fuzz",
        &(0..b.below(9))
            .map(|_| [b.f64(), b.f64()])
            .collect::<Vec<_>>(),
    );
    let Some(r) = robot(&mut b) else { return };
    let Ok(mut params) = params else { return };
    // Keep runs short: the budget, not the fuzzer, is what would stop a long search.
    let caps: [(&str, u64); 6] = [
        ("max_iterations", 200),
        ("initial_trees", 8),
        ("guided_extensions", 50),
        ("stall_after", 50),
        ("n_v", 8),
        ("n_omega", 8),
    ];
    for (name, cap) in caps {
        if params.names().contains(&name) {
            let v = params.whole(name).min(cap);
            params
                .set(name, &ParamValue::Whole(v))
                .expect("a capped value is in range");
        }
    }
    let world = world();
    let start = State::new(b.f64(), b.f64(), b.f64(), b.f64(), b.f64());
    let goal = GoalRegion {
        centre: [b.f64(), b.f64()],
        radius: b.f64(),
        heading: (b.u8() % 2 == 0).then(|| (b.f64(), b.f64())),
        speed: (b.u8() % 2 == 0).then(|| b.f64()),
        turn_rate: (b.u8() % 2 == 0).then(|| b.f64()),
    };
    let Ok(problem) = Problem::new(world, &r, start, goal) else {
        return;
    };
    let _ = solve(
        &problem,
        &params,
        Options::seed(u64::from(b.u8())),
        &mut || false,
    );
    debug_assert!(PLANNERS.len() >= 5);
}

//! Criterion benches of the hot loop on the bundled maze (maps/maze.png):
//! one full extension, nearest-neighbour query, arc check, GMM sampling,
//! tree merging, at tree sizes 10^3 to 10^6.
//!
//! Run: `cargo bench -p mtrrt-core --bench hot_loop`

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};
use mtrrt_core::controls::GridControls;
use mtrrt_core::extend::{cheapest, CostWeights};
use mtrrt_core::model::Unicycle;
use mtrrt_core::robot::propagate;
use mtrrt_core::sampling::{uniform, Gmm};
use mtrrt_core::tree::{Forest, KinoTree};
use mtrrt_core::validity::{Validity, WorldValidity};
use mtrrt_core::{Footprint, Raster, Robot, Shapes, State, World, BUNDLED_LIMITS};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

const SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

/// The maze's occupancy, row 0 at the top, as (cells, rows, cols).
fn maze_cells() -> (Vec<bool>, usize, usize) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/maze.png");
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).expect("maps/maze.png"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    let channels = info.color_type.samples();
    let (w, h) = (info.width as usize, info.height as usize);
    // ROS rule with the defaults: occupied where (255 - v) / 255 > 0.65 or unknown.
    let cells: Vec<bool> = (0..w * h)
        .map(|k| (255.0 - f64::from(buf[k * channels])) / 255.0 > 0.196)
        .collect();
    (cells, h, w)
}

fn maze() -> World {
    let (cells, h, w) = maze_cells();
    let raster = Raster {
        cells: &cells,
        rows: h,
        cols: w,
        resolution: 1.0,
        origin: [0.0, 0.0],
    };
    World::new(
        [0.0, 0.0, w as f64, h as f64],
        Some(&raster),
        &Shapes::default(),
    )
    .expect("a world")
}

/// Two ways to hold a raster's obstacles: parry `Voxels`, or merged rectangles in a
/// `Compound`. Voxels answer intersection tests but (parry 0.25) no distance queries, so
/// both are timed on the one query they share: a disk at a pose against the map.
fn raster_shapes(c: &mut Criterion, poses: &[State]) {
    use nalgebra::{Isometry2, Point2, Vector2};
    use parry2d::query::intersection_test;
    use parry2d::shape::{Ball, Compound, SharedShape, Voxels};

    let (cells, rows, cols) = maze_cells();
    let raster = Raster {
        cells: &cells,
        rows,
        cols,
        resolution: 1.0,
        origin: [0.0, 0.0],
    };
    let parts = mtrrt_core::world::merge_occupied_cells(&raster)
        .into_iter()
        .map(|r| {
            let iso = Isometry2::translation(0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]));
            (
                iso,
                SharedShape::cuboid(0.5 * (r[2] - r[0]), 0.5 * (r[3] - r[1])),
            )
        })
        .collect();
    let compound = Compound::new(parts);
    let voxel_points: Vec<Point2<i32>> = (0..rows * cols)
        .filter(|&k| cells[k])
        .map(|k| Point2::new((k % cols) as i32, (rows - 1 - k / cols) as i32))
        .collect();
    let voxels = Voxels::new(Vector2::new(1.0, 1.0), &voxel_points);
    let ball = Ball::new(4.0);
    let id = Isometry2::identity();
    let mut g = c.benchmark_group("raster_shape_intersection");
    g.bench_function("merged_rectangles", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % poses.len();
            let p = Isometry2::translation(poses[k].x, poses[k].y);
            black_box(intersection_test(&p, &ball, &id, &compound).unwrap_or(true))
        })
    });
    g.bench_function("voxels", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % poses.len();
            // Voxel centres sit at integer coordinates: shift by half a pixel.
            let p = Isometry2::translation(poses[k].x - 0.5, poses[k].y - 0.5);
            black_box(intersection_test(&p, &ball, &id, &voxels).unwrap_or(true))
        })
    });
    g.finish();
}

fn robot() -> Robot {
    Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).expect("a robot")
}

/// Random free states with random in-limit controls.
fn free_states(world: &World, robot: &Robot, n: usize, rng: &mut ChaCha8Rng) -> Vec<State> {
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let p = uniform(rng, world.bounds());
        let s = State::new(
            p[0],
            p[1],
            rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            rng.random_range(0.0..20.0),
            rng.random_range(-1.5..1.5),
        );
        if world.pose_free(robot, &s) {
            out.push(s);
        }
    }
    out
}

fn tree_of(states: &[State]) -> KinoTree {
    let mut t = KinoTree::new(states[0]);
    for s in &states[1..] {
        t.push(*s, 0, 0);
    }
    t
}

/// The maze, the bundled robot, 10^6 random free states and 4096 random targets.
struct Scene {
    world: World,
    robot: Robot,
    all: Vec<State>,
    targets: Vec<[f64; 2]>,
    rng: ChaCha8Rng,
}

fn scene() -> Scene {
    let world = maze();
    let robot = robot();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let all = free_states(&world, &robot, *SIZES.last().unwrap(), &mut rng);
    let targets = (0..4096)
        .map(|_| uniform(&mut rng, world.bounds()))
        .collect();
    Scene {
        world,
        robot,
        all,
        targets,
        rng,
    }
}

/// One extension at each tree size: nearest, 5 x 5 candidates through the planners'
/// pieces (`GridControls`, `Unicycle`), arc check; Alg. 2 without the node insertion.
fn extend(c: &mut Criterion, sc: &mut Scene) {
    let mut grid = GridControls::new(5, 5, false);
    let weights = CostWeights {
        w1: 1.0,
        w2: 0.3,
        inv_scale: 1.0 / 580.0,
    };
    let model = Unicycle {
        limits: BUNDLED_LIMITS,
    };
    let valid = WorldValidity {
        world: &sc.world,
        robot: &sc.robot,
    };
    let mut g = c.benchmark_group("extend");
    for &n in &SIZES {
        let tree = tree_of(&sc.all[..n]);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) % sc.targets.len();
                let (near, _) = tree.nearest(sc.targets[k]);
                let s = tree.state(near);
                let new = cheapest(&model, &mut grid, &mut sc.rng, &s, sc.targets[k], &weights);
                black_box(valid.arc_free(&s, &new, 0.5))
            })
        });
    }
    g.finish();
}

/// Nearest-neighbour queries and batched insertions at each tree size.
fn tree_queries(c: &mut Criterion, sc: &Scene) {
    let mut g = c.benchmark_group("nearest");
    for &n in &SIZES {
        let tree = tree_of(&sc.all[..n]);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) % sc.targets.len();
                black_box(tree.nearest(sc.targets[k]))
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("insert");
    for &n in &SIZES {
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter_batched(
                || tree_of(&sc.all[..n]),
                |mut tree| {
                    for s in &sc.all[..256] {
                        tree.push(*s, 0, 0);
                    }
                    tree
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

/// Arc and pose checks of random free states, and a GMM sample.
fn checks(c: &mut Criterion, sc: &mut Scene) {
    let controls: Vec<(State, f64, f64)> = sc.all[..4096]
        .iter()
        .map(|s| {
            let e = propagate(s, s.v, s.omega, 0.5);
            (*s, e.v, e.omega)
        })
        .collect();
    let (world, robot) = (&sc.world, &sc.robot);
    c.bench_function("arc_check/maze", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % controls.len();
            let (s, v, w) = controls[k];
            black_box(world.motion_free(robot, &s, v, w, 0.5))
        })
    });
    c.bench_function("pose_check/maze", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % sc.all.len().min(4096);
            black_box(world.pose_free(robot, &sc.all[k]))
        })
    });
    let gmm = Gmm::new(
        sc.all[..20].iter().map(|s| [s.x, s.y]).collect(),
        [5.0, 5.0],
    );
    c.bench_function("gmm_sample/kappa20", |b| {
        b.iter(|| black_box(gmm.sample(&mut sc.rng)))
    });
}

/// Merging two chains of n/2 nodes: the smaller is re-rooted along its full depth.
fn merge(c: &mut Criterion, sc: &Scene) {
    let all = &sc.all;
    let mut g = c.benchmark_group("merge");
    for &n in &SIZES[..3] {
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter_batched(
                || {
                    let mut f = Forest::new();
                    let (ta, mut a) = f.new_tree([all[0].x, all[0].y], 0);
                    for s in &all[1..n / 2] {
                        a = f.add_node(ta, a, [s.x, s.y], 0);
                    }
                    let (tb, mut bn) = f.new_tree([all[n / 2].x, all[n / 2].y], 0);
                    for s in &all[n / 2 + 1..n] {
                        bn = f.add_node(tb, bn, [s.x, s.y], 0);
                    }
                    (f, a, bn)
                },
                |(mut f, a, bn)| {
                    f.merge(a, bn);
                    f
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

fn benches(c: &mut Criterion) {
    let mut sc = scene();
    extend(c, &mut sc);
    tree_queries(c, &sc);
    checks(c, &mut sc);
    // Uniform poses: free and colliding as they come.
    let uniform_poses: Vec<State> = sc
        .targets
        .iter()
        .map(|t| State::new(t[0], t[1], 0.0, 0.0, 0.0))
        .collect();
    raster_shapes(c, &uniform_poses);
    merge(c, &sc);
}

criterion_group!(hot_loop, benches);
criterion_main!(hot_loop);

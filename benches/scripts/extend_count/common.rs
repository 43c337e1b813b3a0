use mtrrt_core::sampling::uniform;
use mtrrt_core::{Footprint, Raster, Robot, Shapes, State, World, BUNDLED_LIMITS};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn maze() -> World {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/maze.png");
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let (w, h) = (info.width as usize, info.height as usize);
    let cells: Vec<bool> = (0..w * h).map(|k| (255.0 - f64::from(buf[k * ch])) / 255.0 > 0.196).collect();
    let raster = Raster { cells: &cells, rows: h, cols: w, resolution: 1.0, origin: [0.0, 0.0] };
    World::new([0.0, 0.0, w as f64, h as f64], Some(&raster), &Shapes::default()).unwrap()
}

fn setup(n: usize) -> (World, Robot, Vec<State>, Vec<[f64; 2]>, ChaCha8Rng) {
    let world = maze();
    let robot = Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut all = Vec::new();
    while all.len() < n {
        let p = uniform(&mut rng, world.bounds());
        let s = State::new(p[0], p[1], rng.random_range(-3.14..3.14), rng.random_range(0.0..20.0), rng.random_range(-1.5..1.5));
        if world.pose_free(&robot, &s) { all.push(s); }
    }
    let targets = (0..4096).map(|_| uniform(&mut rng, world.bounds())).collect();
    (world, robot, all, targets, rng)
}

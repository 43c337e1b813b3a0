include!("common.rs");
use mtrrt_core::extend::{best_candidate, ControlGrid};
use mtrrt_core::tree::KinoTree;
fn main() {
    let reps: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let (world, robot, all, targets, _rng) = setup(100_000);
    let mut tree = KinoTree::new(all[0]);
    for s in &all[1..] { tree.push(*s, 0); }
    let grid = ControlGrid { n_v: 5, n_omega: 5, w1: 1.0, w2: 0.3 };
    let mut free = 0;
    for k in 0..reps {
        let t = targets[k % targets.len()];
        let (near, _) = tree.nearest(t);
        let s = tree.state(near);
        let new = best_candidate(&robot, &s, t, &grid, 1.0 / 580.0);
        free += usize::from(world.arc_free(&robot, &s, &new, 0.5));
    }
    println!("{free}");
}

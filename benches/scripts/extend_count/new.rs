include!("common.rs");
use mtrrt_core::controls::GridControls;
use mtrrt_core::extend::{cheapest, CostWeights};
use mtrrt_core::model::Unicycle;
use mtrrt_core::tree::KinoTree;
use mtrrt_core::validity::{Validity, WorldValidity};
fn main() {
    let reps: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let (world, robot, all, targets, mut rng) = setup(100_000);
    let mut tree = KinoTree::new(all[0]);
    for s in &all[1..] { tree.push(*s, 0, 0); }
    let mut grid = GridControls::new(5, 5, false);
    let w = CostWeights { w1: 1.0, w2: 0.3, inv_scale: 1.0 / 580.0 };
    let model = Unicycle { limits: BUNDLED_LIMITS };
    let valid = WorldValidity { world: &world, robot: &robot };
    let mut free = 0;
    for k in 0..reps {
        let t = targets[k % targets.len()];
        let (near, _) = tree.nearest(t);
        let s = tree.state(near);
        let new = cheapest(&model, &mut grid, &mut rng, &s, t, &w);
        free += usize::from(valid.arc_free(&s, &new, 0.5));
    }
    println!("{free}");
}

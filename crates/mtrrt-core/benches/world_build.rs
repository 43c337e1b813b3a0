//! Criterion bench of world building on 4000 x 4000 rasters: random blocks and 10 %
//! pixel noise, the worst cases for the box merge and the distance transform.
//!
//! Run: `cargo bench -p mtrrt-core --bench world_build`
//! Peak memory: `python tools/world_build_rss.py` (docs/RELIABILITY.md).

use criterion::{criterion_group, criterion_main, Criterion};
use mtrrt_core::{Raster, Shapes, World};
use std::hint::black_box;

const SIDE: usize = 4000;

/// xorshift64: a fixed, dependency-free stream.
struct Xs(u64);

impl Xs {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// 10 % of the pixels occupied, independently.
pub fn noise(side: usize) -> Vec<bool> {
    let mut r = Xs(0x2545_F491_4F6C_DD1D);
    (0..side * side)
        .map(|_| r.next().is_multiple_of(10))
        .collect()
}

/// 2000 random axis-aligned blocks of 10..110 pixels a side.
pub fn blocks(side: usize) -> Vec<bool> {
    let mut r = Xs(0x9E37_79B9_7F4A_7C15);
    let mut cells = vec![false; side * side];
    for _ in 0..2000 {
        let (w, h) = (10 + r.next() as usize % 100, 10 + r.next() as usize % 100);
        let (c0, r0) = (
            r.next() as usize % (side - w),
            r.next() as usize % (side - h),
        );
        for row in r0..r0 + h {
            cells[row * side + c0..row * side + c0 + w].fill(true);
        }
    }
    cells
}

fn build(cells: &[bool]) -> World {
    let raster = Raster {
        cells,
        rows: SIDE,
        cols: SIDE,
        resolution: 1.0,
        origin: [0.0, 0.0],
    };
    World::new(
        [0.0, 0.0, SIDE as f64, SIDE as f64],
        Some(&raster),
        &Shapes::default(),
    )
    .expect("a world")
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("world_build_4000");
    g.sample_size(10);
    let cells = blocks(SIDE);
    g.bench_function("blocks", |b| b.iter(|| black_box(build(&cells))));
    let cells = noise(SIDE);
    g.bench_function("noise10", |b| b.iter(|| black_box(build(&cells))));
    g.finish();
}

criterion_group!(world_build, benches);
criterion_main!(world_build);

//! Trees (arenas of nodes with parent links) and k-d trees (kiddo) over node positions,
//! and for the pose metric over poses.
//!
//! Nodes that share a position exactly (a robot turning in place) share one
//! k-d tree entry, a *site*: kiddo's mutable tree cannot hold more than a
//! bucket's worth of identical points, and a site keeps nearest-neighbour
//! queries one lookup deep however many headings stand on one spot.

mod coarse;
mod forest;
mod index;
mod kino;

pub use coarse::CoarseGrid;
pub use forest::Forest;
pub use index::PointIndex;
pub use kino::KinoTree;

/// Marks the end of a site's node list, and a node without a parent.
pub const NONE: u32 = u32::MAX;

/// How many of the nodes sharing one spot a nearest query weighs by heading.
pub const SITE_SCAN: usize = 32;

/// Marks a node without a parent.
pub const NO_PARENT: u32 = NONE;

/// A seeded stream of numbers uniform in [0, 1) for the tests: a 64-bit LCG's top 53 bits.
#[cfg(test)]
fn test_uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

//! The nearest-neighbour index over points (kiddo's k-d tree), with its sites.

use super::NONE;
use kiddo::float::kdtree::KdTree;
use kiddo::SquaredEuclidean;
use rustc_hash::FxHashMap;

/// Items are site ids (u32): a node index fits, and a leaf slot is 4 bytes smaller.
type Kd<const K: usize> = KdTree<f64, u32, K, 32, u32>;

/// Nearest-neighbour index over K-D points (positions, or poses with the heading on a
/// circle), each carrying node ids (dense, from 0).
///
/// Nodes on one site form a list, most recent first, threaded through `next`: no
/// allocation per node.
///
/// A tree grows along its own outline, so its points arrive in spatial order, and a k-d
/// tree built incrementally in that order degenerates: kiddo's mutable tree never
/// rebalances, and its leaf cells at the frontier reach far into empty space. The index is
/// therefore rebuilt in a spread order each time its sites double (every site is
/// re-inserted about once in all), which keeps nearest queries cheap as the tree grows.
#[derive(Debug, Clone)]
pub struct PointIndex<const K: usize = 2> {
    pub(super) kd: Kd<K>,
    /// Sites in the k-d tree when it was last rebuilt.
    balanced_at: usize,
    site_of: FxHashMap<[u64; K], u32>,
    head: Vec<u32>,
    pub(super) count: Vec<u32>,
    next: Vec<u32>,
    /// Where each site is (as first inserted).
    pub(super) site_pos: Vec<[f64; K]>,
}

impl<const K: usize> Default for PointIndex<K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const K: usize> PointIndex<K> {
    pub fn new() -> Self {
        PointIndex {
            kd: Kd::new(),
            balanced_at: 0,
            site_of: FxHashMap::default(),
            head: Vec::new(),
            count: Vec::new(),
            next: Vec::new(),
            site_pos: Vec::new(),
        }
    }

    fn key(p: [f64; K]) -> [u64; K] {
        // +0.0 and -0.0 are one position.
        p.map(|c| (c + 0.0).to_bits())
    }

    pub fn insert(&mut self, p: [f64; K], node: u32) {
        if self.next.len() <= node as usize {
            self.next.resize(node as usize + 1, NONE);
        }
        let next_site = self.head.len() as u32;
        let site = *self.site_of.entry(Self::key(p)).or_insert(next_site);
        if site == next_site {
            self.head.push(NONE);
            self.count.push(0);
            self.site_pos.push(p);
        }
        let s = site as usize;
        let new_site = self.count[s] == 0;
        if new_site {
            self.kd.add(&self.site_pos[s], site);
        }
        self.next[node as usize] = self.head[s];
        self.head[s] = node;
        self.count[s] += 1;
        if new_site
            && self.kd.size() as usize >= 2 * self.balanced_at.max(Self::FIRST_REBALANCE / 2)
        {
            self.rebuild();
        }
    }

    /// Removes `node` at `p`; false if it was not there.
    pub fn remove(&mut self, p: [f64; K], node: u32) -> bool {
        let Some(&site) = self.site_of.get(&Self::key(p)) else {
            return false;
        };
        let s = site as usize;
        // Unlink `node` from the site's list.
        let mut link = self.head[s];
        let mut prev = NONE;
        while link != NONE && link != node {
            prev = link;
            link = self.next[link as usize];
        }
        if link == NONE {
            return false;
        }
        let after = self.next[node as usize];
        if prev == NONE {
            self.head[s] = after;
        } else {
            self.next[prev as usize] = after;
        }
        self.count[s] -= 1;
        // kiddo's `remove` can miss a point that sits on a split plane; the index must
        // never keep an empty site, so it is rebuilt from the live ones then.
        if self.count[s] == 0 && self.kd.remove(&self.site_pos[s], site) == 0 {
            self.rebuild();
        }
        true
    }

    /// Sites at which the first rebuild happens (smaller trees are cheap to query anyway).
    const FIRST_REBALANCE: usize = 128;

    /// A fresh k-d tree of the sites that hold nodes, inserted in a spread order: a
    /// stride through them near n/φ (coprime with n) visits every site once and takes
    /// consecutive ones from far apart on the tree's outline, so the splits balance as
    /// they would for random points, with no random numbers drawn.
    fn rebuild(&mut self) {
        let live: Vec<u32> = (0..self.count.len() as u32)
            .filter(|&site| self.count[site as usize] > 0)
            .collect();
        let mut kd = Kd::new();
        for k in spread_order(live.len()) {
            let site = live[k];
            kd.add(&self.site_pos[site as usize], site);
        }
        self.kd = kd;
        self.balanced_at = live.len();
    }

    pub fn is_empty(&self) -> bool {
        self.kd.size() == 0
    }

    /// The nodes of one site, most recent first.
    pub fn site_nodes(&self, site: u32) -> impl Iterator<Item = u32> + '_ {
        let mut n = self.head[site as usize];
        std::iter::from_fn(move || {
            let here = n;
            (here != NONE).then(|| {
                n = self.next[here as usize];
                here
            })
        })
    }

    /// The site nearest to `p` with the squared distance to it.
    pub fn nearest_site(&self, p: [f64; K]) -> Option<(f64, u32)> {
        if self.is_empty() {
            return None;
        }
        let nn = self.kd.nearest_one::<SquaredEuclidean>(&p);
        Some((nn.distance, nn.item))
    }

    /// Calls `f(node, squared distance)` for every node within `radius` of `p`.
    pub fn for_each_within(&self, p: [f64; K], radius: f64, mut f: impl FnMut(u32, f64)) {
        if self.is_empty() {
            return;
        }
        for nn in self
            .kd
            .within_unsorted::<SquaredEuclidean>(&p, radius * radius)
        {
            for node in self.site_nodes(nn.item) {
                f(node, nn.distance);
            }
        }
    }
}

/// 0..n in the order of a stride near n/φ, coprime with n: every index once, consecutive
/// ones far apart.
fn spread_order(n: usize) -> impl Iterator<Item = usize> {
    let mut stride = ((n as f64 * 0.618_033_988_75) as usize) | 1;
    while n > 0 && gcd(stride, n) != 1 {
        stride += 2;
    }
    (0..n).scan(0, move |k, _| {
        let here = *k;
        *k = (*k + stride) % n;
        Some(here)
    })
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::State;
    use crate::tree::{test_uniform, KinoTree};

    #[test]
    fn the_spread_order_visits_every_index_once() {
        for n in 0..1000 {
            let mut seen = vec![false; n];
            for k in spread_order(n) {
                assert!(!seen[k], "n = {n}: {k} twice");
                seen[k] = true;
            }
            assert!(seen.iter().all(|&s| s), "n = {n}: one missed");
        }
    }

    #[test]
    fn the_rebalanced_index_stays_exact_while_a_tree_grows_along_a_spiral() {
        // Points in spatial order (as a tree grows), queried between insertions, so that
        // queries see the index before and after each of its rebuilds.
        let mut t = KinoTree::new(State::new(0.0, 0.0, 0.0, 0.0, 0.0));
        let mut unit = test_uniform(99);
        let mut rnd = move || unit() * 120.0 - 60.0;
        for k in 1..3000u32 {
            let a = f64::from(k) * 0.05;
            t.push(
                State::new(a * a.cos(), a * a.sin(), 0.0, 0.0, 0.0),
                k - 1,
                0,
            );
            if k % 7 == 0 {
                let q = [rnd(), rnd()];
                let (_, d) = t.nearest(q);
                let brute = (0..t.len())
                    .map(|i| (t.states[i].x - q[0]).hypot(t.states[i].y - q[1]))
                    .fold(f64::INFINITY, f64::min);
                assert!((d - brute).abs() < 1e-9, "node {k}: {d} against {brute}");
            }
            assert_eq!(
                t.index().kd.size() as usize,
                t.len(),
                "every site is in the k-d tree"
            );
        }
        assert_eq!(
            t.index().balanced_at,
            2048,
            "rebuilt at 128, 256, ..., 2048 sites"
        );
    }

    /// kiddo can fail to remove a point lying on a split plane; the index must stay exact
    /// anyway, never keeping an empty site for `nearest` to land on.
    #[test]
    fn removing_every_point_empties_the_index() {
        let mut idx = PointIndex::new();
        let mut pts = Vec::new();
        for k in 0..4000u32 {
            // Few distinct x values: many points sit on the planes kiddo splits at.
            let p = [f64::from(k % 7), f64::from(k) * 0.37 % 50.0];
            idx.insert(p, k);
            pts.push(p);
        }
        for (k, p) in pts.iter().enumerate().rev() {
            assert!(idx.remove(*p, k as u32));
            if k % 500 == 0 && k > 0 {
                let live = idx.count.iter().filter(|&&c| c > 0).count();
                assert_eq!(idx.kd.size() as usize, live);
                let (_, site) = idx.nearest_site([3.0, 3.0]).unwrap();
                assert!(idx.count[site as usize] > 0);
            }
        }
        assert!(idx.is_empty());
    }
}

//! The nearest-neighbour index over points (kiddo's k-d tree), with its sites.

use super::NONE;
use kiddo::float::kdtree::KdTree;
use kiddo::SquaredEuclidean;
use rustc_hash::FxHashMap;

/// Marks an emptied site's head (above every node id).
const EMPTY: u32 = 1 << 31;

/// Items are site ids (u32): a node index fits, and a leaf slot is 4 bytes smaller.
type Kd<const K: usize> = KdTree<f64, u32, K, 32, u32>;

/// Nearest-neighbour index over K-D points (positions, or poses with the heading on a
/// circle), each carrying node ids (dense, from 0). The index keeps no copy of the points:
/// its calls take `point(node)`, the owner's point of a node it holds.
///
/// Nodes on exactly one point (a robot turning in place, or one Extend made twice) share
/// one k-d tree entry, a *site*: kiddo's mutable tree cannot hold more than a bucket's
/// worth of identical points, and a site keeps nearest queries one lookup deep however
/// many nodes stand on one spot. Nodes on one site form a list, most recent first,
/// threaded through `next`: no allocation per node.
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
    /// Sites by a hash of their point. An entry is confirmed against the site's point,
    /// so a colliding point just opens a site of its own. An emptied site keeps its
    /// entry, and a node on its point later revives it.
    site_of_point: FxHashMap<u64, u32>,
    /// Each site's most recent node; once the site is empty, EMPTY | its last node (whose
    /// point is the site's).
    head: Vec<u32>,
    /// Each node's next older node on its site.
    next: Vec<u32>,
    /// Each node's site (NONE before it is first indexed).
    site_of: Vec<u32>,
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
            site_of_point: FxHashMap::default(),
            head: Vec::new(),
            next: Vec::new(),
            site_of: Vec::new(),
        }
    }

    /// A hash of a point's coordinates (+0.0 and -0.0 are one point).
    fn key(p: &[f64; K]) -> u64 {
        p.iter().fold(0u64, |h, c| {
            (h.rotate_left(29) ^ (c + 0.0).to_bits()).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        })
    }

    /// The site at exactly `p`, if any (live or emptied).
    fn site_at(&self, p: &[f64; K], point: impl Fn(u32) -> [f64; K]) -> Option<u32> {
        let &site = self.site_of_point.get(&Self::key(p))?;
        (point(self.head[site as usize] & !EMPTY) == *p).then_some(site)
    }

    /// Indexes `node` (at `point(node)`).
    pub fn insert(&mut self, node: u32, point: impl Fn(u32) -> [f64; K]) {
        assert!(node < EMPTY, "node ids stay below 2^31");
        let p = point(node);
        let n = node as usize;
        if self.site_of.len() <= n {
            self.site_of.resize(n + 1, NONE);
            self.next.resize(n + 1, NONE);
        }
        if let Some(site) = self.site_at(&p, &point) {
            let s = site as usize;
            if self.head[s] & EMPTY != 0 {
                self.head[s] = NONE;
                self.kd.add(&p, site);
            }
            self.next[n] = self.head[s];
            self.head[s] = node;
            self.site_of[n] = site;
            return;
        }
        let site = self.head.len() as u32;
        self.head.push(node);
        self.next[n] = NONE;
        self.site_of[n] = site;
        self.site_of_point.insert(Self::key(&p), site);
        self.kd.add(&p, site);
        if self.kd.size() as usize >= 2 * self.balanced_at.max(Self::FIRST_REBALANCE / 2) {
            self.rebuild(point);
        }
    }

    /// Removes `node`; false if it was not indexed.
    pub fn remove(&mut self, node: u32, point: impl Fn(u32) -> [f64; K]) -> bool {
        let site = self.site_of.get(node as usize).copied().unwrap_or(NONE);
        if site == NONE {
            return false;
        }
        let s = site as usize;
        // Unlink `node` from the site's list.
        let mut link = self.head[s];
        let mut prev = NONE;
        while link < EMPTY && link != node {
            prev = link;
            link = self.next[link as usize];
        }
        if link != node {
            return false;
        }
        let after = self.next[node as usize];
        if prev != NONE {
            self.next[prev as usize] = after;
            return true;
        }
        if after != NONE {
            self.head[s] = after;
            return true;
        }
        self.head[s] = EMPTY | node;
        let p = point(node);
        // kiddo's `remove` can miss a point that sits on a split plane; the index must
        // never keep an empty site, so it is rebuilt from the live ones then.
        if self.kd.remove(&p, site) == 0 {
            self.rebuild(point);
        }
        true
    }

    /// Sites at which the first rebuild happens (smaller trees are cheap to query anyway).
    const FIRST_REBALANCE: usize = 128;

    /// A fresh k-d tree of the sites that hold nodes, inserted in a spread order: a
    /// stride through them near n/φ (coprime with n) visits every site once and takes
    /// consecutive ones from far apart on the tree's outline, so the splits balance as
    /// they would for random points, with no random numbers drawn.
    fn rebuild(&mut self, point: impl Fn(u32) -> [f64; K]) {
        let live: Vec<u32> = (0..self.head.len() as u32)
            .filter(|&site| self.head[site as usize] < EMPTY)
            .collect();
        let mut kd = Kd::new();
        for k in spread_order(live.len()) {
            let site = live[k];
            kd.add(&point(self.head[site as usize]), site);
        }
        self.kd = kd;
        self.balanced_at = live.len();
    }

    pub fn is_empty(&self) -> bool {
        self.kd.size() == 0
    }

    /// The most recent node of a site in the k-d tree.
    pub fn site_head(&self, site: u32) -> u32 {
        self.head[site as usize]
    }

    /// The nodes of one site, most recent first.
    pub fn site_nodes(&self, site: u32) -> impl Iterator<Item = u32> + '_ {
        let mut n = self.head[site as usize];
        std::iter::from_fn(move || {
            let here = n;
            (here < EMPTY).then(|| {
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

    /// Sites that hold nodes.
    #[cfg(test)]
    pub(super) fn live_sites(&self) -> usize {
        self.head.iter().filter(|&&h| h < EMPTY).count()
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
                    .map(|i| (t.state(i as u32).x - q[0]).hypot(t.state(i as u32).y - q[1]))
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
        // Few distinct x values: many points sit on the planes kiddo splits at.
        let pts: Vec<[f64; 2]> = (0..4000u32)
            .map(|k| [f64::from(k % 7), f64::from(k) * 0.37 % 50.0])
            .collect();
        let point = |n: u32| pts[n as usize];
        for k in 0..pts.len() as u32 {
            idx.insert(k, point);
        }
        for k in (0..pts.len()).rev() {
            assert!(idx.remove(k as u32, point));
            assert!(!idx.remove(k as u32, point), "removed once only");
            if k % 500 == 0 && k > 0 {
                assert_eq!(idx.kd.size() as usize, idx.live_sites());
                let (_, site) = idx.nearest_site([3.0, 3.0]).unwrap();
                assert!(idx.site_head(site) < EMPTY, "nearest lands on a live site");
            }
        }
        assert!(idx.is_empty());
    }
}

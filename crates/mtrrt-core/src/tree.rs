//! Trees (arenas of nodes with parent links) and k-d trees (kiddo) over node positions,
//! and for the pose metric over poses.
//!
//! Nodes that share a position exactly (a robot turning in place) share one
//! k-d tree entry, a *site*: kiddo's mutable tree cannot hold more than a
//! bucket's worth of identical points, and a site keeps nearest-neighbour
//! queries one lookup deep however many headings stand on one spot.

use crate::robot::{wrap_angle, State};
use kiddo::float::kdtree::KdTree;
use kiddo::SquaredEuclidean;
use rustc_hash::FxHashMap;

type Kd<const K: usize> = KdTree<f64, u64, K, 32, u32>;

/// Marks the end of a site's node list, and a node without a parent.
pub const NONE: u32 = u32::MAX;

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
/// re-inserted about once in all); on maze-long this made nearest queries ~1.6× cheaper.
#[derive(Debug, Clone)]
pub struct PointIndex<const K: usize = 2> {
    kd: Kd<K>,
    /// Sites in the k-d tree when it was last rebuilt.
    balanced_at: usize,
    site_of: FxHashMap<[u64; K], u32>,
    head: Vec<u32>,
    count: Vec<u32>,
    next: Vec<u32>,
    /// Where each site is (as first inserted).
    site_pos: Vec<[f64; K]>,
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
            self.kd.add(&self.site_pos[s], u64::from(site));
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
        // kiddo 5.3's `remove` can miss a point that sits on a split plane; the index must
        // never keep an empty site, so it is rebuilt from the live ones then.
        if self.count[s] == 0 && self.kd.remove(&self.site_pos[s], u64::from(site)) == 0 {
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
            kd.add(&self.site_pos[site as usize], u64::from(site));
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
        Some((nn.distance, nn.item as u32))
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
            for node in self.site_nodes(nn.item as u32) {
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

/// Which cells of a coarse grid over the map hold a point: "no point within r of p" in
/// nine lookups. A k-d tree's nearest query far from all its points is slow (its cells
/// reach into the empty space, and it visits every one nearer than the nearest point),
/// and most samples of a search are far from its tree. Points are only ever added.
#[derive(Debug, Clone)]
pub struct CoarseGrid {
    x0: f64,
    y0: f64,
    cell: f64,
    cols: usize,
    rows: usize,
    marked: Vec<bool>,
}

impl CoarseGrid {
    /// Cells can grow past this many only by growing in size.
    const MAX_CELLS: f64 = (1u64 << 22) as f64;

    /// A grid over `bounds` whose cells are at least `r` wide.
    pub fn new(bounds: [f64; 4], r: f64) -> Self {
        let (w, h) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let cell = r
            .max((w * h / Self::MAX_CELLS).sqrt())
            .max(f64::MIN_POSITIVE);
        let cols = ((w / cell).ceil() as usize).max(1);
        let rows = ((h / cell).ceil() as usize).max(1);
        CoarseGrid {
            x0: bounds[0],
            y0: bounds[1],
            cell,
            cols,
            rows,
            marked: vec![false; cols * rows],
        }
    }

    /// The cell of `p`, clamped to the grid (clamping never separates neighbours).
    fn cell_of(&self, p: [f64; 2]) -> (usize, usize) {
        let i = ((p[0] - self.x0) / self.cell).max(0.0) as usize;
        let j = ((p[1] - self.y0) / self.cell).max(0.0) as usize;
        (i.min(self.cols - 1), j.min(self.rows - 1))
    }

    pub fn mark(&mut self, p: [f64; 2]) {
        let (i, j) = self.cell_of(p);
        self.marked[j * self.cols + i] = true;
    }

    /// False only when no marked point lies within `r` of `p` (r as given to `new`).
    pub fn any_near(&self, p: [f64; 2]) -> bool {
        let (i, j) = self.cell_of(p);
        let rows = j.saturating_sub(1)..=(j + 1).min(self.rows - 1);
        rows.into_iter().any(|jj| {
            let row = &self.marked[jj * self.cols..][..self.cols];
            row[i.saturating_sub(1)..=(i + 1).min(self.cols - 1)]
                .iter()
                .any(|&m| m)
        })
    }
}

/// How many of the nodes sharing one spot a nearest query weighs by heading.
pub const SITE_SCAN: usize = 32;

/// Marks a node without a parent.
pub const NO_PARENT: u32 = NONE;

/// A kinodynamic tree: states reached by constant-control arcs from their parents.
/// States are stored whole (one cache line each): every query reads all five fields.
#[derive(Debug, Clone)]
pub struct KinoTree {
    pub states: Vec<State>,
    pub parent: Vec<u32>,
    /// The iteration (sample count) at which each node was added.
    pub born: Vec<u64>,
    /// Failed Extends from each node (saturating), for retiring nodes that keep failing.
    pub failures: Vec<u16>,
    index: PointIndex,
    indexed: usize,
    /// With a heading weight rho: the same nodes by pose (x, y, rho cos theta,
    /// rho sin theta), so that a sample's heading weighs in the choice of node.
    poses: Option<(PointIndex<4>, f64)>,
}

impl KinoTree {
    pub fn new(root: State) -> Self {
        Self::rooted(root, None)
    }

    /// A tree whose nodes are also indexed by pose, the heading weighing `rho` map units
    /// per radian (for small angles): see `nearest_pose`.
    pub fn with_pose_index(root: State, rho: f64) -> Self {
        Self::rooted(root, Some((PointIndex::new(), rho)))
    }

    fn rooted(root: State, poses: Option<(PointIndex<4>, f64)>) -> Self {
        let mut t = KinoTree {
            states: Vec::new(),
            parent: Vec::new(),
            born: Vec::new(),
            failures: Vec::new(),
            index: PointIndex::new(),
            indexed: 0,
            poses,
        };
        t.push(root, NO_PARENT, 0);
        t
    }

    pub fn has_pose_index(&self) -> bool {
        self.poses.is_some()
    }

    fn pose(s: &State, rho: f64) -> [f64; 4] {
        let (sin, cos) = s.theta.sin_cos();
        [s.x, s.y, rho * cos, rho * sin]
    }

    pub fn len(&self) -> usize {
        self.states.len()
    }

    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    #[inline]
    pub fn state(&self, i: u32) -> State {
        self.states[i as usize]
    }

    pub fn push(&mut self, s: State, parent: u32, born: u64) -> u32 {
        let id = self.states.len() as u32;
        self.states.push(s);
        self.parent.push(parent);
        self.born.push(born);
        self.failures.push(0);
        self.index.insert([s.x, s.y], id);
        if let Some((poses, rho)) = &mut self.poses {
            poses.insert(Self::pose(&s, *rho), id);
        }
        self.indexed += 1;
        id
    }

    /// Takes node `i` out of the nearest-neighbour index (it stays in the tree, so
    /// branches through it remain); the last indexed node is never retired.
    pub fn retire(&mut self, i: u32) -> bool {
        if self.indexed <= 1 {
            return false;
        }
        let s = self.states[i as usize];
        if self.index.remove([s.x, s.y], i) {
            if let Some((poses, rho)) = &mut self.poses {
                let removed = poses.remove(Self::pose(&s, *rho), i);
                debug_assert!(removed, "the two indexes hold the same nodes");
            }
            self.indexed -= 1;
            return true;
        }
        false
    }

    /// The node nearest to the pose (p, theta) by the pose metric, with its distance by
    /// position; by position alone (`nearest`) when the tree has no pose index.
    pub fn nearest_pose(&self, p: [f64; 2], theta: f64) -> (u32, f64) {
        let Some((poses, rho)) = &self.poses else {
            return self.nearest(p);
        };
        let (sin, cos) = theta.sin_cos();
        let (_, site) = poses
            .nearest_site([p[0], p[1], rho * cos, rho * sin])
            .expect("a tree always has its root");
        let n = poses
            .site_nodes(site)
            .next()
            .expect("a site in the k-d tree has nodes");
        let s = &self.states[n as usize];
        (n, (s.x - p[0]).hypot(s.y - p[1]))
    }

    /// Nodes still in the nearest-neighbour index.
    pub fn indexed(&self) -> usize {
        self.indexed
    }

    /// Nearest node to `p` by position; among nodes on one spot, the one whose
    /// heading points most nearly at `p` (of the `SITE_SCAN` most recent there).
    pub fn nearest(&self, p: [f64; 2]) -> (u32, f64) {
        self.nearest_if(p, |_| true)
            .expect("nearest_if accepts every node here")
    }

    /// The node nearest to `p` by position (as `nearest`) when `sees(its position)`
    /// accepts it, else None.
    pub fn nearest_if(
        &self,
        p: [f64; 2],
        sees: impl FnOnce([f64; 2]) -> bool,
    ) -> Option<(u32, f64)> {
        let (d2, site) = self
            .index
            .nearest_site(p)
            .expect("a tree always has its root");
        sees(self.index.site_pos[site as usize]).then(|| (self.facing_on_site(site, p), d2.sqrt()))
    }

    /// The node on `site` whose heading points most nearly at `p` (of the `SITE_SCAN`
    /// most recent there).
    fn facing_on_site(&self, site: u32, p: [f64; 2]) -> u32 {
        let mut nodes = self.index.site_nodes(site);
        let first = nodes.next().expect("a site in the k-d tree has nodes");
        if self.index.count[site as usize] == 1 {
            return first;
        }
        let mut best = first;
        let mut best_err = f64::INFINITY;
        // The nodes of a site share its position exactly, so they share the bearing to p.
        let at = self.index.site_pos[site as usize];
        let bearing = (p[1] - at[1]).atan2(p[0] - at[0]);
        // Only the most recent few: a robot spinning on one spot can leave thousands
        // of nodes there, and weighing them all would make each query linear.
        for n in std::iter::once(first).chain(nodes).take(SITE_SCAN) {
            let s = &self.states[n as usize];
            let err = wrap_angle(bearing - s.theta).abs();
            if err < best_err {
                best_err = err;
                best = n;
            }
        }
        best
    }

    pub fn index(&self) -> &PointIndex {
        &self.index
    }

    /// States from the root to node `i`.
    pub fn branch(&self, mut i: u32) -> Vec<State> {
        let mut out = Vec::new();
        while i != NO_PARENT {
            out.push(self.state(i));
            i = self.parent[i as usize];
        }
        out.reverse();
        out
    }
}

/// Many geometric trees (straight edges) in one arena, sharing one position index.
#[derive(Debug, Clone, Default)]
pub struct Forest {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub parent: Vec<u32>,
    /// Heading the footprint faced on the edge into each node (0 for a root).
    pub theta: Vec<f64>,
    /// The iteration at which each node was added.
    pub born: Vec<u64>,
    /// Which tree each node belongs to; stale for nodes of removed trees.
    pub tree_of: Vec<u32>,
    trees: Vec<Option<Vec<u32>>>,
    index: PointIndex,
    alive: usize,
    /// Undirected edges as half-edge lists (`edge_head[node]` → `edge_to`/`edge_next`):
    /// a merge re-roots parent links but never changes the edge set, so a walk over
    /// a tree from any node needs no per-walk adjacency.
    edge_head: Vec<u32>,
    edge_to: Vec<u32>,
    edge_next: Vec<u32>,
}

impl Forest {
    pub fn new() -> Self {
        Forest {
            index: PointIndex::new(),
            ..Default::default()
        }
    }

    pub fn position(&self, n: u32) -> [f64; 2] {
        [self.x[n as usize], self.y[n as usize]]
    }

    /// Starts a tree rooted at `p`; returns (tree, node).
    pub fn new_tree(&mut self, p: [f64; 2], born: u64) -> (u32, u32) {
        let t = self.trees.len() as u32;
        self.trees.push(Some(Vec::new()));
        self.alive += 1;
        (t, self.add_node(t, NO_PARENT, p, born))
    }

    /// Sets the heading a root was checked at (a root has no edge to face along).
    pub fn set_root_heading(&mut self, root: u32, theta: f64) {
        debug_assert_eq!(self.parent[root as usize], NO_PARENT);
        self.theta[root as usize] = theta;
    }

    /// Direction of the edge from node `from` to `p`.
    fn heading(&self, from: u32, p: [f64; 2]) -> f64 {
        let q = self.position(from);
        (p[1] - q[1]).atan2(p[0] - q[0])
    }

    pub fn add_node(&mut self, tree: u32, parent: u32, p: [f64; 2], born: u64) -> u32 {
        let n = self.x.len() as u32;
        let theta = if parent == NO_PARENT {
            0.0
        } else {
            self.heading(parent, p)
        };
        self.x.push(p[0]);
        self.y.push(p[1]);
        self.theta.push(theta);
        self.born.push(born);
        self.parent.push(parent);
        self.edge_head.push(NONE);
        if parent != NO_PARENT {
            self.add_edge(n, parent);
        }
        self.tree_of.push(tree);
        self.trees[tree as usize]
            .as_mut()
            .expect("adding to a live tree")
            .push(n);
        self.index.insert(p, n);
        n
    }

    pub fn nodes(&self, tree: u32) -> &[u32] {
        self.trees[tree as usize].as_deref().unwrap_or(&[])
    }

    pub fn is_alive(&self, tree: u32) -> bool {
        self.trees[tree as usize].is_some()
    }

    pub fn live_trees(&self) -> usize {
        self.alive
    }

    pub fn tree_ids(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.trees.len() as u32).filter(|&t| self.is_alive(t))
    }

    /// Nearest live node to `p` with its distance.
    pub fn nearest(&self, p: [f64; 2]) -> Option<(u32, f64)> {
        let (d2, site) = self.index.nearest_site(p)?;
        let node = self
            .index
            .site_nodes(site)
            .next()
            .expect("a site in the k-d tree has nodes");
        Some((node, d2.sqrt()))
    }

    /// Calls `f(node, distance)` for live nodes within `radius` of `p`.
    pub fn for_each_within(&self, p: [f64; 2], radius: f64, mut f: impl FnMut(u32, f64)) {
        self.index
            .for_each_within(p, radius, |n, d2| f(n, d2.sqrt()));
    }

    /// Deletes a tree and its nodes from the index.
    pub fn remove_tree(&mut self, tree: u32) {
        if let Some(nodes) = self.trees[tree as usize].take() {
            for n in nodes {
                self.index.remove(self.position(n), n);
            }
            self.alive -= 1;
        }
    }

    fn add_edge(&mut self, a: u32, b: u32) {
        for (from, to) in [(a, b), (b, a)] {
            self.edge_to.push(to);
            self.edge_next.push(self.edge_head[from as usize]);
            self.edge_head[from as usize] = (self.edge_to.len() - 1) as u32;
        }
    }

    /// The nodes joined to `n` by an edge (its parent and its children).
    pub fn neighbours(&self, n: u32) -> impl Iterator<Item = u32> + '_ {
        let mut e = self.edge_head[n as usize];
        std::iter::from_fn(move || {
            (e != NONE).then(|| {
                let to = self.edge_to[e as usize];
                e = self.edge_next[e as usize];
                to
            })
        })
    }

    /// The nodes on the tree path from `from` to `to` (both in one tree), ends included.
    /// (Nodes of two trees have no path: the result then ends at `from`'s root.)
    pub fn path(&self, from: u32, to: u32) -> Vec<u32> {
        let mut to_ancestors = vec![to];
        while let Some(&n) = to_ancestors.last() {
            match self.parent[n as usize] {
                NO_PARENT => break,
                p => to_ancestors.push(p),
            }
        }
        let depth: FxHashMap<u32, usize> = to_ancestors
            .iter()
            .enumerate()
            .map(|(i, &n)| (n, i))
            .collect();
        let mut path = Vec::new();
        let mut cur = from;
        while cur != NO_PARENT {
            if let Some(&i) = depth.get(&cur) {
                path.extend(to_ancestors[..=i].iter().rev());
                return path;
            }
            path.push(cur);
            cur = self.parent[cur as usize];
        }
        debug_assert!(false, "no path from {from} to {to}: two trees");
        path
    }

    /// Joins the trees of `a` and `b` by the edge a–b, the smaller into the larger.
    /// The smaller tree is re-rooted at its joining node, so parent links stay a tree.
    pub fn merge(&mut self, a: u32, b: u32) {
        let (ta, tb) = (self.tree_of[a as usize], self.tree_of[b as usize]);
        debug_assert_ne!(ta, tb);
        let (big, small, keep, join) = if self.nodes(ta).len() >= self.nodes(tb).len() {
            (ta, tb, a, b)
        } else {
            (tb, ta, b, a)
        };
        // Reverse the parent chain from `join` to the small tree's root.
        let mut prev = keep;
        let mut cur = join;
        while cur != NO_PARENT {
            let next = self.parent[cur as usize];
            self.parent[cur as usize] = prev;
            // The edge now runs the other way: the heading faced along it is its direction.
            self.theta[cur as usize] = self.heading(prev, self.position(cur));
            prev = cur;
            cur = next;
        }
        self.add_edge(keep, join);
        let moved = self.trees[small as usize]
            .take()
            .expect("merging a live tree");
        for &n in &moved {
            self.tree_of[n as usize] = big;
        }
        self.trees[big as usize]
            .as_mut()
            .expect("merging into a live tree")
            .extend(moved);
        self.alive -= 1;
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coarse_grid_never_misses_a_point_within_its_radius() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (bounds, r) = ([-3.0, 2.0, 97.0, 52.0], 4.5);
        let mut grid = CoarseGrid::new(bounds, r);
        // Points also outside the bounds: clamping must not hide them.
        let points: Vec<[f64; 2]> = (0..40)
            .map(|_| [rng.random_range(-10.0..105.0), rng.random_range(-5.0..60.0)])
            .collect();
        points.iter().for_each(|&p| grid.mark(p));
        let (mut near, mut ruled_out) = (0, 0);
        for _ in 0..20_000 {
            let q = [rng.random_range(-8.0..103.0), rng.random_range(-3.0..58.0)];
            let within = points.iter().any(|p| (p[0] - q[0]).hypot(p[1] - q[1]) <= r);
            assert!(
                grid.any_near(q) || !within,
                "missed a point within {r} of {q:?}"
            );
            near += usize::from(within);
            ruled_out += usize::from(!grid.any_near(q));
        }
        // Both cases occur, and the grid rules out most queries with nothing near.
        assert!(
            near > 500 && ruled_out > 5_000,
            "{near} near, {ruled_out} ruled out"
        );
    }

    #[test]
    fn many_nodes_on_one_spot_do_not_break_the_index() {
        let mut t = KinoTree::new(State::new(1.0, 1.0, 0.0, 0.0, 0.0));
        for k in 0..200 {
            t.push(State::new(1.0, 1.0, 1.0 + 0.01 * k as f64, 0.0, 0.5), 0, 0);
        }
        t.push(State::new(5.0, 1.0, 0.0, 0.0, 0.0), 0, 0);
        // The sample sits at bearing 2.8 from (1, 1): among the 32 most recent headings
        // there (2.68 ..= 2.99) the one nearest 2.8 wins.
        let (n, d) = t.nearest([1.0 + 2.0 * 2.8f64.cos(), 1.0 + 2.0 * 2.8f64.sin()]);
        assert!((d - 2.0).abs() < 1e-12);
        let theta = t.states[n as usize].theta;
        assert!((theta - 2.8).abs() < 0.006, "{theta}");
        assert_eq!(t.nearest([4.0, 1.0]).0, 201);
    }

    #[test]
    fn nearest_matches_brute_force() {
        let mut t = KinoTree::new(State::new(0.0, 0.0, 0.0, 0.0, 0.0));
        let mut unit = test_uniform(12345);
        let mut rnd = move || unit() * 100.0;
        for _ in 0..2000 {
            let (x, y) = (rnd(), rnd());
            t.push(State::new(x, y, 0.0, 0.0, 0.0), 0, 0);
        }
        for _ in 0..200 {
            let q = [rnd(), rnd()];
            let (_, d) = t.nearest(q);
            let brute = (0..t.len())
                .map(|i| (t.states[i].x - q[0]).hypot(t.states[i].y - q[1]))
                .fold(f64::INFINITY, f64::min);
            assert!((d - brute).abs() < 1e-9);
        }
    }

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
                t.index.kd.size() as usize,
                t.len(),
                "every site is in the k-d tree"
            );
        }
        assert_eq!(
            t.index.balanced_at, 2048,
            "rebuilt at 128, 256, ..., 2048 sites"
        );
    }

    #[test]
    fn nearest_pose_matches_brute_force_and_forgets_retired_nodes() {
        use rand::{Rng, SeedableRng};
        let rho = 7.0;
        let mut t = KinoTree::with_pose_index(State::new(0.0, 0.0, 0.0, 0.0, 0.0), rho);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
        let mut rnd = || rng.random::<f64>();
        for _ in 0..2000 {
            let s = State::new(100.0 * rnd(), 100.0 * rnd(), 6.0 * rnd() - 3.0, 0.0, 0.0);
            t.push(s, 0, 0);
        }
        let mut retired = vec![false; t.len()];
        for i in (1..t.len()).step_by(3) {
            assert!(t.retire(i as u32));
            retired[i] = true;
        }
        let pose_d = |s: &State, q: [f64; 2], th: f64| {
            let (dx, dy) = (s.x - q[0], s.y - q[1]);
            let (dc, ds) = (
                rho * (s.theta.cos() - th.cos()),
                rho * (s.theta.sin() - th.sin()),
            );
            (dx * dx + dy * dy + dc * dc + ds * ds).sqrt()
        };
        let mut differs = 0;
        for _ in 0..300 {
            let (q, th) = ([100.0 * rnd(), 100.0 * rnd()], 6.0 * rnd() - 3.0);
            let (n, d) = t.nearest_pose(q, th);
            let brute = (0..t.len())
                .filter(|&i| !retired[i])
                .map(|i| pose_d(&t.states[i], q, th))
                .fold(f64::INFINITY, f64::min);
            let s = t.states[n as usize];
            assert!(!retired[n as usize]);
            assert!((pose_d(&s, q, th) - brute).abs() < 1e-9);
            assert!((d - (s.x - q[0]).hypot(s.y - q[1])).abs() < 1e-12);
            differs += usize::from(n != t.nearest(q).0);
        }
        // The heading changes the choice for most queries at this weight.
        assert!(differs > 100, "{differs}");
    }

    #[test]
    fn merge_reroots_the_smaller_tree_and_remove_clears_the_index() {
        let mut f = Forest::new();
        let (ta, a0) = f.new_tree([0.0, 0.0], 0);
        let a1 = f.add_node(ta, a0, [1.0, 0.0], 0);
        let a2 = f.add_node(ta, a1, [2.0, 0.0], 0);
        let (tb, b0) = f.new_tree([10.0, 0.0], 0);
        let b1 = f.add_node(tb, b0, [9.0, 0.0], 0);
        f.merge(a2, b1);
        assert_eq!(f.live_trees(), 1);
        assert!(!f.is_alive(tb));
        assert_eq!(f.nodes(ta).len(), 5);
        // b1 now hangs from a2, and b0 from b1: one root left, no cycles.
        assert_eq!(f.parent[b1 as usize], a2);
        assert_eq!(f.parent[b0 as usize], b1);
        let mut around_b1: Vec<u32> = f.neighbours(b1).collect();
        around_b1.sort_unstable();
        assert_eq!(around_b1, vec![a2, b0]);
        // Headings follow the edges as they now run: a2 -> b1 -> b0 points +x.
        assert_eq!(f.theta[b1 as usize], 0.0);
        assert_eq!(f.theta[b0 as usize], 0.0);
        assert_eq!(f.theta[a1 as usize], 0.0);
        let roots = f
            .nodes(ta)
            .iter()
            .filter(|&&n| f.parent[n as usize] == NO_PARENT)
            .count();
        assert_eq!(roots, 1);
        // Paths run along the edges, through the re-rooted part too, both ways.
        assert_eq!(f.path(b0, a0), vec![b0, b1, a2, a1, a0]);
        assert_eq!(f.path(a0, b0), vec![a0, a1, a2, b1, b0]);
        assert_eq!(f.path(a1, a1), vec![a1]);
        let a3 = f.add_node(ta, a1, [1.0, 1.0], 0);
        assert_eq!(f.path(a3, b1), vec![a3, a1, a2, b1]);
        f.remove_tree(ta);
        assert_eq!(f.live_trees(), 0);
        assert!(f.nearest([0.0, 0.0]).is_none());
    }
}

#[cfg(test)]
mod retire_tests {
    use super::*;

    #[test]
    fn retiring_keeps_the_index_consistent() {
        let mut t = KinoTree::new(State::new(0.0, 0.0, 0.0, 0.0, 0.0));
        let mut rnd = test_uniform(7);
        for k in 0..20000u32 {
            // Coarse coordinates: many nodes share a site or an axis value.
            let (x, y) = ((rnd() * 50.0).floor(), (rnd() * 50.0).floor());
            t.push(State::new(x, y, 0.0, 0.0, 0.0), 0, 0);
            if rnd() < 0.5 {
                let victim = (rnd() * (k + 1) as f64) as u32;
                t.retire(victim);
            }
            if k % 97 == 0 {
                let q = [rnd() * 50.0, rnd() * 50.0];
                let _ = t.nearest(q);
            }
        }
        let live_sites = t.index.count.iter().filter(|&&c| c > 0).count();
        assert_eq!(t.index.kd.size() as usize, live_sites);
    }
}

#[cfg(test)]
mod kiddo_remove_tests {
    use super::*;

    /// kiddo 5.3 can fail to remove a point lying on a split plane; the index must stay
    /// exact anyway (this pattern made `nearest` panic on an empty site before the rebuild).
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

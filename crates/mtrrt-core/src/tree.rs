//! Trees as structure-of-arrays with a k-d tree (kiddo) over node positions.
//!
//! Nodes that share a position exactly (a robot turning in place) share one
//! k-d tree entry, a *site*: kiddo's mutable tree cannot hold more than a
//! bucket's worth of identical points, and a site keeps nearest-neighbour
//! queries one lookup deep however many headings stand on one spot.

use crate::robot::{wrap_angle, State};
use kiddo::float::kdtree::KdTree;
use kiddo::SquaredEuclidean;
use std::collections::HashMap;

type Kd = KdTree<f64, u64, 2, 32, u32>;

/// Nearest-neighbour index over 2-D points, each carrying node ids.
#[derive(Debug, Clone, Default)]
pub struct PointIndex {
    kd: Kd,
    site_of: HashMap<[u64; 2], u32>,
    positions: Vec<[f64; 2]>,
    members: Vec<Vec<u32>>,
}

impl PointIndex {
    pub fn new() -> Self {
        PointIndex {
            kd: Kd::new(),
            ..Default::default()
        }
    }

    fn key(p: [f64; 2]) -> [u64; 2] {
        // +0.0 and -0.0 are one position.
        [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()]
    }

    pub fn insert(&mut self, p: [f64; 2], node: u32) {
        let key = Self::key(p);
        if let Some(&site) = self.site_of.get(&key) {
            if self.members[site as usize].is_empty() {
                self.kd.add(&p, u64::from(site));
            }
            self.members[site as usize].push(node);
            return;
        }
        let site = self.positions.len() as u32;
        self.site_of.insert(key, site);
        self.positions.push(p);
        self.members.push(vec![node]);
        self.kd.add(&p, u64::from(site));
    }

    pub fn remove(&mut self, p: [f64; 2], node: u32) {
        let Some(&site) = self.site_of.get(&Self::key(p)) else {
            return;
        };
        let m = &mut self.members[site as usize];
        if let Some(k) = m.iter().position(|&n| n == node) {
            m.swap_remove(k);
            if m.is_empty() {
                self.kd.remove(&p, u64::from(site));
            }
        }
    }

    pub fn is_empty(&self) -> bool {
        self.kd.size() == 0
    }

    /// The nodes at the site nearest to `p`, with the squared distance to it.
    pub fn nearest(&self, p: [f64; 2]) -> Option<(f64, &[u32])> {
        if self.is_empty() {
            return None;
        }
        let nn = self.kd.nearest_one::<SquaredEuclidean>(&p);
        Some((nn.distance, &self.members[nn.item as usize]))
    }

    /// Calls `f(node, squared distance)` for every node within `radius` of `p`.
    pub fn for_each_within(&self, p: [f64; 2], radius: f64, mut f: impl FnMut(u32, f64)) {
        if self.is_empty() {
            return;
        }
        for nn in self
            .kd
            .within_unsorted::<SquaredEuclidean>(&p, radius * radius)
        {
            for &node in &self.members[nn.item as usize] {
                f(node, nn.distance);
            }
        }
    }
}

/// How many of the nodes sharing one spot a nearest query weighs by heading.
pub const SITE_SCAN: usize = 32;

/// Marks a node without a parent.
pub const NO_PARENT: u32 = u32::MAX;

/// A kinodynamic tree: states reached by constant-control arcs from their parents.
#[derive(Debug, Clone)]
pub struct KinoTree {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub theta: Vec<f64>,
    pub v: Vec<f64>,
    pub omega: Vec<f64>,
    pub parent: Vec<u32>,
    index: PointIndex,
}

impl KinoTree {
    pub fn new(root: State) -> Self {
        let mut t = KinoTree {
            x: Vec::new(),
            y: Vec::new(),
            theta: Vec::new(),
            v: Vec::new(),
            omega: Vec::new(),
            parent: Vec::new(),
            index: PointIndex::new(),
        };
        t.push(root, NO_PARENT);
        t
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    pub fn state(&self, i: u32) -> State {
        let i = i as usize;
        State::new(
            self.x[i],
            self.y[i],
            self.theta[i],
            self.v[i],
            self.omega[i],
        )
    }

    pub fn push(&mut self, s: State, parent: u32) -> u32 {
        let id = self.x.len() as u32;
        self.x.push(s.x);
        self.y.push(s.y);
        self.theta.push(s.theta);
        self.v.push(s.v);
        self.omega.push(s.omega);
        self.parent.push(parent);
        self.index.insert([s.x, s.y], id);
        id
    }

    /// Nearest node to `p` by position; among nodes on one spot, the one whose
    /// heading points most nearly at `p` (of the `SITE_SCAN` most recent there).
    pub fn nearest(&self, p: [f64; 2]) -> (u32, f64) {
        let (d2, nodes) = self.index.nearest(p).expect("a tree always has its root");
        let best = if nodes.len() == 1 {
            nodes[0]
        } else {
            // Only the most recent few: a robot spinning on one spot can leave thousands
            // of nodes there, and scanning them all made each query linear.
            let recent = &nodes[nodes.len().saturating_sub(SITE_SCAN)..];
            let mut best = recent[0];
            let mut best_err = f64::INFINITY;
            for &n in recent {
                let i = n as usize;
                let err =
                    wrap_angle((p[1] - self.y[i]).atan2(p[0] - self.x[i]) - self.theta[i]).abs();
                if err < best_err {
                    best_err = err;
                    best = n;
                }
            }
            best
        };
        (best, d2.sqrt())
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
    /// Which tree each node belongs to; stale for nodes of removed trees.
    pub tree_of: Vec<u32>,
    trees: Vec<Option<Vec<u32>>>,
    index: PointIndex,
    alive: usize,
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
    pub fn new_tree(&mut self, p: [f64; 2]) -> (u32, u32) {
        let t = self.trees.len() as u32;
        self.trees.push(Some(Vec::new()));
        self.alive += 1;
        (t, self.add_node(t, NO_PARENT, p))
    }

    pub fn add_node(&mut self, tree: u32, parent: u32, p: [f64; 2]) -> u32 {
        let n = self.x.len() as u32;
        self.x.push(p[0]);
        self.y.push(p[1]);
        self.parent.push(parent);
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
        self.index
            .nearest(p)
            .map(|(d2, nodes)| (nodes[0], d2.sqrt()))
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
            prev = cur;
            cur = next;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn many_nodes_on_one_spot_do_not_break_the_index() {
        let mut t = KinoTree::new(State::new(1.0, 1.0, 0.0, 0.0, 0.0));
        for k in 0..200 {
            t.push(State::new(1.0, 1.0, 1.0 + 0.01 * k as f64, 0.0, 0.5), 0);
        }
        t.push(State::new(5.0, 1.0, 0.0, 0.0, 0.0), 0);
        // The sample sits at bearing 2.8 from (1, 1): among the 32 most recent headings
        // there (2.68 ..= 2.99) the one nearest 2.8 wins.
        let (n, d) = t.nearest([1.0 + 2.0 * 2.8f64.cos(), 1.0 + 2.0 * 2.8f64.sin()]);
        assert!((d - 2.0).abs() < 1e-12);
        let theta = t.theta[n as usize];
        assert!((theta - 2.8).abs() < 0.006, "{theta}");
        assert_eq!(t.nearest([4.0, 1.0]).0, 201);
    }

    #[test]
    fn nearest_matches_brute_force() {
        let mut t = KinoTree::new(State::new(0.0, 0.0, 0.0, 0.0, 0.0));
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 100.0
        };
        for _ in 0..2000 {
            let (x, y) = (rnd(), rnd());
            t.push(State::new(x, y, 0.0, 0.0, 0.0), 0);
        }
        for _ in 0..200 {
            let q = [rnd(), rnd()];
            let (_, d) = t.nearest(q);
            let brute = (0..t.len())
                .map(|i| (t.x[i] - q[0]).hypot(t.y[i] - q[1]))
                .fold(f64::INFINITY, f64::min);
            assert!((d - brute).abs() < 1e-9);
        }
    }

    #[test]
    fn merge_reroots_the_smaller_tree_and_remove_clears_the_index() {
        let mut f = Forest::new();
        let (ta, a0) = f.new_tree([0.0, 0.0]);
        let a1 = f.add_node(ta, a0, [1.0, 0.0]);
        let a2 = f.add_node(ta, a1, [2.0, 0.0]);
        let (tb, b0) = f.new_tree([10.0, 0.0]);
        let b1 = f.add_node(tb, b0, [9.0, 0.0]);
        f.merge(a2, b1);
        assert_eq!(f.live_trees(), 1);
        assert!(!f.is_alive(tb));
        assert_eq!(f.nodes(ta).len(), 5);
        // b1 now hangs from a2, and b0 from b1: one root left, no cycles.
        assert_eq!(f.parent[b1 as usize], a2);
        assert_eq!(f.parent[b0 as usize], b1);
        let roots = f
            .nodes(ta)
            .iter()
            .filter(|&&n| f.parent[n as usize] == NO_PARENT)
            .count();
        assert_eq!(roots, 1);
        f.remove_tree(ta);
        assert_eq!(f.live_trees(), 0);
        assert!(f.nearest([0.0, 0.0]).is_none());
    }
}

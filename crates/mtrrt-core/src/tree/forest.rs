//! The forest: many geometric trees in one arena.

use super::{PointIndex, NONE, NO_PARENT};
use rustc_hash::FxHashMap;

/// Trees near a point up to which `nearest_per_tree` finds each one's slot by a scan.
const SCAN_TREES: usize = 16;

/// Many geometric trees (straight edges) in one arena, sharing one position index.
#[derive(Debug, Clone, Default)]
pub struct Forest {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub parent: Vec<u32>,
    /// Heading the footprint faced on the edge into each node (0 for a root).
    pub theta: Vec<f64>,
    /// The iteration at which each node was added, saturating at u32::MAX.
    pub born: Vec<u32>,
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

/// The nodes' positions, for the index (a borrow of the coordinates alone, so that the
/// index can be borrowed mutably beside it).
fn points<'a>(x: &'a [f64], y: &'a [f64]) -> impl Fn(u32) -> [f64; 2] + 'a {
    |n| [x[n as usize], y[n as usize]]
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
        self.born.push(u32::try_from(born).unwrap_or(u32::MAX));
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
        self.index.insert(n, points(&self.x, &self.y));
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
        Some((self.index.site_head(site), d2.sqrt()))
    }

    /// Calls `f(node, distance)` for live nodes within `radius` of `p`.
    pub fn for_each_within(&self, p: [f64; 2], radius: f64, mut f: impl FnMut(u32, f64)) {
        self.index
            .for_each_within(p, radius, |n, d2| f(n, d2.sqrt()));
    }

    /// The nearest node of each live tree within `radius` of `p`, but `skip`'s, nearest
    /// first (ties by node id, so the order is deterministic).
    pub fn nearest_per_tree(&self, p: [f64; 2], radius: f64, skip: Option<u32>) -> Vec<(u32, f64)> {
        let mut found: Vec<(u32, f64)> = Vec::new();
        // Each tree's slot in `found`: a scan while few trees are near (the common case),
        // a map past `SCAN_TREES` (a radius spanning the map meets every tree).
        let mut slots: FxHashMap<u32, usize> = FxHashMap::default();
        self.for_each_within(p, radius, |m, d| {
            let t = self.tree_of[m as usize];
            if Some(t) == skip {
                return;
            }
            let slot = if found.len() <= SCAN_TREES {
                found
                    .iter()
                    .position(|(f, _)| self.tree_of[*f as usize] == t)
            } else {
                if slots.is_empty() {
                    slots.extend(
                        found
                            .iter()
                            .enumerate()
                            .map(|(k, (f, _))| (self.tree_of[*f as usize], k)),
                    );
                }
                slots.get(&t).copied()
            };
            match slot {
                Some(k) if d < found[k].1 => found[k] = (m, d),
                Some(_) => {}
                None => {
                    if !slots.is_empty() {
                        slots.insert(t, found.len());
                    }
                    found.push((m, d));
                }
            }
        });
        found.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        found
    }

    /// Deletes a tree and its nodes from the index.
    pub fn remove_tree(&mut self, tree: u32) {
        if let Some(nodes) = self.trees[tree as usize].take() {
            for n in nodes {
                self.index.remove(n, points(&self.x, &self.y));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_per_tree_finds_each_trees_nearest_however_many_trees_are_near() {
        // 200 trees of three nodes each on a line; from the origin every tree is within
        // the radius, so the lookup passes from the scan to the map.
        let mut f = Forest::new();
        let mut expect = Vec::new();
        for k in 0..200 {
            let x = 3.0 + k as f64;
            let (t, root) = f.new_tree([x, 1.0], 0);
            let near = f.add_node(t, root, [x, 0.5], 0);
            f.add_node(t, near, [x, 2.0], 0);
            expect.push((near, (x * x + 0.25f64).sqrt()));
        }
        let found = f.nearest_per_tree([0.0, 0.0], 1e12, Some(0));
        assert_eq!(found.len(), 199);
        assert_eq!(found, expect[1..].to_vec());
        let few = f.nearest_per_tree([0.0, 0.0], 5.0, None);
        assert_eq!(few, expect[..2].to_vec());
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

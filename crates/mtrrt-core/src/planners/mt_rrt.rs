//! MT-RRT (paper Alg. 4, Section IV): a rooted kinodynamic tree guided by many
//! small geometric heuristic trees.
//!
//! Each iteration either handles one pending contact (Connect-Trees stage) or
//! draws one uniform sample (Connect-Nodes stage):
//! - within lambda of the rooted tree: Extend the rooted tree toward it;
//! - else within lambda of a heuristic tree: add it to the nearest one if the
//!   straight edge is free;
//! - else: plant a new heuristic tree there (if the footprint fits).
//!
//! C_Tree is incremental: each new node is checked against the other trees'
//! indexes (radius lambda), and contacts queue up. A contact of the rooted tree
//! with a heuristic tree turns kappa of its nodes into an equal-weight diagonal
//! GMM (eq. 2–3); `guided_extensions` samples of it are Extended toward, then the
//! tree is deleted. Two heuristic trees in contact are joined by the edge between
//! the two close nodes if it is free, the smaller merged into the larger.

use super::{Planner, Search};
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::GmmSelection;
use crate::sampling::{self, Gmm};
use crate::tree::{Forest, KinoTree, NO_PARENT};
use rand::seq::index::sample as sample_indices;
use std::collections::VecDeque;

/// The paper's planner.
pub struct MtRrt;

/// A contact found by the incremental C_Tree.
#[derive(Debug, Clone, Copy)]
enum Contact {
    /// The rooted tree came within lambda of this heuristic-tree node.
    Rooted { info_node: u32 },
    /// Two nodes of different heuristic trees came within lambda.
    Heuristic { a: u32, b: u32 },
}

#[derive(Default)]
struct Counts {
    created: u64,
    merged: u64,
    consumed: u64,
    guided: u64,
    invalid_heuristic: u64,
}

struct Run<'p, 'c> {
    search: Search<'p, 'c>,
    root: KinoTree,
    forest: Forest,
    contacts: VecDeque<Contact>,
    counts: Counts,
    lambda: f64,
}

impl Planner for MtRrt {
    fn name(&self) -> &'static str {
        "mt-rrt"
    }

    fn solve(&self, search: Search) -> Outcome {
        let lambda = search.params.connect_radius;
        let root = KinoTree::new(search.problem.start);
        let mut run = Run {
            search,
            root,
            forest: Forest::new(),
            contacts: VecDeque::new(),
            counts: Counts::default(),
            lambda,
        };
        let goal = run.grow();
        run.finish(goal)
    }
}

impl Run<'_, '_> {
    fn grow(&mut self) -> Option<u32> {
        if self.search.in_goal(&self.search.problem.start) {
            return Some(0);
        }
        self.random_generate();
        loop {
            if let Some(c) = self.contacts.pop_front() {
                if let Some(goal) = self.connect_trees(c) {
                    return Some(goal);
                }
                continue;
            }
            if !self.search.next_iteration() {
                return None;
            }
            let x = self.search.sample();
            if let Some(goal) = self.connect_nodes(x) {
                return Some(goal);
            }
        }
    }

    /// RandomGenerate: heuristic trees at random free states before the search.
    fn random_generate(&mut self) {
        let bounds = self.search.problem.world.bounds();
        for _ in 0..self.search.params.initial_trees {
            // A few draws per tree: in a map that is mostly wall some seeds miss.
            for _ in 0..32 {
                let p = sampling::uniform(&mut self.search.rng, bounds);
                if self.search.position_free(p, 0.0) {
                    self.plant(p);
                    break;
                }
            }
        }
    }

    fn plant(&mut self, p: [f64; 2]) {
        let (_, n) = self.forest.new_tree(p);
        self.counts.created += 1;
        self.search.stats.nodes += 1;
        self.detect_from_heuristic(n);
    }

    /// Connect-Nodes stage (Alg. 4 lines 4–13).
    fn connect_nodes(&mut self, x: [f64; 2]) -> Option<u32> {
        let (_, d_root) = self.root.nearest(x);
        if d_root < self.lambda {
            return self.extend_root(x);
        }
        match self.forest.nearest(x) {
            Some((near, d)) if d < self.lambda => {
                if self.search.segment_free(self.forest.position(near), x) {
                    let tree = self.forest.tree_of[near as usize];
                    let n = self.forest.add_node(tree, near, x);
                    self.search.stats.nodes += 1;
                    self.detect_from_heuristic(n);
                } else {
                    self.search.stats.invalid_connections += 1;
                    self.counts.invalid_heuristic += 1;
                }
            }
            _ => {
                if self.search.position_free(x, 0.0) {
                    self.plant(x);
                }
            }
        }
        None
    }

    /// Extends the rooted tree toward `x`; returns the node if it reached the goal.
    fn extend_root(&mut self, x: [f64; 2]) -> Option<u32> {
        let n = self.search.extend(&mut self.root, x)?;
        if self.search.in_goal(&self.root.state(n)) {
            return Some(n);
        }
        let p = self.root.state(n).position();
        let mut found: Vec<u32> = Vec::new();
        let forest = &self.forest;
        forest.for_each_within(p, self.lambda, |m, _| {
            let t = forest.tree_of[m as usize];
            if !found.iter().any(|&f| forest.tree_of[f as usize] == t) {
                found.push(m);
            }
        });
        for m in found {
            self.contacts.push_back(Contact::Rooted { info_node: m });
        }
        None
    }

    /// C_Tree for a new heuristic-tree node: against the rooted tree and the other heuristic trees.
    fn detect_from_heuristic(&mut self, n: u32) {
        let p = self.forest.position(n);
        let mut near_root = false;
        self.root
            .index()
            .for_each_within(p, self.lambda, |_, _| near_root = true);
        if near_root {
            self.contacts.push_back(Contact::Rooted { info_node: n });
            return;
        }
        let own = self.forest.tree_of[n as usize];
        // The nearest node of each other tree within lambda.
        let mut best: Vec<(u32, f64)> = Vec::new();
        let forest = &self.forest;
        forest.for_each_within(p, self.lambda, |m, d| {
            let t = forest.tree_of[m as usize];
            if t == own {
                return;
            }
            match best
                .iter_mut()
                .find(|(b, _)| forest.tree_of[*b as usize] == t)
            {
                Some(slot) if d < slot.1 => *slot = (m, d),
                Some(_) => {}
                None => best.push((m, d)),
            }
        });
        best.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        for (m, _) in best {
            self.contacts.push_back(Contact::Heuristic { a: n, b: m });
        }
    }

    /// Connect-Trees stage (Alg. 4 lines 14–27).
    fn connect_trees(&mut self, c: Contact) -> Option<u32> {
        match c {
            Contact::Rooted { info_node } => {
                let tree = self.forest.tree_of[info_node as usize];
                if !self.forest.is_alive(tree) {
                    return None;
                }
                let gmm = self.heuristic_gmm(tree, info_node);
                for _ in 0..self.search.params.guided_extensions {
                    if !self.search.next_iteration() {
                        break;
                    }
                    self.counts.guided += 1;
                    let x = gmm.sample(&mut self.search.rng);
                    if let Some(goal) = self.extend_root(x) {
                        return Some(goal);
                    }
                }
                self.forest.remove_tree(tree);
                self.counts.consumed += 1;
                None
            }
            Contact::Heuristic { a, b } => {
                let (ta, tb) = (
                    self.forest.tree_of[a as usize],
                    self.forest.tree_of[b as usize],
                );
                if ta == tb || !self.forest.is_alive(ta) || !self.forest.is_alive(tb) {
                    return None;
                }
                if self
                    .search
                    .segment_free(self.forest.position(a), self.forest.position(b))
                {
                    self.forest.merge(a, b);
                    self.counts.merged += 1;
                } else {
                    self.search.stats.invalid_connections += 1;
                    self.counts.invalid_heuristic += 1;
                }
                None
            }
        }
    }

    /// HeuristicState's distribution: kappa nodes of `tree` as equal-weight components.
    fn heuristic_gmm(&mut self, tree: u32, contact: u32) -> Gmm {
        let nodes = self.forest.nodes(tree);
        let kappa = match self.search.params.gmm_nodes {
            0 => nodes.len(),
            k => k.min(nodes.len()),
        };
        let chosen: Vec<u32> = match self.search.params.gmm_selection {
            GmmSelection::Random => sample_indices(&mut self.search.rng, nodes.len(), kappa)
                .into_iter()
                .map(|i| nodes[i])
                .collect(),
            GmmSelection::Farthest => {
                let c = self.forest.position(contact);
                let mut by_distance: Vec<(f64, u32)> = nodes
                    .iter()
                    .map(|&n| {
                        let p = self.forest.position(n);
                        ((p[0] - c[0]).hypot(p[1] - c[1]), n)
                    })
                    .collect();
                by_distance.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
                by_distance
                    .into_iter()
                    .take(kappa)
                    .map(|(_, n)| n)
                    .collect()
            }
        };
        let means = chosen.iter().map(|&n| self.forest.position(n)).collect();
        let p = self.search.params;
        Gmm::new(means, [p.gmm_sigma_x, p.gmm_sigma_y])
    }

    fn finish(self, goal: Option<u32>) -> Outcome {
        let mut trees = vec![TreeDump::from_kino(TreeKind::Rooted, &self.root)];
        trees.extend(TreeDump::from_forest(TreeKind::Heuristic, &self.forest));
        let c = &self.counts;
        let live = self.forest.live_trees() as f64;
        let root_nodes = self.root.len() as f64;
        debug_assert!(self.forest.tree_ids().all(|t| self
            .forest
            .nodes(t)
            .iter()
            .filter(|&&n| self.forest.parent[n as usize] == NO_PARENT)
            .count()
            == 1));
        let extras = vec![
            ("info_trees_created", c.created as f64),
            ("info_trees_merged", c.merged as f64),
            ("info_trees_consumed", c.consumed as f64),
            ("info_trees_alive", live),
            ("guided_extensions", c.guided as f64),
            ("invalid_heuristic_connections", c.invalid_heuristic as f64),
            ("rooted_nodes", root_nodes),
        ];
        let mut out = self.search.finish(&self.root, goal, trees);
        out.stats.extras = extras;
        out
    }
}

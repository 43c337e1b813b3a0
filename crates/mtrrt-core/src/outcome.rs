//! What a planner returns: path, controls, trees and statistics.

use crate::robot::State;
use crate::tree::{Forest, KinoTree, NO_PARENT};

/// Which role a tree played.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TreeKind {
    /// Grown from the start with Extend (RRT, MT-RRT's rooted tree, B2U's start tree).
    Rooted,
    /// MT-RRT's geometric heuristic (info) trees.
    Heuristic,
    /// B2U-RRT's geometric tree from the goal.
    Goal,
}

impl TreeKind {
    pub fn name(self) -> &'static str {
        match self {
            TreeKind::Rooted => "rooted",
            TreeKind::Heuristic => "heuristic",
            TreeKind::Goal => "goal",
        }
    }
}

/// One tree as plain arrays; `parents[i]` is −1 for a root.
#[derive(Debug, Clone)]
pub struct TreeDump {
    pub kind: TreeKind,
    pub states: Vec<State>,
    pub parents: Vec<i64>,
}

impl TreeDump {
    pub fn from_kino(kind: TreeKind, t: &KinoTree) -> Self {
        let states = (0..t.len() as u32).map(|i| t.state(i)).collect();
        let parents = t
            .parent
            .iter()
            .map(|&p| if p == NO_PARENT { -1 } else { i64::from(p) })
            .collect();
        TreeDump {
            kind,
            states,
            parents,
        }
    }

    /// Each live tree of the forest, renumbered locally.
    pub fn from_forest(kind: TreeKind, f: &Forest) -> Vec<Self> {
        f.tree_ids()
            .map(|t| {
                let nodes = f.nodes(t);
                let local: std::collections::HashMap<u32, i64> = nodes
                    .iter()
                    .enumerate()
                    .map(|(k, &n)| (n, k as i64))
                    .collect();
                let states = nodes
                    .iter()
                    .map(|&n| State::new(f.x[n as usize], f.y[n as usize], 0.0, 0.0, 0.0))
                    .collect();
                let parents = nodes
                    .iter()
                    .map(|&n| {
                        let p = f.parent[n as usize];
                        if p == NO_PARENT {
                            -1
                        } else {
                            local[&p]
                        }
                    })
                    .collect();
                TreeDump {
                    kind,
                    states,
                    parents,
                }
            })
            .collect()
    }
}

/// The paper's three metrics and the counts behind them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Wall time inside the planner until the first solution (or until it gave up).
    pub time_s: f64,
    /// Arc length of the path (0 when unsolved).
    pub trajectory_length: f64,
    /// Connections whose collision check failed (Extend's chosen arc, heuristic-tree edges).
    pub invalid_connections: u64,
    /// Samples drawn, uniform and heuristic.
    pub iterations: u64,
    /// Nodes created over all trees.
    pub nodes: u64,
    /// Motion and pose checks asked of the world.
    pub collision_checks: u64,
    /// Planner-specific counts, in a stable order.
    pub extras: Vec<(&'static str, f64)>,
}

/// Why a planner stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Solved,
    IterationLimit,
    TimeLimit,
    Cancelled,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::IterationLimit => "iteration limit",
            Status::TimeLimit => "time limit",
            Status::Cancelled => "cancelled",
        }
    }
}

/// Result of one planning run.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub status: Status,
    /// States from the start to the goal; segment i holds path[i + 1]'s (v, omega) for dt.
    pub path: Vec<State>,
    /// (v, omega, duration) per segment.
    pub controls: Vec<[f64; 3]>,
    pub trees: Vec<TreeDump>,
    pub stats: Stats,
}

impl Outcome {
    pub fn solved(&self) -> bool {
        self.status == Status::Solved
    }
}

//! What a planner returns: path, controls, trees and statistics.

use crate::cost::Measures;
use crate::robot::State;
use crate::tree::{Forest, KinoTree, NO_PARENT};

/// Which role a tree played.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TreeKind {
    /// Grown from the start with kinodynamic edges (every planner's main tree).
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
    /// The iteration at which each node was added.
    pub born: Vec<u64>,
}

impl TreeDump {
    pub fn from_kino(kind: TreeKind, t: &KinoTree) -> Self {
        let parents = t
            .parent
            .iter()
            .map(|&p| if p == NO_PARENT { -1 } else { i64::from(p) })
            .collect();
        TreeDump {
            kind,
            states: t.states().collect(),
            parents,
            born: t.born.iter().map(|&b| u64::from(b)).collect(),
        }
    }

    /// Each live tree of the forest, renumbered locally. A node's heading is the one
    /// its footprint faced on the edge into it (what the segment check swept).
    pub fn from_forest(kind: TreeKind, f: &Forest) -> Vec<Self> {
        f.tree_ids()
            .map(|t| {
                let nodes = f.nodes(t);
                let local: rustc_hash::FxHashMap<u32, i64> = nodes
                    .iter()
                    .enumerate()
                    .map(|(k, &n)| (n, k as i64))
                    .collect();
                let states = nodes
                    .iter()
                    .map(|&n| {
                        let i = n as usize;
                        State::new(f.x[i], f.y[i], f.theta[i], 0.0, 0.0)
                    })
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
                let born = nodes
                    .iter()
                    .map(|&n| u64::from(f.born[n as usize]))
                    .collect();
                TreeDump {
                    kind,
                    states,
                    parents,
                    born,
                }
            })
            .collect()
    }
}

/// One scalar statistic, as the bindings hand it on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StatValue {
    Count(u64),
    Real(f64),
    /// A measure with no value in this run (no solution, no time to one).
    Missing,
}

impl From<u64> for StatValue {
    fn from(n: u64) -> Self {
        StatValue::Count(n)
    }
}

impl From<f64> for StatValue {
    fn from(x: f64) -> Self {
        StatValue::Real(x)
    }
}

impl From<Option<f64>> for StatValue {
    fn from(x: Option<f64>) -> Self {
        x.map_or(StatValue::Missing, StatValue::Real)
    }
}

/// Declares `Stats` and `Stats::FIELDS` from one list, so the names the bindings and
/// Python see are the struct's own.
macro_rules! stats {
    ($($(#[doc = $doc:literal])* $name:ident: $ty:ty,)*) => {
        /// The paper's metrics and the counts behind them.
        #[derive(Debug, Clone, Default, PartialEq)]
        pub struct Stats {
            $($(#[doc = $doc])* pub $name: $ty,)*
            /// (time, cost) each time an anytime planner's best solution improved.
            pub cost_history: Vec<[f64; 2]>,
            /// Planner-specific counts, in a stable order.
            pub extras: Vec<(&'static str, f64)>,
        }

        impl Stats {
            /// The scalar fields' names, in declaration order.
            pub const FIELDS: &'static [&'static str] = &[$(stringify!($name)),*];

            /// The scalar fields with their values, in declaration order.
            pub fn scalars(&self) -> Vec<(&'static str, StatValue)> {
                vec![$((stringify!($name), StatValue::from(self.$name))),*]
            }
        }
    };
}

stats! {
    /// Wall time of the whole run, set-up included.
    elapsed_s: f64,
    /// Wall time until the first solution; None when unsolved.
    solution_time_s: Option<f64>,
    /// Arc length Σ|v|·dt of the returned path; None when unsolved (an approximate
    /// path's length is in `approximate_length`).
    trajectory_length: Option<f64>,
    /// Length of the approximate path returned by an unsolved run.
    approximate_length: Option<f64>,
    /// Seconds to drive the returned path; None when unsolved.
    duration_s: Option<f64>,
    /// Control effort of the returned path, the integral of a^2 + alpha^2 over it
    /// (`cost::Measures`); None when unsolved.
    control_effort: Option<f64>,
    /// How far the returned path's end is from the goal disk (0 when solved).
    goal_distance: f64,
    /// Connections whose collision check failed (every tree).
    invalid_connections: u64,
    /// Invalid connections of the rooted tree alone (the paper's measure).
    rooted_invalid: u64,
    /// Extend calls of the rooted tree (Monte-Carlo propagations for SST and KPIECE1).
    extend_calls: u64,
    /// Samples drawn, uniform and heuristic.
    iterations: u64,
    /// Nodes created over all trees.
    nodes: u64,
    /// Motion and pose checks asked of the validity checker.
    collision_checks: u64,
}

impl Stats {
    /// Records a solved path's measures.
    pub fn record_solution(&mut self, m: &Measures) {
        self.trajectory_length = Some(m.length);
        self.duration_s = Some(m.duration);
        self.control_effort = Some(m.effort);
    }
}

/// Why a planner stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Solved,
    IterationLimit,
    TimeLimit,
    NodeLimit,
    Cancelled,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::IterationLimit => "iteration limit",
            Status::TimeLimit => "time limit",
            Status::NodeLimit => "node limit",
            Status::Cancelled => "cancelled",
        }
    }
}

/// Result of one planning run.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub status: Status,
    /// False when solved. True when the run ended unsolved: `path` then leads to the
    /// state closest to the goal that the rooted tree reached.
    pub approximate: bool,
    /// States from the start; segment i holds path[i + 1]'s (v, omega) for dt.
    pub path: Vec<State>,
    /// (v, omega, duration) per segment.
    pub controls: Vec<[f64; 3]>,
    /// The trees, when asked for.
    pub trees: Vec<TreeDump>,
    /// (iteration, x0, y0, x1, y1) of each invalid connection, when asked for.
    pub invalid_log: Vec<[f64; 5]>,
    pub stats: Stats,
}

impl Outcome {
    pub fn solved(&self) -> bool {
        self.status == Status::Solved
    }
}

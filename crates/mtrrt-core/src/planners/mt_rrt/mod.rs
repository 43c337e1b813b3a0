//! MT-RRT (paper Alg. 4, Section IV): a rooted kinodynamic tree guided by many small
//! geometric heuristic trees.
//!
//! Each iteration either handles one pending contact (Connect-Trees stage,
//! `contacts.rs`) or draws one uniform sample (Connect-Nodes stage, `connect.rs`): a
//! sample near the rooted tree extends it; else it joins the nearest heuristic tree
//! within lambda, or plants a new one. C_Tree is incremental: each new node is checked
//! against the other trees' indexes (radius lambda), and contacts queue up. A contact of
//! two heuristic trees merges them; a contact of the rooted tree with a heuristic tree
//! guides the rooted tree along it (`guidance.rs`), then the heuristic tree is deleted.
//!
//! Beyond the paper, each kept because it pays across the shipped suites (the ablation
//! table in docs/PLANNERS.md; the `paper` preset turns each off):
//! - `contact = sight`: a contact needs the joining segment free (the paper tests
//!   distance only, so on a maze most contacts are through a wall), and a sample in sight
//!   of its nearest rooted node extends it from any distance;
//! - `guidance = follow`: the rooted tree chases the heuristic tree node by node from the
//!   contact, instead of a fixed budget of GMM samples;
//! - `heuristic_spacing`: a sample that close to a heuristic node is not added;
//! - `goal_tree`: one heuristic tree is planted at the goal and grows toward far samples
//!   as a geometric RRT from the goal; a contact with it is followed along its path to
//!   the goal, resumed where it stalls (`route.rs`), and a rooted node that sees the goal
//!   runs for it.

mod connect;
mod contacts;
mod gate;
mod guidance;
mod route;

use super::groups::{ExtendSettings, Guidance, APPROACH, BUDGETS, EXTEND, GOAL_BIAS, GUIDANCE, STOPPING, ANYTIME, OBJECTIVE};
use super::{PlannerInfo, Search};
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::{Fixed, ParamSpec, Params};
use crate::tree::{CoarseGrid, Forest, KinoTree, NO_PARENT};
use crate::validity::Validity;
use gate::TryGate;
use route::{GoalTree, Route};
use rustc_hash::FxHashSet;
use std::collections::VecDeque;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "mt-rrt",
    reference: "MT-RRT paper, Alg. 4, Section IV (multi-tree guided RRT)",
    summary: "a rooted tree guided by many geometric heuristic trees met on the way",
    groups: &[&BUDGETS, &GOAL_BIAS, &EXTEND, &APPROACH, &GUIDANCE, &STOPPING, &OBJECTIVE, &ANYTIME],
    params: &[
        ParamSpec::choice(
            "contact",
            "sight: a contact needs the joining segment free, and a sample in sight of its nearest rooted node extends it from any distance; distance: lambda alone",
            "sight",
            &["sight", "distance"],
        )
        .paper(Fixed::Text("distance")),
        ParamSpec::choice(
            "guidance",
            "follow: chase the heuristic tree node by node from the contact; gmm: a fixed budget of Extends toward GMM samples of it",
            "follow",
            &["follow", "gmm"],
        )
        .paper(Fixed::Text("gmm")),
        ParamSpec::whole(
            "guided_extensions",
            "guidance = gmm: GMM-guided Extends a contact buys",
            100,
            1,
            1 << 32,
        ),
        ParamSpec::whole(
            "gmm_nodes",
            "kappa: heuristic-tree nodes that become GMM components, drawn at random (0 = all)",
            20,
            0,
            1 << 32,
        ),
        ParamSpec::whole(
            "stall_after",
            "guidance = follow: guided Extends toward one heuristic node before it is skipped with the branch beyond it (on the route to the goal, the walk stops there and resumes later)",
            25,
            1,
            1 << 32,
        ),
        ParamSpec::length(
            "heuristic_spacing",
            "a sample closer than this to a heuristic node is not added (0 = v_max dt / 2)",
        )
        .paper(Fixed::Real(1e-9)),
        ParamSpec::switch(
            "goal_tree",
            "on: one heuristic tree is planted at the goal, grows toward far samples, is followed along its path to the goal, and a rooted node that sees the goal runs for it; off: all heuristic trees at random states",
            true,
        )
        .paper(Fixed::Text("off")),
        ParamSpec::whole(
            "initial_trees",
            "heuristic trees planted at random free states before the search (the others are planted where samples fall far from every tree)",
            0,
            0,
            1 << 20,
        )
        .paper(Fixed::Whole(20)),
    ],
    overrides: &[],
    anytime: false,
};

/// MT-RRT's settings, read once.
struct Settings {
    lambda: f64,
    /// Samples this close to the rooted tree extend it without a sight join: lambda, or
    /// with `contact = distance` the larger of lambda and one Extend's reach. With
    /// `contact = sight` a sample farther off extends it when in sight of its nearest node.
    local: f64,
    spacing: f64,
    sight: bool,
    follow: bool,
    /// Follow guidance: a heuristic node is covered by a rooted node within `cover` (one
    /// step's reach); samples around it have spread `sigma`.
    cover: f64,
    sigma: [f64; 2],
    stall_after: u64,
    guided_extensions: u64,
    gmm_nodes: usize,
    goal_tree: bool,
    initial_trees: usize,
}

impl Settings {
    fn read<P: Propagator>(p: &Params, model: &P) -> Self {
        let reach = model.max_speed() * model.dt();
        let guidance = p.group::<Guidance>();
        let lambda = guidance.lambda(reach);
        let extend_steps = p.group::<ExtendSettings>().steps as f64;
        let sight = p.text("contact") == "sight";
        let spacing = match p.real("heuristic_spacing") {
            d if d > 0.0 => d,
            _ => 0.5 * reach,
        };
        Settings {
            lambda,
            local: if sight {
                lambda
            } else {
                lambda.max(extend_steps * reach)
            },
            spacing,
            sight,
            follow: p.text("guidance") == "follow",
            cover: reach,
            sigma: guidance.sigma(reach),
            stall_after: p.whole("stall_after"),
            guided_extensions: p.whole("guided_extensions"),
            gmm_nodes: p.count("gmm_nodes"),
            goal_tree: p.on("goal_tree"),
            initial_trees: p.count("initial_trees"),
        }
    }
}

/// A contact found by the incremental C_Tree.
#[derive(Debug, Clone, Copy)]
enum Contact {
    /// The rooted tree's node `rooted` came within lambda of this heuristic-tree node.
    Rooted { heuristic: u32, rooted: u32 },
    /// Two nodes of different heuristic trees came within lambda.
    Heuristic { a: u32, b: u32 },
    /// The rooted tree's node `rooted`, the closest to the goal yet, sees the goal centre.
    /// A run for it does not use the goal tree up.
    GoalInSight { rooted: u32 },
}

#[derive(Default)]
struct Counts {
    created: u64,
    merged: u64,
    consumed: u64,
    guided: u64,
    covered: u64,
    invalid_heuristic: u64,
    blocked_contacts: u64,
    sight_joins_tried: u64,
    sight_joins: u64,
    goal_steers_tried: u64,
    goal_steers: u64,
}

struct Run<'s, 'a, P, V> {
    search: &'s mut Search<'a, P, V>,
    set: Settings,
    root: KinoTree,
    forest: Forest,
    contacts: VecDeque<Contact>,
    counts: Counts,
    /// Cells of at least `local` that hold a rooted node, up to node `marked`.
    near_root: CoarseGrid,
    marked: usize,
    /// Which far samples get a sight join (see `sight_join_pays`).
    join_gate: TryGate,
    /// Heuristic-tree node pairs whose joining segment was found blocked.
    blocked: FxHashSet<(u32, u32)>,
    goal: GoalTree,
    route: Route,
}

pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let set = Settings::read(search.params, &search.model);
    let near_root = CoarseGrid::new(search.problem.world.bounds(), set.local);
    let mut run = Run {
        root: search.rooted_tree(search.problem.start),
        search: &mut search,
        set,
        forest: Forest::new(),
        contacts: VecDeque::new(),
        counts: Counts::default(),
        near_root,
        marked: 0,
        join_gate: TryGate::new(),
        blocked: FxHashSet::default(),
        goal: GoalTree::new(),
        route: Route::default(),
    };
    let goal = run.grow();
    let Run {
        root,
        forest,
        counts: c,
        ..
    } = run;
    debug_assert!(forest.tree_ids().all(|t| forest
        .nodes(t)
        .iter()
        .filter(|&&n| forest.parent[n as usize] == NO_PARENT)
        .count()
        == 1));
    search.stats.extras = vec![
        ("heuristic_trees_created", c.created as f64),
        ("heuristic_trees_merged", c.merged as f64),
        ("heuristic_trees_consumed", c.consumed as f64),
        ("heuristic_trees_alive", forest.live_trees() as f64),
        ("guided_extensions", c.guided as f64),
        ("guided_nodes_covered", c.covered as f64),
        ("invalid_heuristic_connections", c.invalid_heuristic as f64),
        ("blocked_contacts", c.blocked_contacts as f64),
        ("sight_joins_tried", c.sight_joins_tried as f64),
        ("sight_joins", c.sight_joins as f64),
        ("goal_steers_tried", c.goal_steers_tried as f64),
        ("goal_steers", c.goal_steers as f64),
        ("rooted_nodes", root.len() as f64),
    ];
    search.finish(&root, goal, || {
        let mut trees = vec![TreeDump::from_kino(TreeKind::Rooted, &root)];
        trees.extend(TreeDump::from_forest(TreeKind::Heuristic, &forest));
        trees
    })
}

impl<P: Propagator, V: Validity> Run<'_, '_, P, V> {
    /// Alg. 4's loop: pending contacts first, then one sample at a time.
    fn grow(&mut self) -> Option<u32> {
        if self.search.in_goal(&self.search.problem.start) {
            return Some(0);
        }
        self.random_generate();
        loop {
            if let Some(c) = self.contacts.pop_front() {
                // Planting queues a contact per tree met, tens of thousands at times.
                if !self.search.step_within_budget() {
                    return None;
                }
                if let Some(goal) = self.connect_trees(c) {
                    return Some(goal);
                }
                continue;
            }
            if !self.search.next_iteration() {
                return None;
            }
            let goal = if self.search.approach_turn() {
                self.search.approach_goal(&mut self.root)
            } else if self.stall_turn() {
                self.extend_toward_stall()
            } else {
                let x = self.search.sample();
                self.connect_nodes(x)
            };
            if goal.is_some() {
                return goal;
            }
        }
    }
}

//! MT-RRT (paper Alg. 4, Section IV): a rooted kinodynamic tree guided by many
//! small geometric heuristic trees.
//!
//! Each iteration either handles one pending contact (Connect-Trees stage) or
//! draws one uniform sample (Connect-Nodes stage):
//! - within lambda of the rooted tree (with `sight_filter`, and in sight of its nearest
//!   node, else the sample is dropped; with `sample_gap`, a sample crowding that node is
//!   dropped four times in five), or (with `contact = sight`) in sight of its
//!   nearest node within `join_radius`: Extend the rooted tree toward it. A coarse
//!   grid of the cells holding rooted nodes rules out "within lambda" for most samples
//!   without a nearest query; the sight join beyond lambda is tried on a share of
//!   the samples that follows its success rate;
//! - else (with `goal_steer`, on a share of these samples that follows the tries' success
//!   rate) a sample beyond lambda of the goal tree first pulls it one lambda toward
//!   itself, from its nearest node, if that edge is free and the new node keeps the
//!   spacing; then, against the forest that now holds that node,
//! - within lambda of a heuristic tree: add it to the nearest one if the straight edge
//!   is free;
//! - else: plant a new heuristic tree there (if the footprint fits).
//!
//! C_Tree is incremental: each new node is checked against the other trees'
//! indexes (radius lambda), and contacts queue up. With `contact = sight` a contact
//! also needs the joining segment free (the paper tests distance only, so on a maze
//! most contacts are through a wall). Two heuristic trees in contact are joined by the
//! edge between the two close nodes if it is free, the smaller merged into the larger.
//!
//! With `goal_tree = on` one heuristic tree is planted at the goal: a contact with the
//! tree that holds it is followed along its path to the goal, and a rooted node closer
//! to the goal than any before that sees it starts a run for it. With `goal_route =
//! retry` that tree outlives a follow that stalls: the walk stops at the node that
//! stalled, and a later contact takes it up from there once the rooted tree has come
//! within reach of that node, while follows that cover nothing new back off. Until the
//! rooted tree reaches that node, a share of the sampling iterations (`stall_bias`)
//! extend it toward samples around the node; after 160 × `stall_after` of them the node
//! is given up and passed over.
//!
//! A contact of the rooted tree with a heuristic tree guides the rooted tree:
//! - `guidance = gmm` (paper, eq. 2–3): kappa of its nodes become an equal-weight
//!   diagonal GMM, `guided_extensions` samples of it are Extended toward, then the
//!   tree is deleted;
//! - `guidance = follow`: samples are drawn around the heuristic tree's nodes in
//!   breadth-first order from the contact, each until the rooted tree covers it
//!   (comes within one step of it), from the nearest rooted node and from an anchor
//!   that followed the heuristic edge in turn; a node that takes `stall_after` guided
//!   Extends in a row is skipped with the branch beyond it, and the tree is deleted
//!   once the walk ends.

use super::groups::{
    ExtendSettings, Guidance, APPROACH, BUDGETS, EXTEND, GOAL_BIAS, GUIDANCE, STOPPING,
};
use super::{PlannerInfo, Search};
use crate::model::Propagator;
use crate::outcome::{Outcome, TreeDump, TreeKind};
use crate::params::ParamSpec;
use crate::sampling::{self, Gmm};
use crate::tree::{CoarseGrid, Forest, KinoTree, PointIndex, NO_PARENT};
use crate::validity::Validity;
use rand::seq::index::sample as sample_indices;
use rand::Rng;
use rustc_hash::{FxHashMap, FxHashSet};
use std::collections::VecDeque;

pub static INFO: PlannerInfo = PlannerInfo {
    name: "mt-rrt",
    reference: "MT-RRT paper, Alg. 4, Section IV (multi-tree guided RRT)",
    summary: "a rooted tree guided by many geometric heuristic trees met on the way",
    groups: &[&BUDGETS, &GOAL_BIAS, &EXTEND, &APPROACH, &GUIDANCE, &STOPPING],
    params: &[
        ParamSpec::choice(
            "contact",
            "sight: a contact needs the joining segment free; distance: lambda alone (paper)",
            "sight",
            &["sight", "distance"],
        ),
        ParamSpec::choice(
            "guidance",
            "follow: chase the heuristic tree node by node from the contact; gmm: a fixed budget of GMM samples (paper)",
            "follow",
            &["follow", "gmm"],
        ),
        ParamSpec::whole(
            "guided_extensions",
            "gmm guidance: GMM-guided Extends a contact buys",
            100,
            1,
            1 << 32,
        ),
        ParamSpec::whole(
            "stall_after",
            "follow guidance: guided Extends toward one heuristic node before it is skipped, with the branch beyond it (on the route to the goal with goal_route = retry, the walk stops there instead)",
            25,
            1,
            1 << 32,
        ),
        ParamSpec::whole(
            "gmm_nodes",
            "kappa: heuristic-tree nodes that become GMM components (0 = all)",
            20,
            0,
            1 << 32,
        ),
        ParamSpec::choice(
            "gmm_selection",
            "which kappa nodes: random, or farthest from the contact",
            "random",
            &["random", "farthest"],
        ),
        ParamSpec::real(
            "heuristic_spacing",
            "a sample closer than this to a heuristic node is not added (0 = v_max dt / 2; the paper adds all: 1e-9)",
            0.0,
            0.0,
            1e12,
        ),
        ParamSpec::real(
            "join_radius",
            "a sample this close to the rooted tree extends it, beyond lambda only in sight with contact = sight (within lambda too with sight_filter) (0 = unbounded with contact = sight, else the larger of lambda and extend_steps v_max dt; paper: lambda)",
            0.0,
            0.0,
            1e12,
        ),
        ParamSpec::choice(
            "goal_tree",
            "on: one heuristic tree is planted at the goal (with guidance = follow, a contact with it is followed along its path to the goal; with contact = sight, the closest rooted node yet that sees the goal runs for it); off: all heuristic trees at random states (paper)",
            "on",
            &["on", "off"],
        ),
        ParamSpec::choice(
            "goal_route",
            "with goal_tree and guidance = follow: retry, the goal tree outlives a follow that stalls (the walk stops at the node that stalled and resumes there once the rooted tree reaches it; follows that cover nothing back off, doubling); once, the walk passes over stalled nodes and the tree is deleted after one follow",
            "retry",
            &["retry", "once"],
        ),
        ParamSpec::choice(
            "route_shortcut",
            "with goal_tree and guidance = follow: on, the walk to the goal aims at the farthest node of its route ahead that its anchor sees within one Extend's reach (extend_steps steps, scaled by the robot's agility), and passes the nodes before it; off, node by node",
            "on",
            &["on", "off"],
        ),
        ParamSpec::choice(
            "adaptive_merge",
            "on: the radius within which two heuristic trees merge grows from lambda up to 3 lambda while most recent merges find their segment free (open space), and stays lambda where walls block them; off: lambda (paper)",
            "off",
            &["off", "on"],
        ),
        ParamSpec::choice(
            "goal_steer",
            "with goal_tree: on, a sample that reaches the heuristic trees beyond lambda of the goal tree first grows the goal tree one lambda toward it from its nearest node, as a geometric RRT from the goal would (then the sample is handled as before, by the forest that now holds that node; the chances are rationed by the tries' success rate); off: the goal tree takes only the samples within lambda of it, as the paper's heuristic trees do",
            "on",
            &["on", "off"],
        ),
        ParamSpec::real(
            "stall_bias",
            "with goal_route = retry: while the walk to the goal is stalled at a node, this share of iterations extend the rooted tree's nearest node toward a sample around it (spread v_max dt) instead of a uniform one (0 = off)",
            0.3,
            0.0,
            1.0,
        ),
        ParamSpec::whole(
            "initial_trees",
            "heuristic trees planted at random free states before the search (0: none but the goal tree; the others are planted where samples fall far from every tree; the paper reading: 20)",
            0,
            0,
            1 << 20,
        ),
    ],
    overrides: &[],
    anytime: false,
};

/// How guided Extends toward one heuristic node ended.
enum Reach {
    /// This new rooted node covers it.
    Covered(u32),
    /// This new rooted node is in the goal.
    Goal(u32),
    /// `stall_after` Extends in a row covered nothing.
    Stalled,
    /// A budget ended.
    OutOfBudget,
}

/// A contact found by the incremental C_Tree.
#[derive(Debug, Clone, Copy)]
enum Contact {
    /// The rooted tree's node `rooted` came within lambda of this heuristic-tree node.
    Rooted { info_node: u32, rooted: u32 },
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

/// `adaptive_merge`: the heuristic trees' merge radius is lambda times a scale in
/// [1, MERGE_SCALE_MAX], raised in proportion to how far the recent merge success rate
/// (a moving average over about MERGE_RATE_WINDOW segment checks, from 0.5) lies above
/// MERGE_RATE_FLOOR. Where long merges pass (open rooms, halls) the forest links up in
/// fewer samples; where walls block them (mazes) the rate stays low and the radius stays
/// lambda. Twelfth session, callgrind: 8room 4.011 -> 2.858 G (12 seeds), warehouse 0.484
/// -> 0.428 (20), berlin 0.703 -> 0.630 (20), maze-short 1.386 -> 1.403 (20). Floor 0.5
/// was chaotic (8room 2.351 -> 2.696 G over 6 seeds).
const MERGE_SCALE_MAX: f64 = 3.0;
const MERGE_RATE_FLOOR: f64 = 0.75;
const MERGE_RATE_WINDOW: f64 = 32.0;

struct Run<'s, 'a, P, V> {
    search: &'s mut Search<'a, P, V>,
    root: KinoTree,
    forest: Forest,
    contacts: VecDeque<Contact>,
    counts: Counts,
    lambda: f64,
    /// `adaptive_merge`: on or off, and the recent share of heuristic merges whose
    /// segment was free (stays at its start, below the floor, while off).
    adaptive_merge: bool,
    merge_rate: RecentRate,
    /// Samples this close to the rooted tree extend it (lambda in the paper).
    join: f64,
    /// Samples this close to the rooted tree extend it without a sight join (with
    /// `sight_filter` still only in sight of the nearest node, and with `sample_gap` mostly
    /// not when they crowd it): lambda, or with
    /// `contact = distance` the larger of lambda and `join`.
    local: f64,
    /// Cells of at least `local` that hold a rooted node, up to node `marked`.
    near_root: CoarseGrid,
    marked: usize,
    /// Which far samples get a sight join (see `sight_join_pays`).
    join_gate: TryGate,
    spacing: f64,
    sight: bool,
    follow: bool,
    /// Follow guidance: a heuristic node is covered by a rooted node within `cover`
    /// (one step's reach); samples around it have spread `sigma`; `stall_after`.
    cover: f64,
    sigma: [f64; 2],
    stall_after: u64,
    /// Heuristic-tree node pairs whose joining segment was found blocked.
    blocked: FxHashSet<(u32, u32)>,
    /// The heuristic node planted at the goal (`goal_tree = on`), while its tree lives.
    goal_node: Option<u32>,
    /// `goal_tree = on`.
    goal_tree: bool,
    /// `goal_steer`, and the positions of the nodes in the goal tree (with the trees
    /// merged into it) while it lives.
    goal_steer: bool,
    goal_index: PointIndex,
    steer_gate: TryGate,
    /// The rooted tree's closest approach to the goal centre so far.
    goal_best: f64,
    /// A run for the goal is queued or under way (`Contact::GoalInSight`).
    goal_run_queued: bool,
    /// `goal_route = retry`, and its memory of the route walks: heuristic nodes covered
    /// (with the rooted node that covered them) and nodes that stalled.
    route_retry: bool,
    route_covered: FxHashMap<u32, u32>,
    route_stalled: FxHashSet<u32>,
    /// Iterations a route walk that covered nothing makes the next one wait, and the
    /// iteration before which the next one waits.
    route_backoff: u64,
    route_retry_at: u64,
    /// Route nodes given up on (passed over, as with `once`; see `extend_toward_stall`).
    route_passed: FxHashSet<u32>,
    /// The last walk to the goal left part of its route to walk: it stopped at a stalled
    /// node, or waits out the back-off. Only then does the goal tree outlive the walk.
    route_pending: bool,
    /// The heuristic node the walk to the goal last stalled at, until a rooted node
    /// comes within `cover` of it, and the iterations `stall_bias` has spent at it.
    stalled_at: Option<u32>,
    stall_turns: u64,
    stall_bias: f64,
    /// `route_shortcut`: how far ahead of its anchor the walk to the goal may aim (one
    /// Extend's reach), or 0.
    shortcut_reach: f64,
}

/// The recent share of successes among tries: a moving average of their outcomes (1 or 0)
/// over about `window` of them.
struct RecentRate {
    value: f64,
    window: f64,
}

impl RecentRate {
    fn new(start: f64, window: f64) -> Self {
        RecentRate {
            value: start,
            window,
        }
    }

    fn record(&mut self, ok: bool) {
        self.value += (f64::from(u8::from(ok)) - self.value) / self.window;
    }
}

/// A share of the chances to try something that often fails (a sight join, a goal steer):
/// 8x its recent success rate (over about 64 tries, from 1), at least 1/32, the chances
/// taken spread evenly without a random draw, so that the rest of the search is not
/// reshuffled.
struct TryGate {
    rate: RecentRate,
    credit: f64,
}

impl TryGate {
    fn new() -> Self {
        TryGate {
            rate: RecentRate::new(1.0, 64.0),
            credit: 0.0,
        }
    }

    /// Whether this chance is taken.
    fn pays(&mut self) -> bool {
        self.credit += (8.0 * self.rate.value).clamp(1.0 / 32.0, 1.0);
        if self.credit >= 1.0 {
            self.credit -= 1.0;
            return true;
        }
        false
    }

    /// The outcome of a try that was taken.
    fn record(&mut self, ok: bool) {
        self.rate.record(ok);
    }
}

/// Iterations of `stall_bias` at one stalled node, in units of `stall_after`, before the
/// walk gives it up and passes over it (a corner the robot can never come within a step
/// of would otherwise hold the route, and a share of the iterations, for good).
/// 40 gave maze-long's corners up too soon (21 532 → 32 176 median Extends); 160 never did.
const STALL_TURNS: u64 = 160;


pub fn solve<P: Propagator, V: Validity>(mut search: Search<'_, P, V>) -> Outcome {
    let p = search.params;
    let reach = search.model.max_speed() * search.model.dt();
    let guidance = p.group::<Guidance>();
    let lambda = guidance.lambda(reach);
    let extend_steps = p.group::<ExtendSettings>().steps;
    let sight = p.text("contact") == "sight";
    // In sight, a sample at any distance is one the rooted tree can head for (RRT's move
    // where the map is open); heuristic trees take the samples beyond lambda that the
    // tree cannot see.
    let join = match p.real("join_radius") {
        r if r > 0.0 => r,
        _ if sight => f64::INFINITY,
        _ => lambda.max(extend_steps as f64 * reach),
    };
    let spacing = match p.real("heuristic_spacing") {
        d if d > 0.0 => d,
        _ => 0.5 * search.model.max_speed() * search.model.dt(),
    };
    let follow = p.text("guidance") == "follow";
    let sigma = guidance.sigma(reach);
    let local = if sight { lambda } else { lambda.max(join) };
    let near_root = CoarseGrid::new(search.problem.world.bounds(), local);
    let agility = search.model.agility();
    let mut run = Run {
        root: search.rooted_tree(search.problem.start),
        search: &mut search,
        forest: Forest::new(),
        contacts: VecDeque::new(),
        counts: Counts::default(),
        lambda,
        adaptive_merge: p.text("adaptive_merge") == "on",
        merge_rate: RecentRate::new(0.5, MERGE_RATE_WINDOW),
        join,
        local,
        near_root,
        marked: 0,
        join_gate: TryGate::new(),
        spacing,
        sight,
        follow,
        cover: reach,
        sigma,
        stall_after: p.whole("stall_after"),
        blocked: FxHashSet::default(),
        goal_node: None,
        goal_tree: p.text("goal_tree") == "on",
        goal_steer: p.text("goal_steer") == "on",
        goal_index: PointIndex::new(),
        steer_gate: TryGate::new(),
        goal_best: f64::INFINITY,
        goal_run_queued: false,
        route_retry: p.text("goal_route") == "retry",
        route_covered: FxHashMap::default(),
        route_stalled: FxHashSet::default(),
        route_backoff: 0,
        route_retry_at: 0,
        route_passed: FxHashSet::default(),
        route_pending: false,
        stalled_at: None,
        stall_turns: 0,
        stall_bias: p.real("stall_bias"),
        shortcut_reach: if p.text("route_shortcut") == "on" {
            extend_steps as f64 * reach * agility
        } else {
            0.0
        },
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
        ("info_trees_created", c.created as f64),
        ("info_trees_merged", c.merged as f64),
        ("info_trees_consumed", c.consumed as f64),
        ("info_trees_alive", forest.live_trees() as f64),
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
            if self.search.approach_turn() {
                if let Some(goal) = self.search.approach_goal(&mut self.root) {
                    return Some(goal);
                }
                continue;
            }
            if self.stall_turn() {
                if let Some(goal) = self.extend_toward_stall() {
                    return Some(goal);
                }
                continue;
            }
            let x = self.search.sample();
            if let Some(goal) = self.connect_nodes(x) {
                return Some(goal);
            }
        }
    }

    /// True (with probability `stall_bias`) when the walk to the goal is stalled and this
    /// iteration should work at the node it stalled at. No random number is drawn while
    /// nothing is stalled, so runs that never stall are the same as without it.
    fn stall_turn(&mut self) -> bool {
        self.stalled_at.is_some()
            && self.stall_bias > 0.0
            && self.search.rng.random::<f64>() < self.stall_bias
    }

    /// An Extend of the rooted tree from its nearest node toward a sample around the node
    /// the walk to the goal stalled at. The walk's own Extends (from the anchor, then the
    /// nearest, toward that node) have failed `stall_after` times; samples spread over a
    /// step around it come at the corner from the sides, as uniform samples would, but
    /// here and not all over the map. Returns the goal node if one was reached.
    fn extend_toward_stall(&mut self) -> Option<u32> {
        let node = self.stalled_at?;
        let t = self.forest.position(node);
        let spread = self.cover;
        let x = Gmm::new(vec![t], [spread, spread]).sample(&mut self.search.rng);
        let (near, _) = self.search.node_to_extend(&self.root, x);
        let goal = self.extend_root(near, x);
        self.stall_turns += 1;
        if self.covering(t).is_some() {
            self.stalled_at = None;
        } else if self.stall_turns >= STALL_TURNS * self.stall_after {
            // Given up: the next walk passes over it, at once.
            self.route_stalled.remove(&node);
            self.route_passed.insert(node);
            self.stalled_at = None;
            self.route_retry_at = 0;
            self.route_backoff = 0;
        }
        goal
    }

    /// Marks `node` as the one the walk to the goal is stalled at.
    fn stall_at(&mut self, node: u32) {
        if self.stalled_at != Some(node) {
            self.stalled_at = Some(node);
            self.stall_turns = 0;
        }
        self.route_pending = true;
    }

    /// RandomGenerate: heuristic trees at random free states before the search.
    /// Set-up honours the time limit and Ctrl-C like the search does.
    fn random_generate(&mut self) {
        let bounds = self.search.problem.world.bounds();
        let goal = self.search.problem.goal.centre;
        if let Some(heading) = self.goal_tree.then(|| self.search.goal_pose_heading()).flatten() {
            let root_near = self.nearest_rooted_if_near(goal);
            let g = self.plant(goal, root_near);
            self.forest.set_root_heading(g, heading);
            self.goal_node = Some(g);
            if self.goal_steer {
                self.goal_index.insert(goal, g);
            }
        }
        for _ in 0..self.search.params.count("initial_trees") {
            if !self.search.within_budget() {
                return;
            }
            // A few draws per tree: in a map that is mostly wall some seeds miss.
            for _ in 0..32 {
                let p = sampling::uniform(&mut self.search.rng, bounds);
                if self.search.position_free(p, 0.0) {
                    let root_near = self.nearest_rooted_if_near(p);
                    self.plant(p, root_near);
                    break;
                }
            }
        }
    }

    /// Plants a heuristic tree at `p`; `root_near` is the rooted tree's nearest node to
    /// it and its distance if one is within lambda.
    fn plant(&mut self, p: [f64; 2], root_near: Option<(u32, f64)>) -> u32 {
        let (_, n) = self.forest.new_tree(p, self.search.stats.iterations);
        self.counts.created += 1;
        self.search.stats.nodes += 1;
        self.detect_from_heuristic(n, root_near);
        n
    }

    /// Connect-Nodes stage (Alg. 4 lines 4–13).
    fn connect_nodes(&mut self, x: [f64; 2]) -> Option<u32> {
        // Within lambda a sample extends the rooted tree (the paper: always; with
        // `sight_filter`, when its nearest node sees it; with `sample_gap`, mostly not when
        // it crowds that node), and with `contact = distance` within `join_radius`.
        let nearest = self.nearest_rooted_if_near(x);
        if let Some((near, d)) = nearest {
            if d < self.local {
                // With `sight_filter`, as in RRT: a sample its nearest node does not see
                // is dropped (handing it to the heuristic trees instead measured worse:
                // maze-short 1323 -> 2106 median Extends).
                if self.search.filters_by_sight() && !self.root_sees(near, x) {
                    return None;
                }
                if self.search.crowded(d) {
                    return None;
                }
                // The node to extend is the nearest by the Extend's metric (by pose with
                // the pose `metric`); lambda is a distance by position.
                let near = if self.search.weighs_heading() {
                    self.search.node_to_extend(&self.root, x).0
                } else {
                    near
                };
                return self.extend_root(near, x);
            }
        }
        // Beyond it, up to `join_radius`, only in sight of its nearest node (with
        // `contact = sight`), so that a long Extend is not spent against a wall; the
        // Extend starts at that node, the one seen to be in sight (by position).
        if self.sight && self.join > self.lambda {
            let nearest =
                nearest.or_else(|| self.sight_join_pays().then(|| self.root.nearest(x)));
            if let Some((near, d)) = nearest {
                if d < self.join && self.joins_in_sight(near, x) {
                    return self.extend_root(near, x);
                }
            }
        }
        if self.goal_steer {
            self.steer_goal_tree(x);
        }
        let root_near = nearest.filter(|&(_, d)| d < self.lambda);
        match self.forest.nearest(x) {
            // Dense heuristic trees add nothing but cost: every new node's contact query
            // scans all nodes within lambda.
            Some((_, d)) if d < self.spacing => {}
            Some(_) if !self.search.has_node_room() => {}
            Some((near, d)) if d < self.lambda => {
                let from = self.forest.position(near);
                if self.search.segment_free(from, x) {
                    let n = self.add_heuristic(near, x);
                    self.detect_from_heuristic(n, root_near);
                } else {
                    self.search.invalid(from, x);
                    self.counts.invalid_heuristic += 1;
                }
            }
            _ => {
                if self.search.has_node_room() && self.search.position_free(x, 0.0) {
                    self.plant(x, root_near);
                }
            }
        }
        None
    }

    /// A new heuristic node at `p`, joined to `parent` (in its tree) by a free edge.
    fn add_heuristic(&mut self, parent: u32, p: [f64; 2]) -> u32 {
        let tree = self.forest.tree_of[parent as usize];
        let n = self
            .forest
            .add_node(tree, parent, p, self.search.stats.iterations);
        self.search.stats.nodes += 1;
        if self.goal_steer && self.holds_goal(tree) {
            self.goal_index.insert(p, n);
        }
        n
    }

    /// True when `tree` is the live tree that holds the goal node.
    fn holds_goal(&self, tree: u32) -> bool {
        self.goal_node.map(|g| self.forest.tree_of[g as usize]) == Some(tree)
    }

    /// `goal_steer`: grows the goal tree one lambda from its nearest node toward `x`, when
    /// `x` lies beyond lambda of it, the new node keeps the spacing and the edge is free.
    /// The goal tree then spreads through the free space as a geometric RRT rooted at the
    /// goal would, at a segment check a sample, and the rooted tree meets it sooner. In
    /// narrow corridors a lambda-long edge is nearly always blocked (1 in 4000 passed on
    /// maze-short), so the tries are rationed by their success rate (`TryGate`). The gate
    /// rations the chances (every sample that reaches here), before the nearest query it
    /// saves; a chance whose sample is within lambda of the goal tree is spent untried.
    fn steer_goal_tree(&mut self, x: [f64; 2]) {
        if self.goal_node.is_none() || !self.search.has_node_room() || !self.steer_gate.pays() {
            return;
        }
        let Some((d2, site)) = self.goal_index.nearest_site(x) else {
            return;
        };
        let d = d2.sqrt();
        if d <= self.lambda {
            return;
        }
        let near = self
            .goal_index
            .site_nodes(site)
            .next()
            .expect("a site in the goal index has nodes");
        debug_assert!(self.holds_goal(self.forest.tree_of[near as usize]));
        let from = self.forest.position(near);
        let k = self.lambda / d;
        let y = [from[0] + k * (x[0] - from[0]), from[1] + k * (x[1] - from[1])];
        if matches!(self.forest.nearest(y), Some((_, e)) if e < self.spacing) {
            return;
        }
        let free = self.search.segment_free(from, y);
        self.counts.goal_steers_tried += 1;
        self.steer_gate.record(free);
        if !free {
            self.search.invalid(from, y);
            self.counts.invalid_heuristic += 1;
            return;
        }
        let n = self.add_heuristic(near, y);
        self.counts.goal_steers += 1;
        let root_near = self
            .nearest_rooted_if_near(y)
            .filter(|&(_, e)| e < self.lambda);
        self.detect_from_heuristic(n, root_near);
    }

    /// The rooted tree's nearest node to `p` and its distance, or None when no node is
    /// within `local` of it. Most samples are that far, and the coarse grid says so at a
    /// fraction of a nearest query's cost.
    fn nearest_rooted_if_near(&mut self, p: [f64; 2]) -> Option<(u32, f64)> {
        for k in self.marked..self.root.len() {
            self.near_root.mark(self.root.state(k as u32).position());
        }
        self.marked = self.root.len();
        self.near_root
            .any_near(p)
            .then(|| self.root.nearest(p))
    }

    /// Whether to try a sight join for a sample beyond lambda that the coarse grid placed
    /// far from the rooted tree. Each try costs a full nearest query and a segment check;
    /// in the open many succeed, on a maze almost none (2 in 10^5 on maze-long). So a
    /// share of such samples gets one, as the `TryGate` sets it.
    fn sight_join_pays(&mut self) -> bool {
        self.join_gate.pays()
    }

    /// A sight join's check (`root_sees`), tallied for `sight_join_pays`.
    fn joins_in_sight(&mut self, near: u32, x: [f64; 2]) -> bool {
        self.counts.sight_joins_tried += 1;
        let free = self.root_sees(near, x);
        self.counts.sight_joins += u64::from(free);
        self.join_gate.record(free);
        free
    }

    /// True when the segment from the rooted node `near` to `x` is free (one collision check).
    fn root_sees(&mut self, near: u32, x: [f64; 2]) -> bool {
        self.search.segment_free(self.root.state(near).position(), x)
    }

    /// True when a contact between points a and b counts (line of sight if asked).
    fn in_contact(&mut self, a: [f64; 2], b: [f64; 2]) -> bool {
        if !self.sight || self.search.segment_free(a, b) {
            return true;
        }
        self.counts.blocked_contacts += 1;
        false
    }

    /// Extends the rooted tree from `near` toward `x`; returns the node if it reached the goal.
    fn extend_root(&mut self, near: u32, x: [f64; 2]) -> Option<u32> {
        let n = self.search.extend_from(&mut self.root, near, x)?;
        if self.search.in_goal(&self.root.state(n)) {
            return Some(n);
        }
        if self.forest.live_trees() == 0 {
            return None;
        }
        let p = self.root.state(n).position();
        self.sight_of_goal(n, p);
        // The nearest node of each heuristic tree within lambda.
        let mut found: Vec<(u32, f64)> = Vec::new();
        let forest = &self.forest;
        forest.for_each_within(p, self.lambda, |m, d| {
            let t = forest.tree_of[m as usize];
            match found.iter_mut().find(|(f, _)| forest.tree_of[*f as usize] == t) {
                Some(slot) if d < slot.1 => *slot = (m, d),
                Some(_) => {}
                None => found.push((m, d)),
            }
        });
        found.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        for (m, _) in found {
            if self.in_contact(p, self.forest.position(m)) {
                self.contacts.push_back(Contact::Rooted {
                    info_node: m,
                    rooted: n,
                });
            }
        }
        None
    }

    /// With `goal_tree`: a new rooted node closer to the goal centre than any before
    /// starts a run for the goal when it sees it, at any distance (one segment check per
    /// record). A record behind a wall still counts, so a later node in sight but farther
    /// away does not check: that keeps the checks few. At most one run is queued or under
    /// way at a time.
    fn sight_of_goal(&mut self, n: u32, p: [f64; 2]) {
        if !(self.goal_tree && self.sight) {
            return;
        }
        let q = self.search.problem.goal.centre;
        let d = (p[0] - q[0]).hypot(p[1] - q[1]);
        if d >= self.goal_best {
            return;
        }
        self.goal_best = d;
        if !self.goal_run_queued && d >= self.lambda && self.search.segment_free(p, q) {
            self.goal_run_queued = true;
            self.contacts.push_back(Contact::GoalInSight { rooted: n });
        }
    }

    /// C_Tree for a new heuristic-tree node: against the rooted tree and the other heuristic
    /// trees. `root_near`: the rooted tree's nearest node to it and its distance if one is
    /// within lambda, which the caller has already looked up (the rooted tree has not grown
    /// since).
    fn detect_from_heuristic(&mut self, n: u32, root_near: Option<(u32, f64)>) {
        let p = self.forest.position(n);
        if let Some((r, d)) = root_near {
            if d < self.lambda && self.in_contact(self.root.state(r).position(), p) {
                self.contacts.push_back(Contact::Rooted {
                    info_node: n,
                    rooted: r,
                });
                return;
            }
        }
        let own = self.forest.tree_of[n as usize];
        // The nearest node of each other tree within lambda.
        let mut best: Vec<(u32, f64)> = Vec::new();
        let radius = self.merge_radius();
        let forest = &self.forest;
        forest.for_each_within(p, radius, |m, d| {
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
            Contact::Rooted { info_node, rooted } => {
                let tree = self.forest.tree_of[info_node as usize];
                if !self.forest.is_alive(tree) {
                    return None;
                }
                let holds_goal = self.holds_goal(tree);
                let goal = if self.follow {
                    self.follow_tree(info_node, rooted)
                } else {
                    self.gmm_guidance(tree, info_node)
                };
                // The rest of the route to the goal stays for the next contact to take up.
                if goal.is_none() && holds_goal && self.follow && self.route_retry && self.route_pending
                {
                    return None;
                }
                self.forest.remove_tree(tree);
                if holds_goal {
                    self.goal_node = None;
                    self.goal_index = PointIndex::new();
                }
                self.counts.consumed += 1;
                goal
            }
            Contact::GoalInSight { rooted } => {
                // Guided Extends toward samples around the goal, all from the node that
                // sees it (moved along as the run gets nearer). New records during the
                // run queue no further runs.
                let t = self.search.problem.goal.centre;
                let reach = self.reach_target(t, rooted, &mut 0, false);
                self.goal_run_queued = false;
                match reach {
                    Reach::Goal(goal) => Some(goal),
                    _ => None,
                }
            }
            Contact::Heuristic { a, b } => {
                let (ta, tb) = (
                    self.forest.tree_of[a as usize],
                    self.forest.tree_of[b as usize],
                );
                if ta == tb || !self.forest.is_alive(ta) || !self.forest.is_alive(tb) {
                    return None;
                }
                let key = (a.min(b), a.max(b));
                if self.blocked.contains(&key) {
                    return None;
                }
                let (pa, pb) = (self.forest.position(a), self.forest.position(b));
                let ok = self.search.segment_free(pa, pb);
                if self.adaptive_merge {
                    self.merge_rate.record(ok);
                }
                if ok {
                    if self.goal_steer && (self.holds_goal(ta) || self.holds_goal(tb)) {
                        let other = if self.holds_goal(ta) { tb } else { ta };
                        for &m in self.forest.nodes(other) {
                            self.goal_index.insert(self.forest.position(m), m);
                        }
                    }
                    self.forest.merge(a, b);
                    self.counts.merged += 1;
                } else {
                    self.blocked.insert(key);
                    self.search.invalid(pa, pb);
                    self.counts.invalid_heuristic += 1;
                }
                None
            }
        }
    }

    /// The radius within which two heuristic trees merge: lambda, raised with
    /// `adaptive_merge` by how far the recent merge success rate lies above the floor.
    fn merge_radius(&self) -> f64 {
        let share = (self.merge_rate.value - MERGE_RATE_FLOOR) / (1.0 - MERGE_RATE_FLOOR);
        self.lambda * (1.0 + (MERGE_SCALE_MAX - 1.0) * share.clamp(0.0, 1.0))
    }

    /// The paper's guidance: a fixed budget of Extends toward GMM samples.
    fn gmm_guidance(&mut self, tree: u32, contact: u32) -> Option<u32> {
        let gmm = self.heuristic_gmm(tree, contact);
        for _ in 0..self.search.params.whole("guided_extensions") {
            if !self.search.next_iteration() {
                break;
            }
            self.counts.guided += 1;
            let x = gmm.sample(&mut self.search.rng);
            let (near, _) = self.search.node_to_extend(&self.root, x);
            if let Some(goal) = self.extend_root(near, x) {
                return Some(goal);
            }
        }
        None
    }

    /// Follows the heuristic tree from the contact, node by node in breadth-first
    /// order (a walk that visits only as far as the rooted tree gets), until every node
    /// is covered or the rooted tree stalls. The tree that holds the goal node is
    /// followed along its path to the goal only (`follow_goal_route`).
    ///
    /// Extends toward a node alternate between two starts. The first is the rooted
    /// tree's nearest node, as in the paper's Extend; on a map of walls it often lies
    /// behind one. The second is an anchor: the node that covered the target's parent
    /// (the contact's rooted node for the first target), moved to each new node that
    /// gets nearer. The heuristic edge from the parent is free, so the anchor is on the
    /// right side of the walls. A node that stalls is skipped, with the branch beyond
    /// it; the walk goes on with the rest (the paper deletes the tree after a fixed
    /// budget, and a first stall used to end the walk).
    fn follow_tree(&mut self, contact: u32, rooted: u32) -> Option<u32> {
        let tree = self.forest.tree_of[contact as usize];
        if let Some(g) = self
            .goal_node
            .filter(|&g| self.forest.tree_of[g as usize] == tree)
        {
            return self.follow_goal_route(contact, g, rooted);
        }
        let mut stalled = 0;
        let mut seen: FxHashSet<u32> = FxHashSet::default();
        let mut queue = VecDeque::from([(contact, rooted)]);
        seen.insert(contact);
        while let Some((target, anchor)) = queue.pop_front() {
            let covering = match self.cover_node(target, anchor, &mut stalled) {
                Reach::Covered(n) => n,
                Reach::Goal(goal) => return Some(goal),
                Reach::OutOfBudget => return None,
                Reach::Stalled => continue,
            };
            for m in self.forest.neighbours(target) {
                if seen.insert(m) {
                    queue.push_back((m, covering));
                }
            }
        }
        None
    }

    /// Follows the goal tree's path from `contact` to the goal node `g`. With
    /// `goal_route = retry` a walk that covers no new node makes the next one wait,
    /// twice as long each time (from `stall_after` iterations): on a maze the rooted tree
    /// touches the goal tree again and again behind the same corner, and every walk would
    /// spend `stall_after` Extends there.
    fn follow_goal_route(&mut self, contact: u32, g: u32, rooted: u32) -> Option<u32> {
        if self.route_retry && self.search.stats.iterations < self.route_retry_at {
            self.route_pending = true;
            return None;
        }
        let route = self.forest.path(contact, g);
        let known = self.route_covered.len();
        let goal = self.follow_route(&route, rooted);
        if self.route_retry && goal.is_none() {
            if self.route_covered.len() > known {
                self.route_backoff = 0;
            } else {
                self.route_backoff = (2 * self.route_backoff).max(self.stall_after);
                self.route_retry_at = self.search.stats.iterations + self.route_backoff;
            }
        }
        goal
    }

    /// Follows the heuristic nodes of `route` in order from `anchor`. With `goal_route =
    /// once`, a node that stalls is passed over and the anchor stays (the next node is
    /// still on the way). With `retry` the walk stops there: on a maze the next node is
    /// round the corner that stalled it. Nodes covered before are passed at once, from
    /// the rooted node that covered them; a node that stalled before lets the walk on
    /// only once a rooted node has come within reach of it.
    fn follow_route(&mut self, route: &[u32], mut anchor: u32) -> Option<u32> {
        let mut stalled = 0;
        self.route_pending = false;
        let mut at = 0;
        while at < route.len() {
            let target = route[at];
            at += 1;
            if let Some(&n) = self.route_covered.get(&target) {
                anchor = n;
                continue;
            }
            if self.route_passed.contains(&target) {
                continue;
            }
            if self.route_stalled.contains(&target) {
                let Some(n) = self.covering(self.forest.position(target)) else {
                    // `stall_bias` stays at the node that stalled a walk last: pointing it
                    // back here measured worse (door: 7853 → 10 548 median Extends).
                    self.route_pending = true;
                    return None;
                };
                self.counts.covered += 1;
                self.route_covered.insert(target, n);
                anchor = n;
                continue;
            }
            // A shortcut that stalls falls back to the next node itself.
            let ahead = self.route_ahead(route, at - 1, anchor);
            let mut reach = Reach::Stalled;
            if ahead >= at {
                reach = self.cover_node(route[ahead], anchor, &mut stalled);
            }
            let passed = if matches!(reach, Reach::Stalled) {
                reach = self.cover_node(target, anchor, &mut stalled);
                &route[at - 1..at]
            } else {
                &route[at - 1..=ahead]
            };
            match reach {
                Reach::Covered(n) => {
                    if self.route_retry {
                        for &k in passed {
                            self.route_covered.insert(k, n);
                        }
                    }
                    at += passed.len() - 1;
                    anchor = n;
                }
                Reach::Goal(goal) => return Some(goal),
                Reach::OutOfBudget => return None,
                Reach::Stalled if self.route_retry => {
                    self.route_stalled.insert(target);
                    self.stall_at(target);
                    return None;
                }
                Reach::Stalled => {}
            }
        }
        None
    }

    /// `route_shortcut`: the farthest index of `route` after `at` whose node the walk may
    /// aim at straight from `anchor`, or `at`. Every node up to it is within
    /// `shortcut_reach` of the anchor and in its sight, and was not covered, passed over
    /// or stalled at before (those keep their own handling). A heuristic route zigzags
    /// (its nodes are uniform samples within lambda of each other): node by node, the
    /// rooted tree copied every zigzag (warehouse: paths 1.6x the geodesic).
    fn route_ahead(&mut self, route: &[u32], at: usize, anchor: u32) -> usize {
        let reach = self.shortcut_reach;
        if reach <= 0.0 {
            return at;
        }
        let a = self.root.state(anchor).position();
        let mut best = at;
        for (k, &node) in route.iter().enumerate().skip(at + 1) {
            let p = self.forest.position(node);
            if (p[0] - a[0]).hypot(p[1] - a[1]) > reach
                || self.route_covered.contains_key(&node)
                || self.route_passed.contains(&node)
                || self.route_stalled.contains(&node)
                || !self.search.segment_free(a, p)
            {
                break;
            }
            best = k;
        }
        best
    }

    /// Covers heuristic node `target`: at once if a rooted node is within `cover`, else
    /// by `reach_target` from `anchor`, alternating with the nearest. After a stall the
    /// count starts again for the next node.
    fn cover_node(&mut self, target: u32, anchor: u32, stalled: &mut u64) -> Reach {
        let t = self.forest.position(target);
        if let Some(n) = self.covering(t) {
            self.counts.covered += 1;
            return Reach::Covered(n);
        }
        let reach = self.reach_target(t, anchor, stalled, true);
        if matches!(reach, Reach::Stalled) {
            *stalled = 0;
        }
        reach
    }

    /// The rooted tree's nearest node to `t` if it is within `cover` of it.
    fn covering(&self, t: [f64; 2]) -> Option<u32> {
        let (n, d) = self.root.nearest(t);
        (d <= self.cover).then_some(n)
    }

    /// Guided Extends toward heuristic node position `t` until a new rooted node lands
    /// within `cover` of it: from the `anchor` (moved to each new node that gets nearer
    /// `t`), alternating with the rooted tree's nearest node to the sample if `alternate`.
    fn reach_target(
        &mut self,
        t: [f64; 2],
        mut anchor: u32,
        stalled: &mut u64,
        alternate: bool,
    ) -> Reach {
        let (cover, sigma, stall_after) = (self.cover, self.sigma, self.stall_after);
        let dist = |p: [f64; 2]| (p[0] - t[0]).hypot(p[1] - t[1]);
        let mut anchor_d = dist(self.root.state(anchor).position());
        // Without `alternate`, every Extend starts at the anchor.
        let mut from_anchor = !alternate;
        loop {
            if *stalled >= stall_after {
                return Reach::Stalled;
            }
            if !self.search.next_iteration() {
                return Reach::OutOfBudget;
            }
            self.counts.guided += 1;
            let x = Gmm::new(vec![t], sigma).sample(&mut self.search.rng);
            let near = if from_anchor {
                anchor
            } else {
                self.search.node_to_extend(&self.root, x).0
            };
            let before = self.root.len();
            if let Some(goal) = self.extend_root(near, x) {
                return Reach::Goal(goal);
            }
            if self.root.len() > before {
                let q = (self.root.len() - 1) as u32;
                let d = dist(self.root.state(q).position());
                if d <= cover {
                    self.counts.covered += 1;
                    *stalled = 0;
                    return Reach::Covered(q);
                }
                if from_anchor && d < anchor_d {
                    (anchor, anchor_d) = (q, d);
                }
            }
            if alternate {
                from_anchor = !from_anchor;
            }
            *stalled += 1;
        }
    }

    /// HeuristicState's distribution: kappa nodes of `tree` as equal-weight components.
    fn heuristic_gmm(&mut self, tree: u32, contact: u32) -> Gmm {
        let params = self.search.params;
        let nodes = self.forest.nodes(tree);
        let kappa = match params.count("gmm_nodes") {
            0 => nodes.len(),
            k => k.min(nodes.len()),
        };
        let chosen: Vec<u32> = if params.text("gmm_selection") == "farthest" {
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
        } else {
            sample_indices(&mut self.search.rng, nodes.len(), kappa)
                .into_iter()
                .map(|i| nodes[i])
                .collect()
        };
        let means = chosen.iter().map(|&n| self.forest.position(n)).collect();
        Gmm::new(means, self.sigma)
    }
}

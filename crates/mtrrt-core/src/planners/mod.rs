//! Planners: each is one file holding its loop and its `INFO` (name, reference,
//! parameters); `registry!` below lists them, and every list of planner names
//! (CLI, Python, errors, `mtrrt params`, bench) derives from it.
//!
//! `Search` carries what every loop shares: budgets, the seeded RNG, counters, the
//! model, the validity check and the control-grid Extend.

use crate::braking::{braking_into, can_stop};
use crate::close::CloseSamples;
use crate::controls::{GridControls, RandomControls};
use crate::error::{Error, Result};
use crate::extend::{cheapest, CostWeights};
use crate::model::{Propagator, Unicycle};
use crate::outcome::{Outcome, Stats, Status, TreeDump};
use crate::params::{ParamSpec, ParamValue, Params, SWITCH};
use crate::problem::Problem;
use crate::robot::State;
use crate::sampling;
use crate::tree::KinoTree;
use crate::validity::{Validity, WorldValidity};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

/// The search every registered planner runs on: the unicycle against the world.
pub type UnicycleSearch<'a> = Search<'a, Unicycle, WorldValidity<'a>>;

/// What a planner is and how to run it.
pub struct PlannerInfo {
    /// The name used everywhere a planner is chosen (CLI, Python, harness).
    pub name: &'static str,
    /// Where it comes from.
    pub reference: &'static str,
    /// One line on what it does.
    pub summary: &'static str,
    /// Shared parameter groups it reads (budgets, the Extend, ...).
    pub groups: &'static [&'static [ParamSpec]],
    /// Its own parameters.
    pub params: &'static [ParamSpec],
    /// Keeps improving its solution until a budget ends.
    pub anytime: bool,
    pub solve: for<'a> fn(UnicycleSearch<'a>) -> Outcome,
}

impl PlannerInfo {
    /// Every parameter it reads, groups first.
    pub fn all_params(&self) -> impl Iterator<Item = &'static ParamSpec> {
        self.groups
            .iter()
            .flat_map(|g| g.iter())
            .chain(self.params.iter())
    }

    pub fn defaults(&self) -> Params {
        Params::defaults(self.name, self.all_params())
    }
}

macro_rules! registry {
    ($($module:ident),* $(,)?) => {
        $(mod $module;)*
        /// Every planner, in the order the paper introduces them, then the peers.
        pub static PLANNERS: &[&PlannerInfo] = &[$(&$module::INFO),*];
    };
}

registry!(rrt, b2u_rrt, mt_rrt, sst, kpiece);

/// Budgets every planner honours.
pub static BUDGETS: &[ParamSpec] = &[
    ParamSpec::whole(
        "max_iterations",
        "budget of samples drawn (uniform and heuristic)",
        200_000,
        1,
        1 << 40,
    ),
    ParamSpec {
        name: "time_limit",
        doc: "budget of wall time in seconds, set-up included",
        default: crate::params::DefaultValue::Real(10.0),
        range: crate::params::Range::Real {
            lo: 0.0,
            hi: 1e7,
            open_low: true,
        },
    },
    ParamSpec::whole(
        "max_nodes",
        "budget of nodes over all trees (memory: ~100 bytes a node)",
        5_000_000,
        1,
        1 << 32,
    ),
];

/// Goal-biased sampling as the paper's planners use it (off, as in the paper).
pub static GOAL_BIAS: &[ParamSpec] = &[ParamSpec::real(
    "goal_bias",
    "probability of sampling inside the goal disk (paper: 0)",
    0.0,
    0.0,
    1.0,
)];

/// The control-grid Extend (Alg. 2–3) and the search-efficiency choices around it.
pub static EXTEND: &[ParamSpec] = &[
    ParamSpec::whole(
        "n_v",
        "delta_nv: linear-velocity candidates of the control grid",
        5,
        1,
        1000,
    ),
    ParamSpec::whole(
        "n_omega",
        "delta_nomega: angular-velocity candidates of the control grid",
        5,
        1,
        1000,
    ),
    ParamSpec::real(
        "w1",
        "weight of the normalised distance in the Extend cost",
        1.0,
        0.0,
        1e12,
    ),
    ParamSpec::real(
        "w2",
        "weight of the bearing error in the Extend cost",
        0.3,
        0.0,
        1e12,
    ),
    ParamSpec::choice(
        "free_sampling",
        "on: uniform samples where the robot's centre fits; off: anywhere in the map (paper)",
        "on",
        SWITCH,
    ),
    ParamSpec::choice(
        "spin",
        "on: the grid keeps turn-in-place (v = 0) candidates (paper); off: the slowest motion instead",
        "off",
        SWITCH,
    ),
    ParamSpec::whole(
        "extend_checks",
        "cheapest candidates collision-checked per Extend before it counts as invalid (paper: 1)",
        3,
        1,
        1000,
    ),
    ParamSpec::whole(
        "retire_after",
        "failed Extends after which a node leaves the nearest-neighbour index (0 = never, paper)",
        4,
        0,
        65535,
    ),
    ParamSpec::real(
        "approach_bias",
        "probability that an iteration makes a random motion from one of the 30 states closest to the goal, once one is within 20 steps of it (OMPL's CloseSamples; paper: 0)",
        0.05,
        0.0,
        1.0,
    ),
    ParamSpec::whole(
        "extend_steps",
        "steps an Extend may take toward its sample, re-choosing the cheapest control each step (paper: 1)",
        10,
        1,
        100_000,
    ),
    ParamSpec::choice(
        "sight_filter",
        "on: a sample that its nearest node does not see (the robot cannot sweep the straight segment between them) is dropped without an Extend (RRT, B2U-RRT; MT-RRT: the samples within lambda of its rooted tree); off: it extends that node (paper); disk robots under the position metric only",
        "on",
        SWITCH,
    ),
    ParamSpec::real(
        "sample_gap",
        "a sample nearer than this many steps (of the largest |v| times dt, scaled by the robot's agility: the least share of its speed and turn-rate ranges that one step can change) to its nearest node is dropped 4 times in 5 without an Extend, as where the tree already is it only adds density (RRT, B2U-RRT; MT-RRT: the samples within lambda of its rooted tree); position metric only; 0 = never (paper)",
        0.25,
        0.0,
        100.0,
    ),
    ParamSpec::choice(
        "metric",
        "the node to extend: the nearest by position (paper), or by pose to the sample given a random heading; auto: by pose for footprints other than a disk, whose heading decides where they fit",
        "auto",
        &["auto", "position", "pose"],
    ),
    ParamSpec::real(
        "heading_weight",
        "metric = pose: a radian of heading weighs this many turning radii at full speed (the larger of v_max and -v_min, over omega_max; a robot that cannot turn keeps the position metric)",
        1.0,
        0.0,
        1e6,
    ),
];

/// The share of crowded samples (`sample_gap`) that still extend their nearest node.
const CROWDED_KEEP: f64 = 0.2;

/// Steps a Monte-Carlo motion holds its control for at most, by default (OMPL's 10).
const MOTION_STEPS: u64 = 10;

/// The Monte-Carlo motion's length (SST, KPIECE1: `Search::random_motion`).
pub const MAX_STEPS: ParamSpec = ParamSpec::whole(
    "max_steps",
    "a random control is held for 1..max_steps steps",
    MOTION_STEPS,
    1,
    100_000,
);

/// The braking filter (see `braking`), with a planner's own default.
pub const fn stoppable(default: &'static str) -> ParamSpec {
    ParamSpec::choice(
        "stoppable",
        "on: a state joins a tree only if it can brake to rest without collision; off: any free state (paper, OMPL)",
        default,
        SWITCH,
    )
}

/// Braking into a goal at rest (see `braking`).
const BRAKE_TO_GOAL: ParamSpec = ParamSpec::choice(
    "brake_to_goal",
    "on: a new node near the goal that brakes to rest inside it ends the search with that braking; off: paper, OMPL",
    "on",
    SWITCH,
);

/// Braking, as the tree planners read it (KPIECE1 declares `stoppable` off by default).
pub static STOPPING: &[ParamSpec] = &[stoppable("on"), BRAKE_TO_GOAL];

/// Braking into the goal alone.
pub static GOAL_BRAKING: &[ParamSpec] = &[BRAKE_TO_GOAL];

/// The heuristic guidance MT-RRT and B2U-RRT share: lambda and the GMM's spread.
pub static GUIDANCE: &[ParamSpec] = &[
    ParamSpec::real(
        "connect_radius",
        "lambda: distance at which a sample joins a tree and trees meet (0 = 3 v_max dt)",
        0.0,
        0.0,
        1e12,
    ),
    ParamSpec::real(
        "gmm_sigma_x",
        "sigma_x of every GMM component in map units (0 = v_max dt / 2)",
        0.0,
        0.0,
        1e12,
    ),
    ParamSpec::real(
        "gmm_sigma_y",
        "sigma_y of every GMM component in map units (0 = v_max dt / 2)",
        0.0,
        0.0,
        1e12,
    ),
];

/// lambda, or its default relative to one step's reach.
pub(super) fn connect_radius<P: Propagator>(value: f64, model: &P) -> f64 {
    if value > 0.0 {
        value
    } else {
        3.0 * model.max_speed() * model.dt()
    }
}

/// (sigma_x, sigma_y), each defaulting to half a step's reach.
pub(super) fn gmm_sigma<P: Propagator>(p: &crate::params::Params, model: &P) -> [f64; 2] {
    let auto = 0.5 * model.max_speed() * model.dt();
    let pick = |x: f64| if x > 0.0 { x } else { auto };
    [pick(p.real("gmm_sigma_x")), pick(p.real("gmm_sigma_y"))]
}

/// The planner called `name`.
pub fn planner(name: &str) -> Result<&'static PlannerInfo> {
    PLANNERS
        .iter()
        .copied()
        .find(|p| p.name == name)
        .ok_or_else(|| Error::UnknownPlanner {
            name: name.to_string(),
            known: names().join(", "),
        })
}

/// Names of all planners.
pub fn names() -> Vec<&'static str> {
    PLANNERS.iter().map(|p| p.name).collect()
}

/// `planner`'s defaults with the given overrides applied in order.
pub fn params_for<'a>(
    planner_name: &str,
    pairs: impl IntoIterator<Item = (&'a str, ParamValue)>,
) -> Result<Params> {
    let info = planner(planner_name)?;
    let mut p = info.defaults();
    for (k, v) in pairs {
        p.set(k, &v)?;
    }
    Ok(p)
}

/// How a run reports beyond its path and statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    pub seed: u64,
    /// Copy the trees out (costs memory on large runs; the bench does not).
    pub keep_trees: bool,
    /// Log every invalid connection (for animations).
    pub record_invalid: bool,
}

impl Options {
    pub fn seed(seed: u64) -> Self {
        Options {
            seed,
            keep_trees: true,
            record_invalid: false,
        }
    }
}

/// Runs the planner `params` belong to on `problem`: reproducible from (problem,
/// params, seed) while the iteration or node budget, not the clock, ends the run.
pub fn solve(
    problem: &Problem,
    params: &Params,
    options: Options,
    cancel: &mut dyn FnMut() -> bool,
) -> Result<Outcome> {
    let info = planner(params.planner())?;
    let model = Unicycle {
        limits: problem.robot.limits,
    };
    let valid = WorldValidity {
        world: problem.world,
        robot: problem.robot,
    };
    Ok((info.solve)(Search::new(
        problem, model, valid, params, options, cancel,
    )))
}

/// The goal approach starts once a node is this many steps' reach from the goal disk.
const APPROACH_STEPS: f64 = 20.0;

/// The closest approach to the goal so far: (excess, node of the rooted tree).
type Closest = ((f64, f64), u32);

/// The state every planner loop shares.
pub struct Search<'a, P, V> {
    pub problem: &'a Problem<'a>,
    pub model: P,
    pub valid: V,
    pub params: &'a Params,
    pub rng: ChaCha8Rng,
    pub stats: Stats,
    pub options: Options,
    grid: GridControls,
    weights: CostWeights,
    extend_checks: usize,
    retire_after: u16,
    free_sampling: bool,
    extend_steps: usize,
    stoppable: bool,
    brake_to_goal: bool,
    braking: Vec<State>,
    approach_bias: f64,
    /// Map units a radian of heading weighs in the nearest-node choice (0 = position only).
    heading_rho: f64,
    /// `sight_filter`: only a nearest node in sight of its sample is extended.
    sight_filter: bool,
    /// `sample_gap` in map units (0 = off, and under the pose metric): samples nearer
    /// their nearest node are crowded.
    sample_gap: f64,
    close: CloseSamples,
    /// Heading and speed excesses are weighed in units of one step's reach.
    reach: f64,
    motion: Vec<State>,
    centre_clearance: f64,
    max_iterations: u64,
    max_nodes: u64,
    goal_bias: f64,
    ranked: Vec<(f64, State)>,
    closest: Closest,
    invalid_log: Vec<[f64; 5]>,
    started: Instant,
    deadline: Instant,
    cancel: &'a mut dyn FnMut() -> bool,
    stopped: Option<Status>,
}

fn has(params: &Params, name: &str) -> bool {
    params.names().contains(&name)
}

/// A radian of heading in map units for the nearest-node choice (0 = by position):
/// `heading_weight` turning radii at full speed, v_max / omega_max, the distance over
/// which a radian of heading is made up.
fn heading_rho(params: &Params, robot: &crate::robot::Robot) -> f64 {
    if !has(params, "metric") {
        return 0.0;
    }
    let pose = match params.text("metric") {
        "pose" => true,
        "auto" => !matches!(robot.footprint, crate::robot::Footprint::Disk { .. }),
        _ => false,
    };
    let limits = &robot.limits;
    let speed = limits.v_max.max(-limits.v_min);
    if pose && limits.omega_max > 0.0 && speed > 0.0 {
        params.real("heading_weight") * speed / limits.omega_max
    } else {
        0.0
    }
}

/// Reads the EXTEND group, falling back to the paper's Extend for planners without it.
fn extend_settings(params: &Params) -> (GridControls, CostWeights, usize, u16, bool) {
    if !has(params, "n_v") {
        return (
            GridControls::new(5, 5, false),
            CostWeights {
                w1: 1.0,
                w2: 0.3,
                inv_scale: 1.0,
            },
            1,
            0,
            true,
        );
    }
    (
        GridControls::new(
            params.count("n_v"),
            params.count("n_omega"),
            !params.on("spin"),
        ),
        CostWeights {
            w1: params.real("w1"),
            w2: params.real("w2"),
            inv_scale: 1.0,
        },
        params.count("extend_checks"),
        params.whole("retire_after").min(u64::from(u16::MAX)) as u16,
        params.on("free_sampling"),
    )
}

impl<'a, P: Propagator, V: Validity> Search<'a, P, V> {
    pub fn new(
        problem: &'a Problem<'a>,
        model: P,
        valid: V,
        params: &'a Params,
        options: Options,
        cancel: &'a mut dyn FnMut() -> bool,
    ) -> Self {
        let started = Instant::now();
        let (grid, mut weights, extend_checks, retire_after, free_sampling) =
            extend_settings(params);
        weights.inv_scale = 1.0 / problem.scale();
        let start = problem.start;
        let reach = model.max_speed() * model.dt();
        let rho = heading_rho(params, problem.robot);
        // Under the pose metric the nearest node's distance is not a position's: no gap.
        let sample_gap = if has(params, "sample_gap") && rho == 0.0 {
            params.real("sample_gap") * reach * model.agility()
        } else {
            0.0
        };
        // A robot that can never stand still (v_min > 0) has no braking to test.
        let can_rest = model.can_stop(&State {
            v: 0.0,
            omega: 0.0,
            ..start
        });
        let mut close = CloseSamples::default();
        let e = problem.goal.excess(&start);
        close.consider(e.0 + e.1 * reach, 0);
        Search {
            problem,
            model,
            valid,
            params,
            rng: ChaCha8Rng::seed_from_u64(options.seed),
            stats: Stats::default(),
            options,
            grid,
            weights,
            extend_checks,
            retire_after,
            free_sampling,
            extend_steps: if has(params, "extend_steps") {
                params.count("extend_steps")
            } else {
                1
            },
            stoppable: has(params, "stoppable") && params.on("stoppable") && can_rest,
            brake_to_goal: has(params, "brake_to_goal") && params.on("brake_to_goal"),
            braking: Vec::new(),
            approach_bias: if has(params, "approach_bias") {
                params.real("approach_bias")
            } else {
                0.0
            },
            heading_rho: rho,
            // A disk sweeps a segment facing any way; another footprint is swept turned
            // to face the sample, a pose it may never need (a box in a corridor).
            sight_filter: has(params, "sight_filter")
                && params.on("sight_filter")
                && matches!(
                    problem.robot.footprint,
                    crate::robot::Footprint::Disk { .. }
                ),
            sample_gap,
            close,
            reach,
            motion: Vec::new(),
            centre_clearance: problem.robot.inscribed_radius(),
            max_iterations: params.whole("max_iterations"),
            max_nodes: params.whole("max_nodes"),
            goal_bias: params.real("goal_bias"),
            ranked: Vec::new(),
            closest: (problem.goal.excess(&start), 0),
            invalid_log: Vec::new(),
            started,
            deadline: started + Duration::from_secs_f64(params.real("time_limit")),
            cancel,
            stopped: None,
        }
    }

    /// Time since the run began.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// True once a budget has ended the run.
    pub fn stopped(&self) -> bool {
        self.stopped.is_some()
    }

    /// Polls the clock and the cancel hook: for set-up work outside the sample loop.
    pub fn within_budget(&mut self) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        if Instant::now() >= self.deadline {
            self.stopped = Some(Status::TimeLimit);
        } else if (self.cancel)() {
            self.stopped = Some(Status::Cancelled);
        }
        self.stopped.is_none()
    }

    /// Counts one sample against the budgets; false once any budget is spent.
    pub fn next_iteration(&mut self) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        if self.stats.iterations >= self.max_iterations {
            self.stopped = Some(Status::IterationLimit);
            return false;
        }
        if self.stats.nodes + 1 >= self.max_nodes {
            self.stopped = Some(Status::NodeLimit);
            return false;
        }
        // The clock and the cancel hook are polled every 64 samples: cheap enough
        // to be invisible, frequent enough to stop within microseconds.
        if self.stats.iterations.is_multiple_of(64) && !self.within_budget() {
            return false;
        }
        self.stats.iterations += 1;
        true
    }

    /// A uniform sample over the map (where the robot's centre fits, with
    /// `free_sampling`), or with probability `goal_bias` one in the goal disk.
    pub fn sample(&mut self) -> [f64; 2] {
        let goal = self.problem.goal;
        if self.goal_bias > 0.0 && self.rng.random::<f64>() < self.goal_bias {
            return sampling::in_disk(&mut self.rng, goal.centre, goal.radius);
        }
        let bounds = self.problem.world.bounds();
        let mut p = sampling::uniform(&mut self.rng, bounds);
        if self.free_sampling {
            // Bounded rejection: a map that is nearly all wall still gets samples.
            for _ in 0..64 {
                if self
                    .problem
                    .world
                    .point_clears(p[0], p[1], self.centre_clearance)
                {
                    break;
                }
                p = sampling::uniform(&mut self.rng, bounds);
            }
        }
        p
    }

    /// Adds `s` (reached from `parent` in one step) to the rooted tree `tree`.
    pub fn add_node(&mut self, tree: &mut KinoTree, s: State, parent: u32) -> u32 {
        self.stats.nodes += 1;
        let n = tree.push(s, parent, self.stats.iterations);
        let e = self.problem.goal.excess(&s);
        self.close.consider(e.0 + e.1 * self.reach, n);
        if e.0 < self.closest.0 .0 || (e.0 == self.closest.0 .0 && e.1 < self.closest.0 .1) {
            self.closest = (e, n);
        }
        n
    }

    /// Logs an invalid connection from `a` to `b`.
    pub fn invalid(&mut self, a: [f64; 2], b: [f64; 2]) {
        self.stats.invalid_connections += 1;
        if self.options.record_invalid {
            let it = self.stats.iterations as f64;
            self.invalid_log.push([it, a[0], a[1], b[0], b[1]]);
        }
    }

    /// A rooted tree from `root`, indexed by pose too with the pose metric.
    pub fn rooted_tree(&self, root: State) -> KinoTree {
        if self.weighs_heading() {
            KinoTree::with_pose_index(root, self.heading_rho)
        } else {
            KinoTree::new(root)
        }
    }

    /// A heading at which the footprint fits on the goal centre: the goal heading if there
    /// is one, else the first of 16 that fits (Problem::new proved one does); None when
    /// none fits (the goal heading is then tested by the goal region alone).
    pub fn goal_pose_heading(&mut self) -> Option<f64> {
        let centre = self.problem.goal.centre;
        if let Some((h, _)) = self.problem.goal.heading {
            return self.position_free(centre, h).then_some(h);
        }
        (0..16)
            .map(|k| crate::robot::wrap_angle(f64::from(k) * std::f64::consts::TAU / 16.0))
            .find(|&th| self.position_free(centre, th))
    }

    /// True when a sample extends its nearest node only in sight of it (`sight_filter`,
    /// for a disk robot under the position metric).
    pub fn filters_by_sight(&self) -> bool {
        self.sight_filter && !self.weighs_heading()
    }

    /// True (four times in five) when a sample `d` from its nearest node (by position)
    /// lies where the tree already is (`sample_gap`), so that it is dropped without an
    /// Extend. On a corridor maze most uniform samples land inside the covered corridor,
    /// within a pixel of some node, and their Extends only made the tree denser, which
    /// drew the next samples nearer still. One in five still extends: with none, a node
    /// pressed into a corner gets no new states near it (maze-short, seed 13, failed
    /// in 5 s). A random number is drawn only for a crowded sample.
    pub fn crowded(&mut self, d: f64) -> bool {
        d < self.sample_gap && self.rng.random::<f64>() >= CROWDED_KEEP
    }

    /// True when the node to extend is chosen by pose (`metric`).
    pub fn weighs_heading(&self) -> bool {
        self.heading_rho > 0.0
    }

    /// The node of `tree` to extend toward `target`, with its distance by position: the
    /// nearest by position (the paper), or for a tree with a pose index the nearest by
    /// pose to `target` with a heading drawn uniformly (a sample's heading is what pulls a
    /// box toward fitting a door).
    pub fn node_to_extend(&mut self, tree: &KinoTree, target: [f64; 2]) -> (u32, f64) {
        if tree.has_pose_index() {
            let theta = self
                .rng
                .random_range(-std::f64::consts::PI..std::f64::consts::PI);
            return tree.nearest_pose(target, theta);
        }
        tree.nearest(target)
    }

    /// Alg. 2: extends the rooted `tree` from the node nearest `target`; None without an
    /// Extend when, with `sight_filter`, that node does not see `target`, or when `target`
    /// is crowded (`sample_gap`).
    pub fn extend(&mut self, tree: &mut KinoTree, target: [f64; 2]) -> Option<u32> {
        let (near, d) = if self.filters_by_sight() {
            tree.nearest_if(target, |q| self.segment_free(q, target))?
        } else {
            self.node_to_extend(tree, target)
        };
        if self.crowded(d) {
            return None;
        }
        self.extend_from(tree, near, target)
    }

    /// Alg. 2 from node `near_id`: the cheapest control whose arc is free. The paper
    /// checks only the cheapest; `extend_checks` > 1 tries the next ones in cost order.
    pub fn extend_from(
        &mut self,
        tree: &mut KinoTree,
        near_id: u32,
        target: [f64; 2],
    ) -> Option<u32> {
        let near = tree.state(near_id);
        self.stats.extend_calls += 1;
        // The cheapest candidate first (the paper's Extend); the next ones in cost order
        // only when it collides and `extend_checks` allows.
        let first = cheapest(
            &self.model,
            &mut self.grid,
            &mut self.rng,
            &near,
            target,
            &self.weights,
        );
        self.stats.collision_checks += 1;
        let mut found = self.admissible(&near, &first).then_some(first);
        if found.is_none() && self.extend_checks > 1 {
            let mut ranked = std::mem::take(&mut self.ranked);
            crate::extend::ranked(
                &self.model,
                &mut self.grid,
                &mut self.rng,
                &near,
                target,
                &self.weights,
                &mut ranked,
            );
            // ranked[0] is `first` (same costs, same tie order).
            for (_, cand) in ranked.iter().skip(1).take(self.extend_checks - 1) {
                self.stats.collision_checks += 1;
                if self.admissible(&near, cand) {
                    found = Some(*cand);
                    break;
                }
            }
            self.ranked = ranked;
        }
        match found {
            Some(new) => Some(self.grow(tree, near_id, new, target)),
            None => {
                self.stats.rooted_invalid += 1;
                self.invalid(near.position(), first.position());
                let f = &mut tree.failures[near_id as usize];
                *f = f.saturating_add(1);
                if self.retire_after > 0 && *f >= self.retire_after {
                    tree.retire(near_id);
                }
                None
            }
        }
    }

    /// The step from `from` to `to` is free and (with `stoppable`) `to` can brake to rest.
    fn admissible(&mut self, from: &State, to: &State) -> bool {
        self.valid.arc_free(from, to, self.model.dt()) && self.can_stop(to)
    }

    /// True when `s` can brake to rest without collision (always with `stoppable` off);
    /// see `braking::can_stop`.
    pub fn can_stop(&mut self, s: &State) -> bool {
        !self.stoppable
            || can_stop(
                &self.model,
                &self.valid,
                s,
                &mut self.braking,
                &mut self.stats.collision_checks,
            )
    }

    /// With `brake_to_goal`: when braking `s` to rest passes through the goal region,
    /// the number of braking states up to the first in it (left in `self.braking`).
    fn braking_into_goal(&mut self, s: &State) -> Option<usize> {
        if !self.brake_to_goal {
            return None;
        }
        braking_into(
            &self.model,
            &self.valid,
            &self.problem.goal,
            s,
            &mut self.braking,
            &mut self.stats.collision_checks,
        )
    }

    /// True when the node budget leaves room for one more node (a root's included).
    pub fn has_node_room(&self) -> bool {
        self.node_room() > 0
    }

    /// Room left under the node budget.
    fn node_room(&self) -> usize {
        self.max_nodes.saturating_sub(self.stats.nodes + 1) as usize
    }

    /// `n` if it is in the goal, else the end of its braking chain when that reaches
    /// the goal (the chain joins `tree`).
    fn goal_from(&mut self, tree: &mut KinoTree, n: u32) -> Option<u32> {
        let s = tree.state(n);
        if self.in_goal(&s) {
            return Some(n);
        }
        let k = self.braking_into_goal(&s)?;
        if k > self.node_room() {
            return None;
        }
        let chain = std::mem::take(&mut self.braking);
        let mut at = n;
        for st in &chain[..k] {
            at = self.add_node(tree, *st, at);
        }
        self.braking = chain;
        Some(at)
    }

    /// Adds `first` under `parent`, then keeps stepping toward `target` with the
    /// cheapest control (up to `extend_steps` steps in all) while each step gets
    /// closer and stays admissible. Returns the goal node once one is reached, else the
    /// last node.
    fn grow(&mut self, tree: &mut KinoTree, parent: u32, first: State, target: [f64; 2]) -> u32 {
        let mut at = self.add_node(tree, first, parent);
        if let Some(g) = self.goal_from(tree, at) {
            return g;
        }
        let gap = |p: &State| (p.x - target[0]).hypot(p.y - target[1]);
        for _ in 1..self.extend_steps {
            let s = tree.state(at);
            let next = cheapest(
                &self.model,
                &mut self.grid,
                &mut self.rng,
                &s,
                target,
                &self.weights,
            );
            if gap(&next) >= gap(&s) || self.node_room() == 0 {
                break;
            }
            self.stats.collision_checks += 1;
            if !self.admissible(&s, &next) {
                break;
            }
            at = self.add_node(tree, next, at);
            if let Some(g) = self.goal_from(tree, at) {
                return g;
            }
        }
        at
    }

    /// True (with probability `approach_bias`) when this iteration should approach the
    /// goal from the states closest to it instead of sampling.
    /// Only once the tree has come within `APPROACH_STEPS` steps' reach of the goal disk:
    /// farther off, the closest states are the ones pressed against the wall between
    /// tree and goal (a bug trap's), and motions from them only thicken that trap.
    pub fn approach_turn(&mut self) -> bool {
        self.approach_bias > 0.0
            && self.closest.0 .0 <= APPROACH_STEPS * self.reach
            && self.rng.random::<f64>() < self.approach_bias
    }

    /// A Monte-Carlo motion (as `random_motion`) from one of the states of `tree`
    /// closest to the goal (position, then heading and speed in units of one step's
    /// reach); its valid prefix joins `tree`. Position samples never pull a tree toward
    /// a goal heading or a stop; this does, as KPIECE1's goal bias does. Returns the goal
    /// node once one is reached.
    pub fn approach_goal(&mut self, tree: &mut KinoTree) -> Option<u32> {
        let from = self.close.pick()?;
        let start = tree.state(from);
        let mut motion = std::mem::take(&mut self.motion);
        let steps = MOTION_STEPS as usize;
        self.random_motion(&mut RandomControls { count: 1 }, &start, steps, &mut motion);
        let mut at = from;
        let mut goal = None;
        for s in &motion {
            at = self.add_node(tree, *s, at);
            if self.in_goal(s) {
                goal = Some(at);
                break;
            }
        }
        // (`random_motion` has already appended a braking into the goal if there is one.)
        self.motion = motion;
        goal
    }

    /// The states closest to the goal (KPIECE1 expands from them).
    pub fn close_samples(&mut self) -> &mut CloseSamples {
        &mut self.close
    }

    /// True when the footprint fits at (x, y) facing `theta`.
    pub fn position_free(&mut self, p: [f64; 2], theta: f64) -> bool {
        self.stats.collision_checks += 1;
        self.valid
            .pose_free(&State::new(p[0], p[1], theta, 0.0, 0.0))
    }

    /// True when the footprint sweeps the straight segment a–b freely.
    pub fn segment_free(&mut self, a: [f64; 2], b: [f64; 2]) -> bool {
        self.stats.collision_checks += 1;
        self.valid.segment_free(a, b)
    }

    pub fn in_goal(&self, s: &State) -> bool {
        self.problem.goal.contains(s)
    }

    /// Seals the run: the branch to `goal_node`, else the approximate branch to the
    /// rooted tree's closest approach; the trees (if asked for) and the statistics.
    pub fn finish(
        mut self,
        tree: &KinoTree,
        goal_node: Option<u32>,
        trees: impl FnOnce() -> Vec<TreeDump>,
    ) -> Outcome {
        let dt = self.model.dt();
        let elapsed = self.elapsed();
        let (status, approximate, end) = match goal_node {
            Some(n) => (Status::Solved, false, n),
            None => (
                self.stopped.unwrap_or(Status::IterationLimit),
                true,
                self.closest.1,
            ),
        };
        let path = tree.branch(end);
        let controls: Vec<[f64; 3]> = path.iter().skip(1).map(|s| [s.v, s.omega, dt]).collect();
        let length: f64 = controls.iter().map(|c| c[0].abs() * c[2]).sum();
        self.stats.elapsed_s = elapsed;
        if approximate {
            self.stats.approximate_length = Some(length);
            self.stats.goal_distance = self.problem.goal.excess(&tree.state(end)).0;
        } else {
            self.stats.trajectory_length = Some(length);
            self.stats.solution_time_s.get_or_insert(elapsed);
        }
        self.stats.nodes += 1; // the root
        Outcome {
            status,
            approximate,
            path,
            controls,
            trees: if self.options.keep_trees {
                trees()
            } else {
                Vec::new()
            },
            invalid_log: std::mem::take(&mut self.invalid_log),
            stats: self.stats,
        }
    }
}

impl<P: Propagator, V: Validity> Search<'_, P, V> {
    /// OMPL's Monte-Carlo propagation of a second-order robot: `controls` draws the
    /// first step's (v, omega) from the window of `from`; the acceleration that step
    /// takes is then held for a uniform 1..=`max_steps` steps (v and omega clamped to
    /// their limits), so one motion can ramp the speed up or down as OMPL's bounded
    /// acceleration controls do. `out` gets the states of the valid prefix, ending early
    /// at the first state in the goal. True when every drawn step was valid.
    pub fn random_motion<C: crate::controls::ControlSampler>(
        &mut self,
        controls: &mut C,
        from: &State,
        max_steps: usize,
        out: &mut Vec<State>,
    ) -> bool {
        out.clear();
        self.stats.extend_calls += 1;
        let window = self.model.window(from);
        let mut first = (from.v, from.omega);
        controls.columns(&window, &mut self.rng, |omega, vs| {
            if let Some(&v) = vs.first() {
                first = (v, omega);
            }
        });
        let accel = (first.0 - from.v, first.1 - from.omega);
        let steps = self.rng.random_range(1..=max_steps.max(1));
        // The node budget holds to the node: a motion is cut to what is left of it.
        let room = self.node_room();
        let steps = steps.min(room);
        let mut at = *from;
        for _ in 0..steps {
            let w = self.model.window(&at);
            let v = (at.v + accel.0).clamp(w.v[0], w.v[1]);
            let omega = (at.omega + accel.1).clamp(w.omega[0], w.omega[1]);
            let next = self.model.propagate(&at, v, omega);
            self.stats.collision_checks += 1;
            if !self.admissible(&at, &next) {
                self.stats.rooted_invalid += 1;
                self.invalid(at.position(), next.position());
                return false;
            }
            out.push(next);
            if self.in_goal(&next) {
                return true;
            }
            at = next;
        }
        // With `brake_to_goal`, a motion whose braking reaches the goal ends there.
        if let Some(k) = out.last().copied().and_then(|s| self.braking_into_goal(&s)) {
            if out.len() + k <= room {
                out.extend_from_slice(&self.braking[..k]);
            }
        }
        true
    }
}

//! `Search`: what every planner loop shares. It owns the budgets, the seeded RNG, the
//! counters, the model, the validity check, the control-grid Extend (`extend.rs`) and the
//! Monte-Carlo motions and goal approach (`motion.rs`), each set up from the planner's
//! parameter groups.

mod bound;
mod extend;
mod motion;

use super::budget::Budget;
use super::groups::{Approach, Budgets, ExtendSettings, GoalBias, Metric, Stopping};
use super::Options;
use crate::close::CloseSamples;
use crate::controls::GridControls;
use crate::cost::Cost;
use crate::extend::CostWeights;
use crate::model::Propagator;
use crate::outcome::{Outcome, Stats, Status, TreeDump};
use crate::params::Params;
use crate::problem::Problem;
use crate::robot::{Footprint, Robot, State};
use crate::sampling;
use crate::tree::KinoTree;
use crate::validity::Validity;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The closest approach to the goal so far: (excess, node of the rooted tree).
type Closest = ((f64, f64), u32);

/// The Extend as a planner's `extend` group sets it up.
struct Extender {
    grid: GridControls,
    weights: CostWeights,
    retire_after: u16,
    steps: usize,
    /// `sight_filter`, for a disk robot under the position metric.
    sight_filter: bool,
    /// `sample_gap` in map units (0 = off, and under the pose metric).
    sample_gap: f64,
    /// Map units a radian of heading weighs in the nearest-node choice (0 = position only).
    heading_rho: f64,
}

/// Where uniform samples fall.
struct Sampler {
    goal_bias: f64,
    free_sampling: bool,
    /// The footprint's inscribed radius: a centre nearer a wall than this fits nowhere.
    centre_clearance: f64,
}

/// The state every planner loop shares.
pub struct Search<'a, P, V> {
    pub problem: &'a Problem<'a>,
    pub model: P,
    pub valid: V,
    pub params: &'a Params,
    pub rng: ChaCha8Rng,
    pub stats: Stats,
    pub options: Options,
    budget: Budget<'a>,
    extender: Extender,
    sampler: Sampler,
    stopping: Stopping,
    approach_bias: f64,
    /// The states closest to the goal (the goal approach and KPIECE1 expand from them).
    close: CloseSamples,
    /// One step's reach: heading and speed excesses are weighed in its units.
    reach: f64,
    closest: Closest,
    invalid_log: Vec<[f64; 5]>,
    /// Scratch states of braking manoeuvres and Monte-Carlo motions.
    braking: Vec<State>,
    motion: Vec<State>,
    /// The objective (`objective` group): what an anytime restart's bound bounds.
    cost: Cost,
    /// An anytime restart's cost bound (`bounded`).
    bound: Option<bound::CostBound>,
}

/// A radian of heading in map units for the nearest-node choice (0 = by position): one
/// turning radius at full speed, v_max / omega_max, the distance over which a radian of
/// heading is made up.
fn heading_rho(e: &ExtendSettings, robot: &Robot) -> f64 {
    let pose = match e.metric {
        Metric::Pose => true,
        Metric::Auto => !matches!(robot.footprint, Footprint::Disk { .. }),
        Metric::Position => false,
    };
    let limits = &robot.limits;
    let speed = limits.v_max.max(-limits.v_min);
    if pose && limits.omega_max > 0.0 && speed > 0.0 {
        speed / limits.omega_max
    } else {
        0.0
    }
}

impl Extender {
    fn new<P: Propagator>(e: &ExtendSettings, problem: &Problem, model: &P) -> Self {
        let rho = heading_rho(e, problem.robot);
        let reach = model.max_speed() * model.dt();
        Extender {
            grid: GridControls::new(e.n_v, e.n_omega, false),
            weights: CostWeights {
                w1: e.w1,
                w2: e.w2,
                inv_scale: 1.0 / problem.scale(),
            },
            retire_after: e.retire_after,
            steps: e.steps,
            // A disk sweeps a segment facing any way; another footprint is swept turned
            // to face the sample, a pose it may never need (a box in a corridor).
            sight_filter: e.sight_filter
                && rho == 0.0
                && matches!(problem.robot.footprint, Footprint::Disk { .. }),
            // Under the pose metric the nearest node's distance is not a position's.
            sample_gap: if rho == 0.0 {
                e.sample_gap * reach * model.agility()
            } else {
                0.0
            },
            heading_rho: rho,
        }
    }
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
        let budget = Budget::new(params.group::<Budgets>(), options.started, cancel);
        let extend = params.group::<ExtendSettings>();
        let start = problem.start;
        let reach = model.max_speed() * model.dt();
        let mut stopping = params.group::<Stopping>();
        // A robot that can never stand still (v_min > 0) has no braking to test.
        stopping.stoppable &= model.may_stand_still(&State {
            v: 0.0,
            omega: 0.0,
            ..start
        });
        // Braking into the goal is for goals that ask to arrive slowly; elsewhere a node
        // at speed reaches the goal by sampling, and the braking checks near it only cost.
        stopping.brake_to_goal &= problem.goal.speed.is_some();
        let mut close = CloseSamples::default();
        let e = problem.goal.excess(&start);
        close.consider(e.0 + e.1 * reach, 0);
        Search {
            problem,
            extender: Extender::new(&extend, problem, &model),
            sampler: Sampler {
                goal_bias: params.group::<GoalBias>().0,
                free_sampling: extend.free_sampling,
                centre_clearance: problem.robot.inscribed_radius(),
            },
            model,
            valid,
            params,
            rng: ChaCha8Rng::seed_from_u64(options.seed),
            stats: Stats::default(),
            options,
            budget,
            stopping,
            approach_bias: params.group::<Approach>().0,
            close,
            reach,
            closest: (e, 0),
            invalid_log: Vec::new(),
            braking: Vec::new(),
            motion: Vec::new(),
            cost: params.group::<Cost>(),
            bound: None,
        }
    }

    /// Time since the run began.
    pub fn elapsed(&self) -> f64 {
        self.budget.elapsed()
    }

    /// True once a budget has ended the run.
    pub fn stopped(&self) -> bool {
        self.budget.stopped().is_some()
    }

    /// Polls the clock and the cancel hook: for set-up work outside the sample loop.
    pub fn within_budget(&mut self) -> bool {
        self.budget.within()
    }

    /// Counts one step of work inside an iteration (a step of an Extend or of a motion),
    /// so that the clock is read however many steps a parameter allows; false once a
    /// budget has ended the run.
    pub fn step_within_budget(&mut self) -> bool {
        self.budget.tick()
    }

    /// Counts one sample against the budgets; false once any budget is spent.
    pub fn next_iteration(&mut self) -> bool {
        self.budget.next_iteration(&mut self.stats)
    }

    /// True when the node budget leaves room for one more node (a root's included).
    pub fn has_node_room(&self) -> bool {
        self.node_room() > 0
    }

    /// Room left under the node budget.
    fn node_room(&self) -> usize {
        self.budget.node_room(self.stats.nodes)
    }

    /// A uniform sample over the map (where the robot's centre fits, with
    /// `free_sampling`), or with probability `goal_bias` one in the goal disk.
    pub fn sample(&mut self) -> [f64; 2] {
        let goal = self.problem.goal;
        let s = &self.sampler;
        if s.goal_bias > 0.0 && self.rng.random::<f64>() < s.goal_bias {
            return sampling::in_disk(&mut self.rng, goal.centre, goal.radius);
        }
        let world = self.problem.world;
        if self.bound.is_some() {
            let (free, clearance) = (s.free_sampling, s.centre_clearance);
            return self.informed_sample(|p| !free || world.point_clears(p[0], p[1], clearance));
        }
        let bounds = world.bounds();
        let mut p = sampling::uniform(&mut self.rng, bounds);
        if s.free_sampling {
            // Bounded rejection: a map that is nearly all wall still gets samples.
            for _ in 0..64 {
                if world.point_clears(p[0], p[1], s.centre_clearance) {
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
        self.note_cost_to_come(tree, parent, n);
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
            KinoTree::with_pose_index(root, self.extender.heading_rho)
        } else {
            KinoTree::new(root)
        }
    }

    /// Where a goal tree grows from and a run for the goal aims: a pose in the goal
    /// region at which the footprint fits (the centre when it fits there).
    pub fn goal_pose(&self) -> ([f64; 2], f64) {
        let [x, y, theta] = self.problem.goal_pose;
        ([x, y], theta)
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
                self.budget.stopped().unwrap_or(Status::IterationLimit),
                true,
                self.closest.1,
            ),
        };
        let path = tree.branch(end);
        let controls = super::controls_of(&self.model, &path);
        let m = crate::cost::measure(&path, dt);
        self.stats.elapsed_s = elapsed;
        if approximate {
            self.stats.approximate_length = Some(m.length);
            self.stats.goal_distance = self.problem.goal.excess(&tree.state(end)).0;
        } else {
            self.stats.record_solution(&m);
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

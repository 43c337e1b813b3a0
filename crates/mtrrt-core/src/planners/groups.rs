//! The parameter groups planners share, each declared once and read into a typed struct
//! once, before the search. A planner lists the groups it reads in its `INFO`; one that
//! leaves a group out runs with the group's `absent()` values and cannot set its parameters.

use crate::cost::{Cost, Objective};
use crate::params::{Fixed, Group, GroupSpec, ParamSpec, Params};

/// Budgets every run honours: samples, wall time and nodes.
pub static BUDGETS: GroupSpec = GroupSpec {
    name: "budgets",
    specs: &[
        ParamSpec::whole(
            "max_iterations",
            "budget of samples drawn (uniform and heuristic)",
            200_000,
            1,
            1 << 40,
        ),
        ParamSpec::positive(
            "time_limit",
            "budget of wall time in seconds, set-up included",
            10.0,
            1e7,
        ),
        ParamSpec::whole(
            "max_nodes",
            "budget of nodes over all trees, the roots included (memory while searching: ~120 bytes a node, ~160 for SST and KPIECE1; ~60 more when the trees are copied out)",
            5_000_000,
            2,
            1 << 32,
        ),
    ],
};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budgets {
    pub max_iterations: u64,
    pub time_limit: f64,
    pub max_nodes: u64,
}

impl Group for Budgets {
    const NAME: &'static str = "budgets";
    fn read(p: &Params) -> Self {
        Budgets {
            max_iterations: p.whole("max_iterations"),
            time_limit: p.real("time_limit"),
            max_nodes: p.whole("max_nodes"),
        }
    }
    fn absent() -> Self {
        Budgets {
            max_iterations: 200_000,
            time_limit: 10.0,
            max_nodes: 5_000_000,
        }
    }
}

/// Goal-biased sampling: a share of the samples drawn inside the goal disk.
pub static GOAL_BIAS: GroupSpec = GroupSpec {
    name: "goal_bias",
    specs: &[ParamSpec::real(
        "goal_bias",
        "probability of sampling inside the goal disk",
        0.0,
        0.0,
        1.0,
    )],
};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalBias(pub f64);

impl Group for GoalBias {
    const NAME: &'static str = "goal_bias";
    fn read(p: &Params) -> Self {
        GoalBias(p.real("goal_bias"))
    }
    fn absent() -> Self {
        GoalBias(0.0)
    }
}

/// How the node to extend is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// By position (the paper).
    Position,
    /// By position and heading, the sample given a random heading.
    Pose,
    /// By pose for footprints other than a disk, whose heading decides where they fit.
    Auto,
}

const OFF: Fixed = Fixed::Text("off");

/// The control-grid Extend (Alg. 2–3) and the search-efficiency choices around it.
pub static EXTEND: GroupSpec = GroupSpec {
    name: "extend",
    specs: &[
        // Bounded so that one Extend step (n_v n_omega candidates, ~0.1 us each) stays
        // near 1 ms: the budget's clock is read between steps, not inside one.
        ParamSpec::whole("n_v", "delta_nv: linear-velocity candidates of the control grid", 5, 1, 100),
        ParamSpec::whole("n_omega", "delta_nomega: angular-velocity candidates of the control grid", 5, 1, 100),
        ParamSpec::real("w1", "weight of the normalised distance in the Extend cost", 1.0, 0.0, 1e12),
        ParamSpec::real("w2", "weight of the bearing error in the Extend cost", 0.3, 0.0, 1e12),
        ParamSpec::switch(
            "free_sampling",
            "on: uniform samples only where the robot's centre fits; off: anywhere in the map",
            true,
        )
        .paper(OFF),
        ParamSpec::whole(
            "retire_after",
            "failed Extends after which a node leaves the nearest-neighbour index (0 = never)",
            4,
            0,
            65535,
        )
        .paper(Fixed::Whole(0)),
        ParamSpec::whole(
            "extend_steps",
            "steps an Extend may take toward its sample, re-choosing the cheapest control each step",
            10,
            1,
            100_000,
        )
        .paper(Fixed::Whole(1)),
        ParamSpec::switch(
            "sight_filter",
            "on: a sample its nearest node does not see (the robot cannot sweep the straight segment between them) is dropped without an Extend (disk robots under the position metric only)",
            true,
        )
        .paper(OFF),
        ParamSpec::real(
            "sample_gap",
            "a sample nearer its nearest node than this many steps (of v_max dt, scaled by the robot's agility: the least share of its speed and turn-rate ranges one step can change) is dropped 4 times in 5 without an Extend (position metric only; 0 = never)",
            0.25,
            0.0,
            100.0,
        )
        .paper(Fixed::Real(0.0)),
        ParamSpec::choice(
            "metric",
            "the node to extend: the nearest by position, or by pose to the sample given a random heading; auto: by pose for footprints other than a disk",
            "auto",
            &["auto", "position", "pose"],
        )
        .paper(Fixed::Text("position")),
    ],
};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtendSettings {
    pub n_v: usize,
    pub n_omega: usize,
    pub w1: f64,
    pub w2: f64,
    pub retire_after: u16,
    pub steps: usize,
    pub free_sampling: bool,
    pub sight_filter: bool,
    /// In steps of v_max dt, before the agility scaling.
    pub sample_gap: f64,
    pub metric: Metric,
}

impl Group for ExtendSettings {
    const NAME: &'static str = "extend";
    fn read(p: &Params) -> Self {
        ExtendSettings {
            n_v: p.count("n_v"),
            n_omega: p.count("n_omega"),
            w1: p.real("w1"),
            w2: p.real("w2"),
            retire_after: p.whole("retire_after").min(u64::from(u16::MAX)) as u16,
            steps: p.count("extend_steps"),
            free_sampling: p.on("free_sampling"),
            sight_filter: p.on("sight_filter"),
            sample_gap: p.real("sample_gap"),
            metric: match p.text("metric") {
                "pose" => Metric::Pose,
                "auto" => Metric::Auto,
                _ => Metric::Position,
            },
        }
    }
    /// The paper's Extend, sampling where the robot's centre fits (SST's and KPIECE1's
    /// uniform samples).
    fn absent() -> Self {
        ExtendSettings {
            n_v: 5,
            n_omega: 5,
            w1: 1.0,
            w2: 0.3,
            retire_after: 0,
            steps: 1,
            free_sampling: true,
            sight_filter: false,
            sample_gap: 0.0,
            metric: Metric::Position,
        }
    }
}

/// The goal approach: a share of the iterations expands one of the states closest to the
/// goal (OMPL's CloseSamples) once one is near it.
pub static APPROACH: GroupSpec = GroupSpec {
    name: "approach",
    specs: &[ParamSpec::real(
        "approach_bias",
        "probability that an iteration makes a random motion from one of the 30 states closest to the goal, once one is within 20 steps of it",
        0.05,
        0.0,
        1.0,
    )
    .paper(Fixed::Real(0.0))],
};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach(pub f64);

impl Group for Approach {
    const NAME: &'static str = "approach";
    fn read(p: &Params) -> Self {
        Approach(p.real("approach_bias"))
    }
    fn absent() -> Self {
        Approach(0.0)
    }
}

/// Braking to rest (see `braking`).
pub static STOPPING: GroupSpec = GroupSpec {
    name: "stopping",
    specs: &[
        ParamSpec::switch(
            "stoppable",
            "on: a state joins a tree only if it can brake to rest without collision; off: any free state",
            true,
        )
        .paper(OFF),
        ParamSpec::switch(
            "brake_to_goal",
            "on: when the goal asks to arrive slowly (a speed tolerance), a new node near it whose braking to rest passes through it ends the search with that braking",
            true,
        )
        .paper(OFF),
    ],
};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stopping {
    pub stoppable: bool,
    pub brake_to_goal: bool,
}

impl Group for Stopping {
    const NAME: &'static str = "stopping";
    fn read(p: &Params) -> Self {
        Stopping {
            stoppable: p.on("stoppable"),
            brake_to_goal: p.on("brake_to_goal"),
        }
    }
    fn absent() -> Self {
        Stopping {
            stoppable: false,
            brake_to_goal: false,
        }
    }
}

/// The heuristic guidance MT-RRT and B2U-RRT share: lambda and the GMM's spread.
pub static GUIDANCE: GroupSpec = GroupSpec {
    name: "guidance",
    specs: &[
        ParamSpec::length(
            "connect_radius",
            "lambda: distance at which a sample joins a tree and trees meet (0 = 3 v_max dt)",
        ),
        ParamSpec::length(
            "gmm_sigma_x",
            "sigma_x of every GMM component in map units (0 = v_max dt / 2)",
        ),
        ParamSpec::length(
            "gmm_sigma_y",
            "sigma_y of every GMM component in map units (0 = v_max dt / 2)",
        ),
    ],
};

/// Lambda and sigma in map units, 0 meaning the robot-derived default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guidance {
    connect_radius: f64,
    sigma: [f64; 2],
}

impl Guidance {
    /// Lambda: as set, else three steps' reach.
    pub fn lambda(&self, reach: f64) -> f64 {
        if self.connect_radius > 0.0 {
            self.connect_radius
        } else {
            3.0 * reach
        }
    }

    /// (sigma_x, sigma_y): as set, each else half a step's reach.
    pub fn sigma(&self, reach: f64) -> [f64; 2] {
        self.sigma.map(|s| if s > 0.0 { s } else { 0.5 * reach })
    }
}

impl Group for Guidance {
    const NAME: &'static str = "guidance";
    fn read(p: &Params) -> Self {
        Guidance {
            connect_radius: p.real("connect_radius"),
            sigma: [p.real("gmm_sigma_x"), p.real("gmm_sigma_y")],
        }
    }
    fn absent() -> Self {
        Guidance {
            connect_radius: 0.0,
            sigma: [0.0, 0.0],
        }
    }
}

/// The Monte-Carlo motion of SST and KPIECE1: a random control held for a random count of
/// steps (OMPL's).
pub static MOTION: GroupSpec = GroupSpec {
    name: "motion",
    specs: &[ParamSpec::whole(
        "max_steps",
        "a random control is held for 1..max_steps steps",
        MOTION_STEPS as u64,
        1,
        100_000,
    )],
};

/// OMPL's default length of a Monte-Carlo motion, in steps.
pub const MOTION_STEPS: usize = 10;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub max_steps: usize,
}

impl Group for Motion {
    const NAME: &'static str = "motion";
    fn read(p: &Params) -> Self {
        Motion {
            max_steps: p.count("max_steps"),
        }
    }
    fn absent() -> Self {
        Motion {
            max_steps: MOTION_STEPS,
        }
    }
}

/// The cost a planner improves (see `cost`).
pub static OBJECTIVE: GroupSpec = GroupSpec {
    name: "objective",
    specs: &[
        ParamSpec::choice(
            "objective",
            "the cost improved: duration (time to drive the path) or length (its arc length, the paper's metric)",
            "duration",
            &["duration", "length"],
        )
        .paper(Fixed::Text("length")),
        ParamSpec::real(
            "effort_weight",
            "weight of the control effort (integral of a^2 + alpha^2 over the path) added to the objective",
            0.0,
            0.0,
            1e12,
        ),
    ],
};

impl Group for Cost {
    const NAME: &'static str = "objective";
    fn read(p: &Params) -> Self {
        Cost {
            objective: match p.text("objective") {
                "length" => Objective::Length,
                _ => Objective::Duration,
            },
            effort_weight: p.real("effort_weight"),
        }
    }
    fn absent() -> Self {
        Cost::default()
    }
}

/// Anytime improvement for the planners that stop at their first solution (`anytime`).
pub static ANYTIME: GroupSpec = GroupSpec {
    name: "anytime",
    specs: &[ParamSpec::switch(
        "anytime",
        "on: after the first solution, spend the rest of time_limit lowering the objective (restarts bounded by the best cost, with informed sampling and pruning, and smoothing between them); off: stop at the first solution",
        false,
    )],
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Anytime(pub bool);

impl Group for Anytime {
    const NAME: &'static str = "anytime";
    fn read(p: &Params) -> Self {
        Anytime(p.on("anytime"))
    }
    fn absent() -> Self {
        Anytime(false)
    }
}

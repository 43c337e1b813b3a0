//! Planner parameters: names, defaults, documentation and range checks in one table.

use crate::error::{invalid, Error, Result};

/// How MT-RRT picks the kappa GMM components from a heuristic tree it meets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GmmSelection {
    /// kappa nodes drawn uniformly without replacement.
    Random,
    /// the kappa nodes farthest from the contact: the part of the tree that leads on.
    Farthest,
}

/// A parameter value as it arrives from Python, the CLI or a problem file.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Number(f64),
    /// A count or budget, as `values` reports it (`set` takes it like a number).
    Whole(u64),
    Text(String),
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::Number(x) => write!(f, "{x}"),
            ParamValue::Whole(n) => write!(f, "{n}"),
            ParamValue::Text(s) => write!(f, "{s:?}"),
        }
    }
}

/// Every tunable of every planner. Defaults are documented in `PARAMS`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerParams {
    pub max_iterations: u64,
    pub time_limit: f64,
    pub goal_bias: f64,
    pub n_v: usize,
    pub n_omega: usize,
    pub w1: f64,
    pub w2: f64,
    pub connect_radius: f64,
    pub gmm_nodes: usize,
    pub gmm_sigma_x: f64,
    pub gmm_sigma_y: f64,
    pub gmm_selection: GmmSelection,
    pub initial_trees: usize,
    pub guided_extensions: usize,
    pub goal_tree_step: f64,
    pub heuristic_probability: f64,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            max_iterations: 200_000,
            time_limit: 10.0,
            goal_bias: 0.0,
            n_v: 5,
            n_omega: 5,
            w1: 1.0,
            w2: 0.3,
            connect_radius: 30.0,
            gmm_nodes: 20,
            gmm_sigma_x: 5.0,
            gmm_sigma_y: 5.0,
            gmm_selection: GmmSelection::Random,
            initial_trees: 20,
            guided_extensions: 100,
            goal_tree_step: 0.0,
            heuristic_probability: 0.3,
        }
    }
}

/// (name, planners that read it, meaning) for every parameter, in a stable order.
pub const PARAMS: &[(&str, &str, &str)] = &[
    (
        "max_iterations",
        "all",
        "budget of samples drawn (uniform and heuristic); default 200000",
    ),
    (
        "time_limit",
        "all",
        "budget of wall time in seconds; default 10",
    ),
    (
        "goal_bias",
        "all",
        "probability of sampling inside the goal disk; default 0 (as in the paper)",
    ),
    (
        "n_v",
        "all",
        "delta_nv: linear-velocity candidates of the control grid; default 5",
    ),
    (
        "n_omega",
        "all",
        "delta_nomega: angular-velocity candidates of the control grid; default 5",
    ),
    (
        "w1",
        "all",
        "weight of the normalised distance in the Extend cost; default 1",
    ),
    (
        "w2",
        "all",
        "weight of the bearing error in the Extend cost; default 0.3",
    ),
    (
        "connect_radius",
        "mt-rrt, b2u-rrt",
        "lambda: distance at which a sample joins a tree and trees meet; default 30",
    ),
    (
        "gmm_nodes",
        "mt-rrt",
        "kappa: heuristic-tree nodes that become GMM components (0 = all); default 20",
    ),
    (
        "gmm_sigma_x",
        "mt-rrt, b2u-rrt",
        "sigma_x of every GMM component; default 5",
    ),
    (
        "gmm_sigma_y",
        "mt-rrt, b2u-rrt",
        "sigma_y of every GMM component; default 5",
    ),
    (
        "gmm_selection",
        "mt-rrt",
        "which kappa nodes: \"random\" or \"farthest\" from the contact; default random",
    ),
    (
        "initial_trees",
        "mt-rrt",
        "heuristic trees planted at random free states before the search; default 20",
    ),
    (
        "guided_extensions",
        "mt-rrt",
        "GMM-guided Extend calls a contact with a heuristic tree buys; default 100",
    ),
    (
        "goal_tree_step",
        "b2u-rrt",
        "step of the geometric goal tree (0 = v_max * dt); default 0",
    ),
    (
        "heuristic_probability",
        "b2u-rrt",
        "share of heuristic samples once the trees have met; default 0.3",
    ),
];

fn number(field: &str, v: &ParamValue) -> Result<f64> {
    match v {
        ParamValue::Number(x) if x.is_finite() => Ok(*x),
        ParamValue::Whole(n) => Ok(*n as f64),
        _ => Err(invalid(field, v, "must be a finite number")),
    }
}

fn whole(field: &str, v: &ParamValue, lo: u64, hi: u64) -> Result<u64> {
    let x = number(field, v)?;
    if x.fract() == 0.0 && x >= lo as f64 && x <= hi as f64 {
        Ok(x as u64)
    } else {
        Err(invalid(
            field,
            v,
            &format!("must be a whole number in [{lo}, {hi}]"),
        ))
    }
}

fn real(field: &str, v: &ParamValue, lo: f64, hi: f64, open_low: bool) -> Result<f64> {
    let x = number(field, v)?;
    let low_ok = if open_low { x > lo } else { x >= lo };
    if low_ok && x <= hi {
        Ok(x)
    } else {
        let lb = if open_low { "(" } else { "[" };
        Err(invalid(
            field,
            v,
            &format!("must be a number in {lb}{lo}, {hi}]"),
        ))
    }
}

impl PlannerParams {
    /// Sets one parameter by name, checking its range.
    pub fn set(&mut self, name: &str, value: &ParamValue) -> Result<()> {
        const BIG: f64 = 1e12;
        match name {
            "max_iterations" => self.max_iterations = whole(name, value, 1, 1 << 40)?,
            "time_limit" => self.time_limit = real(name, value, 0.0, 1e7, true)?,
            "goal_bias" => self.goal_bias = real(name, value, 0.0, 1.0, false)?,
            "n_v" => self.n_v = whole(name, value, 1, 1000)? as usize,
            "n_omega" => self.n_omega = whole(name, value, 1, 1000)? as usize,
            "w1" => self.w1 = real(name, value, 0.0, BIG, false)?,
            "w2" => self.w2 = real(name, value, 0.0, BIG, false)?,
            "connect_radius" => self.connect_radius = real(name, value, 0.0, BIG, true)?,
            "gmm_nodes" => self.gmm_nodes = whole(name, value, 0, 1 << 32)? as usize,
            "gmm_sigma_x" => self.gmm_sigma_x = real(name, value, 0.0, BIG, true)?,
            "gmm_sigma_y" => self.gmm_sigma_y = real(name, value, 0.0, BIG, true)?,
            "gmm_selection" => {
                self.gmm_selection = match value {
                    ParamValue::Text(s) if s == "random" => GmmSelection::Random,
                    ParamValue::Text(s) if s == "farthest" => GmmSelection::Farthest,
                    _ => return Err(invalid(name, value, "must be \"random\" or \"farthest\"")),
                }
            }
            "initial_trees" => self.initial_trees = whole(name, value, 0, 1 << 20)? as usize,
            "guided_extensions" => {
                self.guided_extensions = whole(name, value, 1, 1 << 32)? as usize
            }
            "goal_tree_step" => self.goal_tree_step = real(name, value, 0.0, BIG, false)?,
            "heuristic_probability" => {
                self.heuristic_probability = real(name, value, 0.0, 1.0, false)?
            }
            _ => {
                let names: Vec<&str> = PARAMS.iter().map(|p| p.0).collect();
                return Err(Error::InvalidParameter {
                    field: name.to_string(),
                    value: value.to_string(),
                    expected: format!("is not a planner parameter (known: {})", names.join(", ")),
                });
            }
        }
        Ok(())
    }

    /// Every parameter's current value, by name, in `PARAMS` order.
    pub fn values(&self) -> Vec<(&'static str, ParamValue)> {
        use ParamValue::{Number as N, Text as T, Whole as W};
        let selection = match self.gmm_selection {
            GmmSelection::Random => "random",
            GmmSelection::Farthest => "farthest",
        };
        vec![
            ("max_iterations", W(self.max_iterations)),
            ("time_limit", N(self.time_limit)),
            ("goal_bias", N(self.goal_bias)),
            ("n_v", W(self.n_v as u64)),
            ("n_omega", W(self.n_omega as u64)),
            ("w1", N(self.w1)),
            ("w2", N(self.w2)),
            ("connect_radius", N(self.connect_radius)),
            ("gmm_nodes", W(self.gmm_nodes as u64)),
            ("gmm_sigma_x", N(self.gmm_sigma_x)),
            ("gmm_sigma_y", N(self.gmm_sigma_y)),
            ("gmm_selection", T(selection.to_string())),
            ("initial_trees", W(self.initial_trees as u64)),
            ("guided_extensions", W(self.guided_extensions as u64)),
            ("goal_tree_step", N(self.goal_tree_step)),
            ("heuristic_probability", N(self.heuristic_probability)),
        ]
    }

    /// Defaults with the given overrides applied in order.
    pub fn from_pairs<'a>(pairs: impl IntoIterator<Item = (&'a str, ParamValue)>) -> Result<Self> {
        let mut p = PlannerParams::default();
        for (k, v) in pairs {
            p.set(k, &v)?;
        }
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_documented_parameter_is_settable() {
        let mut p = PlannerParams::default();
        for (name, _, _) in PARAMS {
            let v = if *name == "gmm_selection" {
                ParamValue::Text("farthest".into())
            } else {
                ParamValue::Number(1.0)
            };
            p.set(name, &v).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    #[test]
    fn values_cover_every_parameter_and_round_trip() {
        let names: Vec<&str> = PARAMS.iter().map(|p| p.0).collect();
        let p = PlannerParams {
            connect_radius: 7.5,
            gmm_selection: GmmSelection::Farthest,
            ..Default::default()
        };
        let values = p.values();
        assert_eq!(values.iter().map(|v| v.0).collect::<Vec<_>>(), names);
        assert_eq!(PlannerParams::from_pairs(values).unwrap(), p);
    }

    #[test]
    fn errors_name_field_and_value() {
        let mut p = PlannerParams::default();
        let e = p
            .set("n_v", &ParamValue::Number(2.5))
            .unwrap_err()
            .to_string();
        assert!(e.contains("n_v") && e.contains("2.5"), "{e}");
        let e = p
            .set("goal_bias", &ParamValue::Number(1.5))
            .unwrap_err()
            .to_string();
        assert!(e.contains("goal_bias") && e.contains("1.5"), "{e}");
        let e = p
            .set("time_limit", &ParamValue::Number(f64::INFINITY))
            .unwrap_err()
            .to_string();
        assert!(e.contains("time_limit") && e.contains("inf"), "{e}");
        let e = p
            .set("lamda", &ParamValue::Number(3.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("lamda") && e.contains("connect_radius"), "{e}");
        let e = p
            .set("gmm_selection", &ParamValue::Text("best".into()))
            .unwrap_err()
            .to_string();
        assert!(e.contains("gmm_selection") && e.contains("best"), "{e}");
    }
}

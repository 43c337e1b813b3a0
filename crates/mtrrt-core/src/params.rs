//! Planner parameters: each is declared once (name, doc, default, range) beside the
//! code that reads it; a planner's `Params` holds exactly the ones it reads.

use crate::error::{invalid, Error, Result};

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

/// What values a parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// A whole number in [lo, hi].
    Whole { lo: u64, hi: u64 },
    /// A finite number in [lo, hi], or (lo, hi] when `open_low`.
    Real { lo: f64, hi: f64, open_low: bool },
    /// One of the listed words.
    Choice(&'static [&'static str]),
}

/// A default, in a form a `const` table can hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefaultValue {
    Real(f64),
    Whole(u64),
    Text(&'static str),
}

/// One parameter's declaration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    pub name: &'static str,
    pub doc: &'static str,
    pub default: DefaultValue,
    pub range: Range,
}

const BIG: f64 = 1e12;

impl ParamSpec {
    pub const fn real(
        name: &'static str,
        doc: &'static str,
        default: f64,
        lo: f64,
        hi: f64,
    ) -> Self {
        ParamSpec {
            name,
            doc,
            default: DefaultValue::Real(default),
            range: Range::Real {
                lo,
                hi,
                open_low: false,
            },
        }
    }

    /// A number > lo (and ≤ a large bound).
    pub const fn positive(name: &'static str, doc: &'static str, default: f64) -> Self {
        ParamSpec {
            name,
            doc,
            default: DefaultValue::Real(default),
            range: Range::Real {
                lo: 0.0,
                hi: BIG,
                open_low: true,
            },
        }
    }

    pub const fn whole(
        name: &'static str,
        doc: &'static str,
        default: u64,
        lo: u64,
        hi: u64,
    ) -> Self {
        ParamSpec {
            name,
            doc,
            default: DefaultValue::Whole(default),
            range: Range::Whole { lo, hi },
        }
    }

    pub const fn choice(
        name: &'static str,
        doc: &'static str,
        default: &'static str,
        words: &'static [&'static str],
    ) -> Self {
        ParamSpec {
            name,
            doc,
            default: DefaultValue::Text(default),
            range: Range::Choice(words),
        }
    }

    /// The default as a value.
    pub fn default_value(&self) -> ParamValue {
        match self.default {
            DefaultValue::Real(x) => ParamValue::Number(x),
            DefaultValue::Whole(n) => ParamValue::Whole(n),
            DefaultValue::Text(t) => ParamValue::Text(t.to_string()),
        }
    }

    /// The range in words, for errors and `mtrrt params`.
    pub fn range_text(&self) -> String {
        match self.range {
            Range::Whole { lo, hi } => format!("a whole number in [{lo}, {hi}]"),
            Range::Real { lo, hi, open_low } => {
                let lb = if open_low { "(" } else { "[" };
                format!("a number in {lb}{lo}, {hi}]")
            }
            Range::Choice(words) => format!("one of {}", words.join(", ")),
        }
    }

    /// Checks `v` against the range; returns it in its canonical form.
    pub fn check(&self, v: &ParamValue) -> Result<ParamValue> {
        let bad = || invalid(self.name, v, &format!("must be {}", self.range_text()));
        let number = match v {
            ParamValue::Number(x) if x.is_finite() => Some(*x),
            ParamValue::Whole(n) => Some(*n as f64),
            _ => None,
        };
        match self.range {
            Range::Whole { lo, hi } => {
                let x = number.ok_or_else(bad)?;
                if x.fract() == 0.0 && x >= lo as f64 && x <= hi as f64 {
                    Ok(ParamValue::Whole(x as u64))
                } else {
                    Err(bad())
                }
            }
            Range::Real { lo, hi, open_low } => {
                let x = number.ok_or_else(bad)?;
                let low_ok = if open_low { x > lo } else { x >= lo };
                if low_ok && x <= hi {
                    Ok(ParamValue::Number(x))
                } else {
                    Err(bad())
                }
            }
            Range::Choice(words) => match v {
                ParamValue::Text(s) if words.contains(&s.as_str()) => Ok(v.clone()),
                _ => Err(bad()),
            },
        }
    }
}

/// The parameters one planner reads, with their values.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    planner: &'static str,
    values: Vec<(&'static ParamSpec, ParamValue)>,
}

impl Params {
    /// Defaults of every declared parameter (`specs` in order, names unique).
    pub fn defaults(
        planner: &'static str,
        specs: impl IntoIterator<Item = &'static ParamSpec>,
    ) -> Self {
        Params {
            planner,
            values: specs.into_iter().map(|s| (s, s.default_value())).collect(),
        }
    }

    pub fn planner(&self) -> &'static str {
        self.planner
    }

    /// Sets one parameter by name, checking that this planner reads it and its range.
    pub fn set(&mut self, name: &str, value: &ParamValue) -> Result<()> {
        let planner = self.planner;
        match self.values.iter_mut().find(|(s, _)| s.name == name) {
            Some((spec, slot)) => {
                *slot = spec.check(value)?;
                Ok(())
            }
            None => Err(Error::InvalidParameter {
                field: name.to_string(),
                value: value.to_string(),
                expected: format!(
                    "is not a parameter of planner {planner} (it reads: {})",
                    self.names().join(", ")
                ),
            }),
        }
    }

    pub fn names(&self) -> Vec<&'static str> {
        self.values.iter().map(|(s, _)| s.name).collect()
    }

    pub fn specs(&self) -> impl Iterator<Item = &'static ParamSpec> + '_ {
        self.values.iter().map(|(s, _)| *s)
    }

    fn get(&self, name: &str) -> &ParamValue {
        match self.values.iter().find(|(s, _)| s.name == name) {
            Some((_, v)) => v,
            // A planner reading a parameter it did not declare is a bug in the planner,
            // caught by the registry's tests, never by user input.
            None => panic!("planner {} reads undeclared parameter {name}", self.planner),
        }
    }

    pub fn real(&self, name: &str) -> f64 {
        match self.get(name) {
            ParamValue::Number(x) => *x,
            ParamValue::Whole(n) => *n as f64,
            ParamValue::Text(_) => panic!("parameter {name} is not a number"),
        }
    }

    pub fn whole(&self, name: &str) -> u64 {
        match self.get(name) {
            ParamValue::Whole(n) => *n,
            other => panic!("parameter {name} is not whole: {other}"),
        }
    }

    pub fn count(&self, name: &str) -> usize {
        usize::try_from(self.whole(name)).unwrap_or(usize::MAX)
    }

    pub fn text(&self, name: &str) -> &str {
        match self.get(name) {
            ParamValue::Text(t) => t,
            other => panic!("parameter {name} is not text: {other}"),
        }
    }

    /// True when a choice parameter is set to "on".
    pub fn on(&self, name: &str) -> bool {
        self.text(name) == "on"
    }

    /// Every parameter's current value, by name, in declaration order.
    pub fn values(&self) -> Vec<(&'static str, ParamValue)> {
        self.values
            .iter()
            .map(|(s, v)| (s.name, v.clone()))
            .collect()
    }
}

/// "on" or "off": a switch.
pub const SWITCH: &[&str] = &["on", "off"];

#[cfg(test)]
mod tests {
    use super::*;

    static SPECS: [ParamSpec; 3] = [
        ParamSpec::whole("n_v", "grid", 5, 1, 1000),
        ParamSpec::real("goal_bias", "bias", 0.0, 0.0, 1.0),
        ParamSpec::choice("mode", "mode", "on", SWITCH),
    ];

    #[test]
    fn errors_name_field_value_and_planner() {
        let mut p = Params::defaults("rrt", SPECS.iter());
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
            .set("goal_bias", &ParamValue::Number(f64::INFINITY))
            .unwrap_err()
            .to_string();
        assert!(e.contains("inf"), "{e}");
        let e = p
            .set("gmm_nodes", &ParamValue::Number(3.0))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("gmm_nodes") && e.contains("rrt") && e.contains("n_v"),
            "{e}"
        );
        let e = p
            .set("mode", &ParamValue::Text("maybe".into()))
            .unwrap_err()
            .to_string();
        assert!(e.contains("mode") && e.contains("maybe"), "{e}");
    }

    #[test]
    fn values_round_trip_and_whole_numbers_normalise() {
        let mut p = Params::defaults("rrt", SPECS.iter());
        p.set("n_v", &ParamValue::Number(7.0)).unwrap();
        assert_eq!(p.whole("n_v"), 7);
        let mut q = Params::defaults("rrt", SPECS.iter());
        for (k, v) in p.values() {
            q.set(k, &v).unwrap();
        }
        assert_eq!(p, q);
        assert!(p.on("mode"));
    }
}

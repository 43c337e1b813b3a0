//! Planner parameters as a table: each is declared once (name, doc, default, the paper's
//! value, range) beside the code that reads it, in a group or as a planner's own. A
//! planner's `Params` holds exactly the ones it declares, starting from a preset; typed
//! readers (`Group`) turn the table into plain structs once, before the search.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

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

/// A value in a form a `const` table can hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fixed {
    Real(f64),
    Whole(u64),
    Text(&'static str),
}

impl Fixed {
    pub fn value(self) -> ParamValue {
        match self {
            Fixed::Real(x) => ParamValue::Number(x),
            Fixed::Whole(n) => ParamValue::Whole(n),
            Fixed::Text(t) => ParamValue::Text(t.to_string()),
        }
    }
}

/// A named set of starting values for every parameter of a planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// The library's defaults.
    Default,
    /// The literal reading of the planner's reference (for RRT, B2U-RRT and MT-RRT, the
    /// MT-RRT paper; for SST and KPIECE1, their own papers as OMPL implements them).
    Paper,
}

impl Preset {
    pub const ALL: [Preset; 2] = [Preset::Default, Preset::Paper];

    pub fn name(self) -> &'static str {
        match self {
            Preset::Default => "default",
            Preset::Paper => "paper",
        }
    }

    /// The preset called `name`, or an error naming the field, the value and `planner`.
    pub fn parse(name: &str, planner: &str) -> Result<Preset> {
        Preset::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| Error::Parameter {
                planner: planner.to_string(),
                field: "preset".to_string(),
                value: crate::error::clipped(format!("{name:?}")),
                expected: "must be default or paper".to_string(),
            })
    }
}

/// One parameter's declaration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    pub name: &'static str,
    pub doc: &'static str,
    pub default: Fixed,
    /// Its value in the `paper` preset.
    pub paper: Fixed,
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
        let range = Range::Real {
            lo,
            hi,
            open_low: false,
        };
        ParamSpec::new(name, doc, Fixed::Real(default), range)
    }

    /// A number > 0 (and at most `hi`).
    pub const fn positive(name: &'static str, doc: &'static str, default: f64, hi: f64) -> Self {
        let range = Range::Real {
            lo: 0.0,
            hi,
            open_low: true,
        };
        ParamSpec::new(name, doc, Fixed::Real(default), range)
    }

    /// A length in map units, 0 meaning "derived from the robot" (the doc says how).
    pub const fn length(name: &'static str, doc: &'static str) -> Self {
        ParamSpec::real(name, doc, 0.0, 0.0, BIG)
    }

    pub const fn whole(
        name: &'static str,
        doc: &'static str,
        default: u64,
        lo: u64,
        hi: u64,
    ) -> Self {
        ParamSpec::new(name, doc, Fixed::Whole(default), Range::Whole { lo, hi })
    }

    pub const fn choice(
        name: &'static str,
        doc: &'static str,
        default: &'static str,
        words: &'static [&'static str],
    ) -> Self {
        ParamSpec::new(name, doc, Fixed::Text(default), Range::Choice(words))
    }

    /// An on/off switch.
    pub const fn switch(name: &'static str, doc: &'static str, on: bool) -> Self {
        ParamSpec::choice(name, doc, if on { "on" } else { "off" }, SWITCH)
    }

    const fn new(name: &'static str, doc: &'static str, default: Fixed, range: Range) -> Self {
        ParamSpec {
            name,
            doc,
            default,
            paper: default,
            range,
        }
    }

    /// The same declaration with another value in the `paper` preset.
    pub const fn paper(self, paper: Fixed) -> Self {
        ParamSpec { paper, ..self }
    }

    /// Its value in `preset`.
    pub fn preset_value(&self, preset: Preset) -> ParamValue {
        match preset {
            Preset::Default => self.default.value(),
            Preset::Paper => self.paper.value(),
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

    /// Checks `v` against the range; returns it in its canonical form, or what it must be.
    pub fn check(&self, v: &ParamValue) -> std::result::Result<ParamValue, String> {
        let bad = || format!("must be {}", self.range_text());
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

/// Parameters that several planners read together, under one name.
#[derive(Debug)]
pub struct GroupSpec {
    pub name: &'static str,
    pub specs: &'static [ParamSpec],
}

/// A planner's own default and paper value of a parameter of one of its groups.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Override {
    pub name: &'static str,
    pub default: Fixed,
    pub paper: Fixed,
}

/// A group's parameters as a typed struct, read once from a table.
pub trait Group: Sized {
    /// The `GroupSpec::name` it reads.
    const NAME: &'static str;
    /// Reads it from a table that declares the group.
    fn read(p: &Params) -> Self;
    /// What a planner that does not declare the group runs with.
    fn absent() -> Self;
}

/// The parameters one planner reads, with their values.
#[derive(Debug)]
pub struct Params {
    planner: &'static str,
    groups: Vec<&'static str>,
    values: Vec<(&'static ParamSpec, ParamValue)>,
    /// Which values a reader has asked for (bit k: `values[k]`), so the registry's tests
    /// can show that every declared parameter is read. Atomic, so one table can serve
    /// runs on several threads.
    read: AtomicU64,
}

impl Clone for Params {
    fn clone(&self) -> Self {
        Params {
            planner: self.planner,
            groups: self.groups.clone(),
            values: self.values.clone(),
            read: AtomicU64::new(self.read.load(Relaxed)),
        }
    }
}

impl PartialEq for Params {
    fn eq(&self, other: &Self) -> bool {
        (self.planner, &self.groups, &self.values) == (other.planner, &other.groups, &other.values)
    }
}

impl Params {
    /// Every parameter of `groups` and `own` at its `preset` value (names unique), then
    /// the planner's `overrides` of its groups' values.
    pub fn preset(
        planner: &'static str,
        groups: &[&'static GroupSpec],
        own: &'static [ParamSpec],
        overrides: &[Override],
        preset: Preset,
    ) -> Self {
        let specs = groups.iter().flat_map(|g| g.specs.iter()).chain(own);
        let mut p = Params {
            planner,
            groups: groups.iter().map(|g| g.name).collect(),
            values: specs.map(|s| (s, s.preset_value(preset))).collect(),
            read: AtomicU64::new(0),
        };
        assert!(
            p.values.len() <= 64,
            "{planner}: more parameters than the read mask holds"
        );
        for o in overrides {
            let slot = p.values.iter_mut().find(|(s, _)| s.name == o.name);
            let value = match preset {
                Preset::Default => o.default,
                Preset::Paper => o.paper,
            };
            slot.expect("an override names a declared parameter").1 = value.value();
        }
        p
    }

    pub fn planner(&self) -> &'static str {
        self.planner
    }

    /// Sets one parameter by name, checking that this planner reads it and its range.
    pub fn set(&mut self, name: &str, value: &ParamValue) -> Result<()> {
        let planner = self.planner;
        let known = self.names().join(", ");
        let error = |expected: String| Error::Parameter {
            planner: planner.to_string(),
            field: name.to_string(),
            value: crate::error::clipped(value.to_string()),
            expected,
        };
        match self.values.iter_mut().find(|(s, _)| s.name == name) {
            Some((spec, slot)) => {
                *slot = spec.check(value).map_err(error)?;
                Ok(())
            }
            None => Err(error(format!(
                "is not a parameter of planner {planner} (it reads: {known})"
            ))),
        }
    }

    pub fn names(&self) -> Vec<&'static str> {
        self.values.iter().map(|(s, _)| s.name).collect()
    }

    pub fn specs(&self) -> impl Iterator<Item = &'static ParamSpec> + '_ {
        self.values.iter().map(|(s, _)| *s)
    }

    /// Every parameter's current value, by name, in declaration order.
    pub fn values(&self) -> Vec<(&'static str, ParamValue)> {
        self.values
            .iter()
            .map(|(s, v)| (s.name, v.clone()))
            .collect()
    }

    /// The value of the parameter called `name`, if the planner reads one.
    pub fn value(&self, name: &str) -> Option<&ParamValue> {
        self.values
            .iter()
            .find(|(s, _)| s.name == name)
            .map(|(_, v)| v)
    }

    /// The parameters no reader has asked for yet.
    pub fn unread(&self) -> Vec<&'static str> {
        let read = self.read.load(Relaxed);
        let names = self.values.iter().enumerate();
        names
            .filter(|(k, _)| read & (1 << k) == 0)
            .map(|(_, (s, _))| s.name)
            .collect()
    }

    /// True when the planner declares the group called `name`.
    pub fn declares(&self, name: &str) -> bool {
        self.groups.contains(&name)
    }

    /// Group `G` as typed values, or `G::absent()` when the planner does not declare it.
    pub fn group<G: Group>(&self) -> G {
        if self.declares(G::NAME) {
            G::read(self)
        } else {
            G::absent()
        }
    }

    // The typed getters below are for readers that run once, before the search (a
    // group's `read`, a planner's settings). Each panics when the planner did not declare
    // the name or declared another kind: a bug in the planner, caught by the registry's
    // tests, never by user input.

    fn get(&self, name: &str) -> &ParamValue {
        match self.values.iter().position(|(s, _)| s.name == name) {
            Some(k) => {
                self.read.fetch_or(1 << k, Relaxed);
                &self.values[k].1
            }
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

    /// True when a switch is "on".
    pub fn on(&self, name: &str) -> bool {
        self.text(name) == "on"
    }
}

/// "on" or "off": a switch.
pub const SWITCH: &[&str] = &["on", "off"];

#[cfg(test)]
mod tests {
    use super::*;

    static SPECS: [ParamSpec; 3] = [
        ParamSpec::whole("n_v", "grid", 5, 1, 1000).paper(Fixed::Whole(3)),
        ParamSpec::real("goal_bias", "bias", 0.0, 0.0, 1.0),
        ParamSpec::switch("mode", "mode", true),
    ];
    static GROUP: GroupSpec = GroupSpec {
        name: "test",
        specs: &SPECS,
    };

    fn params(preset: Preset) -> Params {
        let half = Override {
            name: "goal_bias",
            default: Fixed::Real(0.5),
            paper: Fixed::Real(0.25),
        };
        Params::preset("rrt", &[&GROUP], &[], &[half], preset)
    }

    #[test]
    fn errors_name_field_value_and_planner() {
        let mut p = params(Preset::Default);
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
        let e = Preset::parse("fast", "rrt").unwrap_err();
        assert!(matches!(&e, Error::Parameter { planner, .. } if planner == "rrt"));
        let e = e.to_string();
        assert!(e.contains("preset") && e.contains("fast"), "{e}");
    }

    #[test]
    fn presets_and_overrides_set_the_starting_values() {
        let d = params(Preset::Default);
        assert_eq!((d.whole("n_v"), d.real("goal_bias")), (5, 0.5));
        let p = params(Preset::Paper);
        assert_eq!((p.whole("n_v"), p.real("goal_bias")), (3, 0.25));
        assert!(d.declares("test") && !d.declares("other"));
    }

    #[test]
    fn values_round_trip_and_whole_numbers_normalise() {
        let mut p = params(Preset::Default);
        p.set("n_v", &ParamValue::Number(7.0)).unwrap();
        assert_eq!(p.whole("n_v"), 7);
        let mut q = params(Preset::Default);
        for (k, v) in p.values() {
            q.set(k, &v).unwrap();
        }
        assert_eq!(p, q);
        assert!(p.on("mode"));
    }
}

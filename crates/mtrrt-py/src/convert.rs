//! Conversions between Python values and the core's: arrays, parameters, the goal and
//! a run's outcome.

use crate::errors::{guarded, problem_error, value_error};
use mtrrt_core::{GoalRegion, Outcome, ParamValue, Params, Preset, StatValue, State};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyBool, PyDict, PyString};
use std::collections::HashMap;
use std::sync::Mutex;

/// The rows of an (n, N) array, or none for `None`.
pub fn rows<const N: usize>(
    field: &str,
    a: Option<PyReadonlyArray2<f64>>,
) -> PyResult<Vec<[f64; N]>> {
    let Some(a) = a else { return Ok(Vec::new()) };
    let a = a.as_array();
    if a.ncols() != N && a.nrows() > 0 {
        return Err(PyValueError::new_err(format!(
            "{field} must have shape (n, {N}), got {:?}",
            a.shape()
        )));
    }
    Ok(a.rows()
        .into_iter()
        .map(|r| std::array::from_fn(|k| r[k]))
        .collect())
}

/// States as an (N, `columns`) array: x, y, theta, v, omega, then the steering angle
/// (6 columns) and the trailer's heading (7), as `Model::state_columns` gives.
pub fn states_array<'py>(
    py: Python<'py>,
    states: &[State],
    columns: usize,
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = states
        .iter()
        .flat_map(|s| {
            [s.x, s.y, s.theta, s.v, s.omega, s.steer, s.trailer]
                .into_iter()
                .take(columns)
        })
        .collect();
    Array2::from_shape_vec((states.len(), columns), flat)
        .expect("5 to 7 columns")
        .into_pyarray(py)
}

/// A state from a row of `columns` values (as `states_array` writes them).
pub fn state_of(r: &[f64], columns: usize) -> State {
    State {
        steer: if columns > 5 { r[5] } else { 0.0 },
        trailer: if columns > 6 { r[6] } else { 0.0 },
        ..State::new(r[0], r[1], r[2], r[3], r[4])
    }
}

/// Rows as an (n, N) array.
pub fn rows_array<'py, const N: usize>(
    py: Python<'py>,
    rows: &[[f64; N]],
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), N), flat)
        .expect("N columns")
        .into_pyarray(py)
}

fn param_value(name: &str, v: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    if v.is_instance_of::<PyBool>() {
        return Err(PyValueError::new_err(format!(
            "{name} must be a number, got {v}"
        )));
    }
    if let Ok(n) = v.extract::<u64>() {
        return Ok(ParamValue::Whole(n));
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(ParamValue::Number(x));
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(ParamValue::Text(s));
    }
    Err(PyValueError::new_err(format!(
        "{name} must be a number or a string, got {v}"
    )))
}

/// `planner`'s parameters: the `preset`, then `d`'s entries (in name order, so the first
/// error reported does not depend on dict order).
pub fn params_from(planner: &str, preset: &str, d: Option<&Bound<'_, PyDict>>) -> PyResult<Params> {
    let preset = Preset::parse(preset, planner).map_err(value_error)?;
    let mut pairs: Vec<(String, ParamValue)> = Vec::new();
    if let Some(d) = d {
        for (k, v) in d.iter() {
            let k: String = k.extract()?;
            let value = param_value(&k, &v)?;
            pairs.push((k, value));
        }
    }
    pairs.sort_by(|a, b| a.0.cmp(&b.0));
    mtrrt_core::params_for(
        planner,
        preset,
        pairs.iter().map(|(k, v)| (k.as_str(), v.clone())),
    )
    .map_err(value_error)
}

/// A parameter value as a Python int, float or str.
pub fn value_object<'py>(py: Python<'py>, v: &ParamValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        ParamValue::Number(x) => x.into_pyobject(py)?.into_any(),
        ParamValue::Whole(n) => n.into_pyobject(py)?.into_any(),
        ParamValue::Text(t) => t.into_pyobject(py)?.into_any(),
    })
}

/// A goal region, checked on construction by the core (`GoalRegion::new`): the one
/// check of a goal's fields, for Python's `mtrrt.Goal` as for planning.
#[pyclass(name = "Goal", module = "mtrrt._core", frozen)]
pub struct PyGoal {
    pub inner: GoalRegion,
}

#[pymethods]
impl PyGoal {
    #[new]
    #[pyo3(signature = (x, y, radius, heading=None, heading_tolerance=None, speed_tolerance=None, turn_rate_tolerance=None, trailer_heading=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        x: f64,
        y: f64,
        radius: f64,
        heading: Option<f64>,
        heading_tolerance: Option<f64>,
        speed_tolerance: Option<f64>,
        turn_rate_tolerance: Option<f64>,
        trailer_heading: Option<(f64, f64)>,
    ) -> PyResult<Self> {
        let goal = guarded("Goal", || {
            let goal = GoalRegion::new(
                [x, y],
                radius,
                heading,
                heading_tolerance,
                speed_tolerance,
                turn_rate_tolerance,
            )?;
            match trailer_heading {
                Some((h, tol)) => goal.with_trailer_heading(h, tol),
                None => Ok(goal),
            }
        })?;
        Ok(PyGoal {
            inner: goal.map_err(value_error)?,
        })
    }

    /// True when the state (x, y, theta, v, omega), towing a trailer at heading `trailer`,
    /// lies in the region.
    #[pyo3(signature = (x, y, theta, v, omega, trailer=0.0))]
    fn contains(&self, x: f64, y: f64, theta: f64, v: f64, omega: f64, trailer: f64) -> bool {
        self.inner.contains(&State {
            trailer,
            ..State::new(x, y, theta, v, omega)
        })
    }
}

/// A `Goal`'s region, or that of an (x, y) pair within `radius`.
pub fn goal_region(goal: &Bound<'_, PyAny>, radius: f64) -> PyResult<GoalRegion> {
    if let Ok(g) = goal.downcast::<PyGoal>() {
        return Ok(g.get().inner);
    }
    match goal.extract::<Vec<f64>>().as_deref() {
        Ok(&[x, y]) => GoalRegion::new([x, y], radius, None, None, None, None).map_err(value_error),
        _ => Err(problem_error(format!(
            "goal must be a Goal or (x, y) numbers, got {goal}"
        ))),
    }
}

/// One search tree: `nodes` (M, 5), `parents` (M,) with -1 for a root, `born` (M,)
/// the iteration each node was added at.
#[pyclass(name = "TreeData", module = "mtrrt._core", frozen, get_all)]
pub struct PyTree {
    kind: &'static str,
    nodes: Py<PyArray2<f64>>,
    parents: Py<PyArray1<i64>>,
    born: Py<PyArray1<u64>>,
}

/// What one planning run returns. `stats` maps each of `STATS_FIELDS` to an int, a float
/// or None; `extras` the planner's own counts by name (an int where the value is whole).
#[pyclass(name = "PlanOutcome", module = "mtrrt._core", frozen, get_all)]
pub struct PyOutcome {
    status: &'static str,
    solved: bool,
    approximate: bool,
    path: Py<PyArray2<f64>>,
    controls: Py<PyArray2<f64>>,
    trees: Vec<Py<PyTree>>,
    invalid_log: Py<PyArray2<f64>>,
    stats: Py<PyDict>,
    extras: Py<PyDict>,
    cost_history: Py<PyArray2<f64>>,
}

/// The Python string of a statistic's name, made once: making a dict key anew for every
/// outcome costs more than the rest of its entry.
fn key<'py>(py: Python<'py>, name: &'static str) -> Bound<'py, PyString> {
    static KEYS: GILOnceCell<Mutex<HashMap<&'static str, Py<PyString>>>> = GILOnceCell::new();
    let mut keys = KEYS
        .get_or_init(py, Default::default)
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    keys.entry(name)
        .or_insert_with(|| PyString::intern(py, name).unbind())
        .bind(py)
        .clone()
}

/// The outcome's scalar statistics by name.
fn stats_dict<'py>(py: Python<'py>, o: &Outcome) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, value) in o.stats.scalars() {
        match value {
            StatValue::Count(n) => d.set_item(key(py, name), n)?,
            StatValue::Real(x) => d.set_item(key(py, name), x)?,
            StatValue::Missing => d.set_item(key(py, name), py.None())?,
        }
    }
    Ok(d)
}

/// The planner's own counts by name: whole values as ints (they are counts), others as floats.
fn extras_dict<'py>(py: Python<'py>, o: &Outcome) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for &(name, value) in &o.stats.extras {
        if value.fract() == 0.0 && value.abs() < 9_007_199_254_740_992.0 {
            d.set_item(key(py, name), value as i64)?;
        } else {
            d.set_item(key(py, name), value)?;
        }
    }
    Ok(d)
}

/// The outcome as Python sees it, its states of `columns` values.
pub fn outcome_object(py: Python<'_>, o: Outcome, columns: usize) -> PyResult<PyOutcome> {
    let mut trees = Vec::with_capacity(o.trees.len());
    for t in &o.trees {
        let tree = PyTree {
            kind: t.kind.name(),
            nodes: states_array(py, &t.states, columns).unbind(),
            parents: PyArray1::from_slice(py, &t.parents).unbind(),
            born: PyArray1::from_slice(py, &t.born).unbind(),
        };
        trees.push(Py::new(py, tree)?);
    }
    Ok(PyOutcome {
        status: o.status.name(),
        solved: o.solved(),
        approximate: o.approximate,
        path: states_array(py, &o.path, columns).unbind(),
        controls: rows_array(py, &o.controls).unbind(),
        trees,
        invalid_log: rows_array(py, &o.invalid_log).unbind(),
        stats: stats_dict(py, &o)?.unbind(),
        cost_history: rows_array(py, &o.stats.cost_history).unbind(),
        extras: extras_dict(py, &o)?.unbind(),
    })
}

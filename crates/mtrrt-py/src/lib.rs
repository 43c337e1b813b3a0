//! Python bindings of mtrrt-core: conversion and errors only.

mod convert;
mod errors;
mod many;
mod world;

use convert::{
    goal_region, outcome_object, params_from, rows_array, states_array, value_object, PyGoal,
};
use convert::{PyOutcome, PyTree};
use errors::{guarded, interruptible, value_error, InternalError};
use mtrrt_core::cost::{Cost, Objective};
use mtrrt_core::model::{with_model, Propagator};
use mtrrt_core::{Options, Preset, Problem, State, Stats};
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::time::{Duration, Instant};
use world::{PyRobot, PyWorld};

/// A start state: (x, y, theta) at rest (or creeping at the slowest allowed speed), or
/// the full (x, y, theta, v, turn), from any sequence of numbers: turn is the unicycle's
/// omega, the bicycle's steering angle.
pub(crate) fn start_state(start: &Bound<'_, PyAny>, robot: &PyRobot) -> PyResult<State> {
    let l = robot.inner.limits;
    let tows = robot.inner.model.tows();
    // A trailer starts straight behind the car unless its heading is given.
    let pose = |x: f64, y: f64, th: f64, beta: f64| State {
        trailer: if tows { beta } else { 0.0 },
        ..State::new(x, y, th, 0.0, 0.0)
    };
    with_model!(&robot.inner.model, m => match start.extract::<Vec<f64>>().as_deref() {
        Ok(&[x, y, th]) => Ok(State { v: 0.0f64.clamp(l.v_min, l.v_max), ..pose(x, y, th, th) }),
        Ok(&[x, y, th, v, turn]) => Ok(m.holding(&pose(x, y, th, th), v, turn)),
        Ok(&[x, y, th, v, turn, beta]) if tows => Ok(m.holding(&pose(x, y, th, beta), v, turn)),
        _ => Err(errors::problem_error(format!(
            "start must be [x, y, theta] or [x, y, theta, v, {}]{} numbers, got {start}",
            m.turn_name(),
            if tows { ", the trailer's heading after," } else { "" }
        ))),
    })
}

/// Plans with `planner` (one of `PLANNERS`) from its `preset` with `params` on top; the
/// goal is a `Goal` or an (x, y) pair within `goal_radius`. The GIL is released while
/// planning and Ctrl-C stops the search within ~50 ms with KeyboardInterrupt. `spent`
/// is the seconds the caller's set-up took, counted against the time limit.
#[pyfunction]
#[pyo3(signature = (world, robot, start, goal, planner, seed, params=None, preset="default", keep_trees=true, record_invalid=false, goal_radius=1.0, spent=0.0))]
#[allow(clippy::too_many_arguments)]
fn plan(
    py: Python<'_>,
    world: &PyWorld,
    robot: &PyRobot,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    planner: &str,
    seed: u64,
    params: Option<&Bound<'_, PyDict>>,
    preset: &str,
    keep_trees: bool,
    record_invalid: bool,
    goal_radius: f64,
    spent: f64,
) -> PyResult<PyOutcome> {
    if !(spent.is_finite() && spent >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "spent must be a finite number >= 0, got {spent}"
        )));
    }
    // The caller's own elapsed time: far below what an Instant holds.
    let started = Duration::try_from_secs_f64(spent)
        .ok()
        .and_then(|d| Instant::now().checked_sub(d));
    let params = params_from(planner, preset, params)?;
    let start = start_state(start, robot)?;
    let goal = goal_region(goal, goal_radius)?;
    let w = world.inner.clone();
    let problem =
        guarded("plan", || Problem::new(&w, &robot.inner, start, goal))?.map_err(value_error)?;
    let options = Options {
        seed,
        keep_trees,
        record_invalid,
        started,
    };
    let result = interruptible(py, "plan", |cancel| {
        mtrrt_core::solve(&problem, &params, options, cancel)
    })?;
    outcome_object(
        py,
        result.map_err(value_error)?,
        robot.inner.model.state_columns(),
    )
}

/// Shortcuts a solved path (N, 5; a bicycle's (N, 6)) from `start` by re-running the control grid as a
/// pursuit of it (`mtrrt_core::smooth`); returns the new path (M, 5 or 6), never costlier by
/// `objective` (+ `effort_weight` x effort), still ending in the goal. A path that is not
/// feasible for this robot and map (its start, its steps, its collisions, its end) is a
/// ValueError saying why.
#[pyfunction]
#[pyo3(signature = (world, robot, start, path, goal, attempts=60, time_limit=1.0, seed=0, objective="duration", effort_weight=0.0))]
#[allow(clippy::too_many_arguments)]
fn smooth<'py>(
    py: Python<'py>,
    world: &PyWorld,
    robot: &PyRobot,
    start: &Bound<'py, PyAny>,
    path: PyReadonlyArray2<'py, f64>,
    goal: &PyGoal,
    attempts: usize,
    time_limit: f64,
    seed: u64,
    objective: &str,
    effort_weight: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let cost = cost_of(objective, effort_weight)?;
    let a = path.as_array();
    let columns = robot.inner.model.state_columns();
    if a.ncols() != columns || a.nrows() == 0 {
        return Err(PyValueError::new_err(format!(
            "path must have shape (N >= 1, {columns}) for a {}, got {:?}",
            robot.inner.model.name(),
            a.shape()
        )));
    }
    if !time_limit.is_finite() || time_limit < 0.0 {
        return Err(PyValueError::new_err(format!(
            "time_limit must be a finite number >= 0, got {time_limit}"
        )));
    }
    let start = start_state(start, robot)?;
    let states: Vec<State> = a
        .rows()
        .into_iter()
        .map(|r| convert::state_of(r.as_slice().expect("a row of a 2-D array"), columns))
        .collect();
    let w = world.inner.clone();
    let valid = mtrrt_core::validity::WorldValidity {
        world: &w,
        robot: &robot.inner,
    };
    let options = mtrrt_core::smooth::SmoothOptions {
        attempts,
        time_limit,
        seed,
        cost,
        ..Default::default()
    };
    let region = goal.inner;
    let out = py.allow_threads(|| {
        guarded("smooth", || {
            with_model!(&robot.inner.model, model => {
                let certify =
                    |p: &[State]| mtrrt_core::smooth::certify(model, &valid, &start, &region, p);
                certify(&states).map_err(Refused::Input)?;
                let out = mtrrt_core::smooth::shortcut(model, &valid, &region, &states, &options);
                certify(&out).map_err(Refused::Output)?;
                Ok(out)
            })
        })
    })?;
    match out {
        Ok(out) => Ok(states_array(py, &out, columns)),
        Err(Refused::Input(why)) => Err(PyValueError::new_err(format!(
            "path cannot be smoothed: it {why}"
        ))),
        Err(Refused::Output(why)) => Err(InternalError::new_err(format!(
            "the smoothed path {why} (a bug in mtrrt, please report it)"
        ))),
    }
}

/// The cost `objective` names, plus `effort_weight` x effort; a ValueError naming a bad one.
fn cost_of(objective: &str, effort_weight: f64) -> PyResult<Cost> {
    let objective = match objective {
        "duration" => Objective::Duration,
        "length" => Objective::Length,
        _ => {
            return Err(PyValueError::new_err(format!(
                "objective must be duration or length, got {objective:?}"
            )))
        }
    };
    if !(effort_weight.is_finite() && effort_weight >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "effort_weight must be a finite number >= 0, got {effort_weight}"
        )));
    }
    Ok(Cost {
        objective,
        effort_weight,
    })
}

/// (duration, length, control effort) of a path (N, 5) of one-step edges of `dt` (a
/// car's (N, 6), one towing a trailer (N, 7): the extra columns play no part).
#[pyfunction]
fn path_measures(path: PyReadonlyArray2<'_, f64>, dt: f64) -> PyResult<(f64, f64, f64)> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(PyValueError::new_err(format!(
            "dt must be a finite number > 0, got {dt}"
        )));
    }
    let a = path.as_array();
    if !(5..=7).contains(&a.ncols()) {
        return Err(PyValueError::new_err(format!(
            "path must have shape (N, 5), a car's (N, 6) or with its trailer (N, 7), got {:?}",
            a.shape()
        )));
    }
    let states: Vec<State> = a
        .rows()
        .into_iter()
        .map(|r| State::new(r[0], r[1], r[2], r[3], r[4]))
        .collect();
    let m = mtrrt_core::cost::measure(&states, dt);
    Ok((m.duration, m.length, m.effort))
}

/// Why `smooth` gives no path: its input fails the check (bad input), or its own output
/// does (a bug).
enum Refused {
    Input(String),
    Output(String),
}

/// Holds each (v, omega) for its duration from each (x, y, theta): the exact arc of
/// the core, vectorised. `states` (N, >= 3), `controls` (N, 3) as [v, omega, duration];
/// returns (N, 3) end poses [x, y, theta].
#[pyfunction]
fn propagate<'py>(
    py: Python<'py>,
    states: PyReadonlyArray2<'py, f64>,
    controls: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (s, c) = (states.as_array(), controls.as_array());
    if s.ncols() < 3 || c.ncols() != 3 || s.nrows() != c.nrows() {
        return Err(PyValueError::new_err(format!(
            "states must be (N, >= 3) and controls (N, 3), got {:?} and {:?}",
            s.shape(),
            c.shape()
        )));
    }
    let ends: Vec<[f64; 3]> = s
        .rows()
        .into_iter()
        .zip(c.rows())
        .map(|(s, c)| propagate_pose(s[0], s[1], s[2], c[0], c[1], c[2]).into())
        .collect();
    Ok(rows_array(py, &ends))
}

/// One pose held at (v, omega) for `t`: the core's exact arc, for callbacks that
/// step one state at a time (the OMPL peers' propagator).
#[pyfunction]
fn propagate_pose(x: f64, y: f64, theta: f64, v: f64, omega: f64, t: f64) -> (f64, f64, f64) {
    let e = mtrrt_core::robot::propagate(&State::new(x, y, theta, 0.0, 0.0), v, omega, t);
    (e.x, e.y, e.theta)
}

/// Every planner: name, reference, summary, anytime, its groups, and its parameters as
/// (name, doc, default, paper value, range).
#[pyfunction]
fn planners(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    let mut out = Vec::new();
    for info in mtrrt_core::PLANNERS {
        let d = PyDict::new(py);
        d.set_item("name", info.name)?;
        d.set_item("reference", info.reference)?;
        d.set_item("summary", info.summary)?;
        d.set_item("anytime", info.anytime)?;
        let groups: Vec<&str> = info.groups.iter().map(|g| g.name).collect();
        d.set_item("groups", groups)?;
        let params = PyList::empty(py);
        let (defaults, paper) = (info.preset(Preset::Default), info.preset(Preset::Paper));
        for spec in info.all_params() {
            let default = defaults.value(spec.name).expect("declared");
            let paper = paper.value(spec.name).expect("declared");
            params.append((
                spec.name,
                spec.doc,
                value_object(py, default)?,
                value_object(py, paper)?,
                spec.range_text(),
            ))?;
        }
        d.set_item("params", params)?;
        out.push(d);
    }
    Ok(out)
}

/// Every parameter `planner` reads, by name, at the values of `preset`.
#[pyfunction]
#[pyo3(signature = (planner, preset="default"))]
fn default_parameters<'py>(
    py: Python<'py>,
    planner: &str,
    preset: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, value) in params_from(planner, preset, None)?.values() {
        d.set_item(name, value_object(py, &value)?)?;
    }
    Ok(d)
}

/// Checks `params` for `planner` without planning: a ParameterError names the first bad one.
#[pyfunction]
#[pyo3(signature = (planner, params=None, preset="default"))]
fn check_parameters(
    planner: &str,
    params: Option<&Bound<'_, PyDict>>,
    preset: &str,
) -> PyResult<()> {
    params_from(planner, preset, params).map(|_| ())
}

/// The one polygon check (footprints and obstacles): the vertices counter-clockwise,
/// or ValueError naming `field`, the vertices and what is wrong.
#[pyfunction]
fn convex_polygon(vertices: Vec<[f64; 2]>, field: &str) -> PyResult<Vec<[f64; 2]>> {
    let pts = guarded("convex_polygon", || {
        mtrrt_core::polygon::convex_ccw(field, &vertices)
    })?
    .map_err(value_error)?;
    Ok(pts.iter().map(|p| [p.x, p.y]).collect())
}

/// The obstacle polygon check: a simple polygon (convex or not; the world keeps a
/// non-convex one as its outline), its vertices counter-clockwise, or ValueError naming `field` and what is wrong.
#[pyfunction]
fn simple_polygon(vertices: Vec<[f64; 2]>, field: &str) -> PyResult<Vec<[f64; 2]>> {
    let pts = guarded("simple_polygon", || {
        mtrrt_core::polygon::convex_ccw(field, &vertices)
            .or_else(|_| mtrrt_core::polygon::simple_ccw(field, &vertices))
    })?
    .map_err(value_error)?;
    Ok(pts.iter().map(|p| [p.x, p.y]).collect())
}

/// Panics inside the guard (tests: a panic must surface as InternalError).
#[pyfunction]
fn _debug_panic(message: &str) -> PyResult<()> {
    guarded("_debug_panic", || panic!("{message}"))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorld>()?;
    m.add_class::<PyRobot>()?;
    m.add_class::<PyGoal>()?;
    m.add_class::<PyTree>()?;
    m.add_class::<PyOutcome>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(many::plan_many, m)?)?;
    m.add_function(wrap_pyfunction!(propagate, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_pose, m)?)?;
    m.add_function(wrap_pyfunction!(smooth, m)?)?;
    m.add_function(wrap_pyfunction!(path_measures, m)?)?;
    m.add_function(wrap_pyfunction!(planners, m)?)?;
    m.add_function(wrap_pyfunction!(default_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(check_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(convex_polygon, m)?)?;
    m.add_function(wrap_pyfunction!(simple_polygon, m)?)?;
    m.add_function(wrap_pyfunction!(_debug_panic, m)?)?;
    m.add("InternalError", m.py().get_type::<InternalError>())?;
    m.add("PLANNERS", mtrrt_core::names())?;
    m.add("PRESETS", Preset::ALL.map(Preset::name).to_vec())?;
    m.add("STATS_FIELDS", Stats::FIELDS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("BUILD_COMMIT", env!("MTRRT_COMMIT"))?;
    Ok(())
}

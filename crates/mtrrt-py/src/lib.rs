//! Python bindings of mtrrt-core: conversion and errors only.

use mtrrt_core::{
    params_for, Error, Footprint, GoalRegion, Limits, Options, Outcome, ParamValue, Params,
    Problem, Raster, Robot, Shapes, State, World,
};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use std::sync::Arc;
use std::time::{Duration, Instant};

fn value_error(e: Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

pyo3::create_exception!(
    _core,
    InternalError,
    pyo3::exceptions::PyRuntimeError,
    "A bug in mtrrt's native core (a Rust panic), never bad input: please report it."
);

/// Runs `f`, turning a Rust panic into `InternalError`: the one place the bindings
/// catch panics, so none reaches Python as a PanicException (or as bad input).
fn guarded<T>(what: &str, f: impl FnOnce() -> T) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        InternalError::new_err(format!(
            "internal error in {what}: {msg} (a bug in mtrrt, please report it)"
        ))
    })
}

/// A cancel hook for long native calls without the GIL: every ~50 ms it takes the GIL
/// and checks for signals; a pending KeyboardInterrupt is kept in `interrupt`.
fn signal_poller(interrupt: &mut Option<PyErr>) -> impl FnMut() -> bool + '_ {
    let mut last = Instant::now();
    move || {
        if last.elapsed() < Duration::from_millis(50) {
            return false;
        }
        last = Instant::now();
        match Python::with_gil(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                *interrupt = Some(e);
                true
            }
        }
    }
}

fn rows<const N: usize>(field: &str, a: Option<PyReadonlyArray2<f64>>) -> PyResult<Vec<[f64; N]>> {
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

/// Obstacles and map bounds, with the acceleration structures over them.
#[pyclass(name = "World", module = "mtrrt._core", frozen)]
struct PyWorld {
    inner: Arc<World>,
}

#[pymethods]
impl PyWorld {
    #[new]
    #[pyo3(signature = (bounds, occupancy=None, resolution=1.0, origin=(0.0, 0.0), rectangles=None, circles=None, polygons=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        bounds: (f64, f64, f64, f64),
        occupancy: Option<PyReadonlyArray2<bool>>,
        resolution: f64,
        origin: (f64, f64),
        rectangles: Option<PyReadonlyArray2<f64>>,
        circles: Option<PyReadonlyArray2<f64>>,
        polygons: Option<Vec<PyReadonlyArray2<f64>>>,
    ) -> PyResult<Self> {
        let mut shapes = Shapes {
            rectangles: rows::<4>("rectangles", rectangles)?,
            circles: rows::<3>("circles", circles)?,
            polygons: Vec::new(),
        };
        for (k, p) in polygons.unwrap_or_default().into_iter().enumerate() {
            shapes.polygons.push(
                rows::<2>(&format!("polygons[{k}]"), Some(p))?
                    .into_iter()
                    .collect(),
            );
        }
        let cells: Option<(Vec<bool>, usize, usize)> = occupancy.map(|o| {
            let a = o.as_array();
            (a.iter().copied().collect(), a.nrows(), a.ncols())
        });
        let b = [bounds.0, bounds.1, bounds.2, bounds.3];
        // Built without the GIL, polling Ctrl-C like planning does.
        let mut interrupt: Option<PyErr> = None;
        let world = py.allow_threads(|| {
            let raster = cells.as_ref().map(|(c, r, k)| Raster {
                cells: c,
                rows: *r,
                cols: *k,
                resolution,
                origin: [origin.0, origin.1],
            });
            let mut cancel = signal_poller(&mut interrupt);
            guarded("World", || {
                World::build(b, raster.as_ref(), &shapes, &mut cancel)
            })
        });
        if let Some(e) = interrupt {
            return Err(e);
        }
        Ok(PyWorld {
            inner: Arc::new(world?.map_err(value_error)?),
        })
    }

    /// (xmin, ymin, xmax, ymax).
    #[getter]
    fn bounds(&self) -> (f64, f64, f64, f64) {
        let b = self.inner.bounds();
        (b[0], b[1], b[2], b[3])
    }

    /// Number of parry shapes the obstacles became.
    #[getter]
    fn obstacle_count(&self) -> usize {
        self.inner.obstacle_count()
    }

    /// True when the footprint at (x, y, theta) is inside the map and touches no obstacle.
    fn state_valid(&self, robot: &PyRobot, x: f64, y: f64, theta: f64) -> PyResult<bool> {
        guarded("World.state_valid", || {
            self.inner
                .pose_free(&robot.inner, &State::new(x, y, theta, 0.0, 0.0))
        })
    }

    /// True when holding (v, omega) for `duration` from (x, y, theta) keeps the footprint free.
    #[allow(clippy::too_many_arguments)]
    fn motion_valid(
        &self,
        robot: &PyRobot,
        x: f64,
        y: f64,
        theta: f64,
        v: f64,
        omega: f64,
        duration: f64,
    ) -> PyResult<bool> {
        guarded("World.motion_valid", || {
            self.inner.motion_free(
                &robot.inner,
                &State::new(x, y, theta, 0.0, 0.0),
                v,
                omega,
                duration,
            )
        })
    }

    /// Exact distance from the footprint at (x, y, theta) to the nearest obstacle.
    fn clearance(&self, robot: &PyRobot, x: f64, y: f64, theta: f64) -> PyResult<f64> {
        guarded("World.clearance", || {
            self.inner
                .clearance(&robot.inner, &State::new(x, y, theta, 0.0, 0.0))
        })
    }
}

fn footprint_from(d: &Bound<'_, PyDict>) -> PyResult<Footprint> {
    let get = |k: &str| -> PyResult<f64> {
        match d.get_item(k)? {
            Some(v) => v.extract::<f64>().map_err(|_| {
                PyValueError::new_err(format!("robot.footprint.{k} must be a number, got {v}"))
            }),
            None => Err(PyValueError::new_err(format!(
                "robot.footprint.{k} is missing"
            ))),
        }
    };
    let kind: String = match d.get_item("type")? {
        Some(v) => v.extract()?,
        None => return Err(PyValueError::new_err("robot.footprint.type is missing")),
    };
    match kind.as_str() {
        "disk" => Ok(Footprint::Disk {
            radius: get("radius")?,
        }),
        "rectangle" => Ok(Footprint::Rectangle {
            length: get("length")?,
            width: get("width")?,
        }),
        "polygon" => {
            let v = d
                .get_item("vertices")?
                .ok_or_else(|| PyValueError::new_err("robot.footprint.vertices is missing"))?;
            let vertices: Vec<[f64; 2]> = v.extract().map_err(|_| {
                PyValueError::new_err(format!(
                    "robot.footprint.vertices must be a list of [x, y], got {v}"
                ))
            })?;
            Ok(Footprint::Polygon { vertices })
        }
        other => Err(PyValueError::new_err(format!(
            "robot.footprint.type must be disk, rectangle or polygon, got {other:?}"
        ))),
    }
}

/// A unicycle robot: footprint, velocity and acceleration limits, time step.
#[pyclass(name = "Robot", module = "mtrrt._core", frozen)]
struct PyRobot {
    inner: Robot,
}

#[pymethods]
impl PyRobot {
    #[new]
    #[pyo3(signature = (footprint, v_min, v_max, omega_max, a_v, a_omega, dt))]
    fn new(
        footprint: &Bound<'_, PyDict>,
        v_min: f64,
        v_max: f64,
        omega_max: f64,
        a_v: f64,
        a_omega: f64,
        dt: f64,
    ) -> PyResult<Self> {
        let limits = Limits {
            v_min,
            v_max,
            omega_max,
            a_v,
            a_omega,
            dt,
        };
        let footprint = footprint_from(footprint)?;
        Ok(PyRobot {
            inner: guarded("Robot", || Robot::new(footprint, limits))?.map_err(value_error)?,
        })
    }

    /// Distance from the robot origin to the farthest footprint point.
    #[getter]
    fn bounding_radius(&self) -> f64 {
        self.inner.bounding_radius()
    }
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

fn params_from(planner: &str, d: Option<&Bound<'_, PyDict>>) -> PyResult<Params> {
    let mut pairs: Vec<(String, ParamValue)> = Vec::new();
    if let Some(d) = d {
        for (k, v) in d.iter() {
            let k: String = k.extract()?;
            let value = param_value(&k, &v)?;
            pairs.push((k, value));
        }
    }
    // Sorted, so the first error reported does not depend on dict order.
    pairs.sort_by(|a, b| a.0.cmp(&b.0));
    params_for(planner, pairs.iter().map(|(k, v)| (k.as_str(), v.clone()))).map_err(value_error)
}

fn states_array<'py>(py: Python<'py>, states: &[State]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = states
        .iter()
        .flat_map(|s| [s.x, s.y, s.theta, s.v, s.omega])
        .collect();
    Array2::from_shape_vec((states.len(), 5), flat)
        .expect("5 columns")
        .into_pyarray(py)
}

fn rows_array<'py, const N: usize>(
    py: Python<'py>,
    rows: &[[f64; N]],
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), N), flat)
        .expect("N columns")
        .into_pyarray(py)
}

fn value_object<'py>(py: Python<'py>, v: &ParamValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        ParamValue::Number(x) => x.into_pyobject(py)?.into_any(),
        ParamValue::Whole(n) => n.into_pyobject(py)?.into_any(),
        ParamValue::Text(t) => t.into_pyobject(py)?.into_any(),
    })
}

/// One search tree: `nodes` (M, 5), `parents` (M,) with -1 for a root, `born` (M,)
/// the iteration each node was added at.
#[pyclass(name = "TreeData", module = "mtrrt._core", frozen)]
struct PyTree {
    #[pyo3(get)]
    kind: &'static str,
    #[pyo3(get)]
    nodes: Py<PyArray2<f64>>,
    #[pyo3(get)]
    parents: Py<PyArray1<i64>>,
    #[pyo3(get)]
    born: Py<PyArray1<u64>>,
}

/// The statistics of one run, typed: counters are ints, absent values None.
#[pyclass(name = "RunStats", module = "mtrrt._core", frozen, get_all)]
struct PyStats {
    elapsed_s: f64,
    solution_time_s: Option<f64>,
    trajectory_length: Option<f64>,
    approximate_length: Option<f64>,
    goal_distance: f64,
    invalid_connections: u64,
    rooted_invalid: u64,
    extend_calls: u64,
    iterations: u64,
    nodes: u64,
    collision_checks: u64,
    /// (time_s, cost) each time an anytime planner improved its solution.
    cost_history: Vec<(f64, f64)>,
    /// Planner-specific counts.
    extras: Vec<(&'static str, f64)>,
}

/// What one planning run returns.
#[pyclass(name = "PlanOutcome", module = "mtrrt._core", frozen, get_all)]
struct PyOutcome {
    status: &'static str,
    solved: bool,
    approximate: bool,
    path: Py<PyArray2<f64>>,
    controls: Py<PyArray2<f64>>,
    trees: Vec<Py<PyTree>>,
    invalid_log: Py<PyArray2<f64>>,
    stats: Py<PyStats>,
}

fn outcome_object(py: Python<'_>, o: Outcome) -> PyResult<PyOutcome> {
    let mut trees = Vec::with_capacity(o.trees.len());
    for t in &o.trees {
        trees.push(Py::new(
            py,
            PyTree {
                kind: t.kind.name(),
                nodes: states_array(py, &t.states).unbind(),
                parents: PyArray1::from_slice(py, &t.parents).unbind(),
                born: PyArray1::from_slice(py, &t.born).unbind(),
            },
        )?);
    }
    let s = o.stats;
    let stats = PyStats {
        elapsed_s: s.elapsed_s,
        solution_time_s: s.solution_time_s,
        trajectory_length: s.trajectory_length,
        approximate_length: s.approximate_length,
        goal_distance: s.goal_distance,
        invalid_connections: s.invalid_connections,
        rooted_invalid: s.rooted_invalid,
        extend_calls: s.extend_calls,
        iterations: s.iterations,
        nodes: s.nodes,
        collision_checks: s.collision_checks,
        cost_history: s.cost_history.iter().map(|c| (c[0], c[1])).collect(),
        extras: s.extras,
    };
    Ok(PyOutcome {
        status: o.status.name(),
        solved: o.status == mtrrt_core::Status::Solved,
        approximate: o.approximate,
        path: states_array(py, &o.path).unbind(),
        controls: rows_array(py, &o.controls).unbind(),
        trees,
        invalid_log: rows_array(py, &o.invalid_log).unbind(),
        stats: Py::new(py, stats)?,
    })
}

fn goal_region(
    goal: (f64, f64),
    goal_radius: f64,
    goal_heading: Option<f64>,
    goal_heading_tolerance: Option<f64>,
    goal_speed_tolerance: Option<f64>,
    goal_turn_rate_tolerance: Option<f64>,
) -> PyResult<GoalRegion> {
    let heading = match (goal_heading, goal_heading_tolerance) {
        (Some(h), Some(t)) => Some((h, t)),
        (Some(h), None) => Some((h, 0.1)),
        (None, Some(t)) => {
            return Err(PyValueError::new_err(format!(
                "goal_heading_tolerance given ({t}) without goal_heading"
            )))
        }
        (None, None) => None,
    };
    Ok(GoalRegion {
        centre: [goal.0, goal.1],
        radius: goal_radius,
        heading,
        speed: goal_speed_tolerance,
        turn_rate: goal_turn_rate_tolerance,
    })
}

/// Shortcuts a solved path (N, 5) by re-running the control grid as a pursuit of it
/// (`mtrrt_core::smooth`); returns the new path (M, 5), never longer, still ending in the goal.
#[pyfunction]
#[pyo3(signature = (world, robot, path, goal, goal_radius, goal_heading=None, goal_heading_tolerance=None, goal_speed_tolerance=None, goal_turn_rate_tolerance=None, attempts=60, time_limit=1.0, seed=0))]
#[allow(clippy::too_many_arguments)]
fn smooth<'py>(
    py: Python<'py>,
    world: &PyWorld,
    robot: &PyRobot,
    path: PyReadonlyArray2<'py, f64>,
    goal: (f64, f64),
    goal_radius: f64,
    goal_heading: Option<f64>,
    goal_heading_tolerance: Option<f64>,
    goal_speed_tolerance: Option<f64>,
    goal_turn_rate_tolerance: Option<f64>,
    attempts: usize,
    time_limit: f64,
    seed: u64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = path.as_array();
    if a.ncols() != 5 || a.nrows() == 0 {
        return Err(PyValueError::new_err(format!(
            "path must have shape (N >= 1, 5), got {:?}",
            a.shape()
        )));
    }
    if !time_limit.is_finite() || time_limit < 0.0 {
        return Err(PyValueError::new_err(format!(
            "time_limit must be a finite number >= 0, got {time_limit}"
        )));
    }
    let states: Vec<State> = a
        .rows()
        .into_iter()
        .map(|r| State::new(r[0], r[1], r[2], r[3], r[4]))
        .collect();
    let region = goal_region(
        goal,
        goal_radius,
        goal_heading,
        goal_heading_tolerance,
        goal_speed_tolerance,
        goal_turn_rate_tolerance,
    )?;
    let model = mtrrt_core::model::Unicycle {
        limits: robot.inner.limits,
    };
    let w = world.inner.clone();
    let valid = mtrrt_core::validity::WorldValidity {
        world: &w,
        robot: &robot.inner,
    };
    let options = mtrrt_core::smooth::SmoothOptions {
        attempts,
        time_limit,
        seed,
        ..Default::default()
    };
    let out = py
        .allow_threads(|| mtrrt_core::smooth::shortcut(&model, &valid, &region, &states, &options));
    Ok(states_array(py, &out))
}

/// Plans with `planner` (one of `PLANNERS`); the GIL is released while planning
/// and Ctrl-C stops the search within ~50 ms with KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (world, robot, start, goal, goal_radius, planner, seed, params=None, goal_heading=None, goal_heading_tolerance=None, goal_speed_tolerance=None, goal_turn_rate_tolerance=None, keep_trees=true, record_invalid=false))]
#[allow(clippy::too_many_arguments)]
fn plan(
    py: Python<'_>,
    world: &PyWorld,
    robot: &PyRobot,
    start: Vec<f64>,
    goal: (f64, f64),
    goal_radius: f64,
    planner: &str,
    seed: u64,
    params: Option<&Bound<'_, PyDict>>,
    goal_heading: Option<f64>,
    goal_heading_tolerance: Option<f64>,
    goal_speed_tolerance: Option<f64>,
    goal_turn_rate_tolerance: Option<f64>,
    keep_trees: bool,
    record_invalid: bool,
) -> PyResult<PyOutcome> {
    let params = params_from(planner, params)?;
    let l = robot.inner.limits;
    let start = match start.as_slice() {
        // A start without a speed stands still, or creeps at the slowest allowed speed.
        [x, y, th] => State::new(*x, *y, *th, 0.0f64.clamp(l.v_min, l.v_max), 0.0),
        [x, y, th, v, w] => State::new(*x, *y, *th, *v, *w),
        _ => {
            return Err(PyValueError::new_err(format!(
                "start must be [x, y, theta] or [x, y, theta, v, omega], got {start:?}"
            )))
        }
    };
    let region = goal_region(
        goal,
        goal_radius,
        goal_heading,
        goal_heading_tolerance,
        goal_speed_tolerance,
        goal_turn_rate_tolerance,
    )?;
    let w = world.inner.clone();
    let problem =
        guarded("plan", || Problem::new(&w, &robot.inner, start, region))?.map_err(value_error)?;
    let options = Options {
        seed,
        keep_trees,
        record_invalid,
    };
    let mut interrupt: Option<PyErr> = None;
    let result = py.allow_threads(|| {
        let mut last = Instant::now();
        let mut cancel = || {
            if last.elapsed() < Duration::from_millis(50) {
                return false;
            }
            last = Instant::now();
            match Python::with_gil(|py| py.check_signals()) {
                Ok(()) => false,
                Err(e) => {
                    interrupt = Some(e);
                    true
                }
            }
        };
        guarded("plan", || {
            mtrrt_core::solve(&problem, &params, options, &mut cancel)
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    let result = result?;
    outcome_object(py, result.map_err(value_error)?)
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
        .map(|(s, c)| {
            let e = mtrrt_core::robot::propagate(
                &State::new(s[0], s[1], s[2], 0.0, 0.0),
                c[0],
                c[1],
                c[2],
            );
            [e.x, e.y, e.theta]
        })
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

/// Every planner: name, reference, summary, anytime, and its parameters as
/// (name, doc, default, range).
#[pyfunction]
fn planners(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    let mut out = Vec::new();
    for info in mtrrt_core::PLANNERS {
        let d = PyDict::new(py);
        d.set_item("name", info.name)?;
        d.set_item("reference", info.reference)?;
        d.set_item("summary", info.summary)?;
        d.set_item("anytime", info.anytime)?;
        let params = PyList::empty(py);
        for spec in info.all_params() {
            params.append((
                spec.name,
                spec.doc,
                value_object(py, &spec.default_value())?,
                spec.range_text(),
            ))?;
        }
        d.set_item("params", params)?;
        out.push(d);
    }
    Ok(out)
}

/// The defaults of every parameter `planner` reads, by name.
#[pyfunction]
fn default_parameters<'py>(py: Python<'py>, planner: &str) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, value) in params_for(planner, []).map_err(value_error)?.values() {
        d.set_item(name, value_object(py, &value)?)?;
    }
    Ok(d)
}

/// Checks `params` for `planner` without planning: a ValueError names the first bad one.
#[pyfunction]
#[pyo3(signature = (planner, params=None))]
fn check_parameters(planner: &str, params: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    params_from(planner, params).map(|_| ())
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

/// The obstacle polygon check: a simple polygon (convex or not, split into triangles by the
/// world), its vertices counter-clockwise, or ValueError naming `field` and what is wrong.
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
    m.add_class::<PyTree>()?;
    m.add_class::<PyStats>()?;
    m.add_class::<PyOutcome>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(propagate, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_pose, m)?)?;
    m.add_function(wrap_pyfunction!(smooth, m)?)?;
    m.add_function(wrap_pyfunction!(planners, m)?)?;
    m.add_function(wrap_pyfunction!(default_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(check_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(convex_polygon, m)?)?;
    m.add_function(wrap_pyfunction!(simple_polygon, m)?)?;
    m.add_function(wrap_pyfunction!(_debug_panic, m)?)?;
    m.add("InternalError", m.py().get_type::<InternalError>())?;
    m.add("PLANNERS", mtrrt_core::names())?;
    Ok(())
}

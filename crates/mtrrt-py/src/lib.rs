//! Python bindings of mtrrt-core: conversion and errors only.

use mtrrt_core::{
    params::PARAMS, Error, Footprint, GoalRegion, Limits, Outcome, ParamValue, PlannerParams,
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

fn params_from(d: Option<&Bound<'_, PyDict>>) -> PyResult<PlannerParams> {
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
    PlannerParams::from_pairs(pairs.iter().map(|(k, v)| (k.as_str(), v.clone())))
        .map_err(value_error)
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

fn outcome_dict<'py>(py: Python<'py>, o: &Outcome) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("solved", o.solved())?;
    d.set_item("status", o.status.name())?;
    d.set_item("path", states_array(py, &o.path))?;
    let flat: Vec<f64> = o.controls.iter().flatten().copied().collect();
    d.set_item(
        "controls",
        Array2::from_shape_vec((o.controls.len(), 3), flat)
            .expect("3 columns")
            .into_pyarray(py),
    )?;
    let trees = PyList::empty(py);
    for t in &o.trees {
        let td = PyDict::new(py);
        td.set_item("kind", t.kind.name())?;
        td.set_item("nodes", states_array(py, &t.states))?;
        td.set_item("parents", PyArray1::from_slice(py, &t.parents))?;
        trees.append(td)?;
    }
    d.set_item("trees", trees)?;
    let s = &o.stats;
    let stats = PyDict::new(py);
    stats.set_item("time_s", s.time_s)?;
    stats.set_item("trajectory_length", s.trajectory_length)?;
    stats.set_item("invalid_connections", s.invalid_connections)?;
    stats.set_item("iterations", s.iterations)?;
    stats.set_item("nodes", s.nodes)?;
    stats.set_item("collision_checks", s.collision_checks)?;
    for (k, v) in &s.extras {
        stats.set_item(*k, *v)?;
    }
    d.set_item("stats", stats)?;
    Ok(d)
}

/// Plans with `planner` ("rrt", "b2u-rrt", "mt-rrt"); the GIL is released while
/// planning and Ctrl-C stops the search within ~50 ms with KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (world, robot, start, goal, goal_radius, planner, seed, params=None, goal_heading=None, goal_heading_tolerance=None))]
#[allow(clippy::too_many_arguments)]
fn plan<'py>(
    py: Python<'py>,
    world: &PyWorld,
    robot: &PyRobot,
    start: Vec<f64>,
    goal: (f64, f64),
    goal_radius: f64,
    planner: &str,
    seed: u64,
    params: Option<&Bound<'py, PyDict>>,
    goal_heading: Option<f64>,
    goal_heading_tolerance: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let params = params_from(params)?;
    let start = match start.as_slice() {
        [x, y, th] => State::new(*x, *y, *th, 0.0, 0.0),
        [x, y, th, v, w] => State::new(*x, *y, *th, *v, *w),
        _ => {
            return Err(PyValueError::new_err(format!(
                "start must be [x, y, theta] or [x, y, theta, v, omega], got {start:?}"
            )))
        }
    };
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
    let region = GoalRegion {
        centre: [goal.0, goal.1],
        radius: goal_radius,
        heading,
    };
    let w = world.inner.clone();
    let problem =
        guarded("plan", || Problem::new(&w, &robot.inner, start, region))?.map_err(value_error)?;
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
            mtrrt_core::solve(&problem, planner, &params, seed, &mut cancel)
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    let result = result?;
    outcome_dict(py, &result.map_err(value_error)?)
}

/// (name, planners, meaning) of every planner parameter.
#[pyfunction]
fn planner_parameters() -> Vec<(&'static str, &'static str, &'static str)> {
    PARAMS.to_vec()
}

/// The defaults of every planner parameter, by name.
#[pyfunction]
fn default_parameters(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (name, value) in PlannerParams::default().values() {
        match value {
            ParamValue::Number(x) => d.set_item(name, x)?,
            ParamValue::Whole(n) => d.set_item(name, n)?,
            ParamValue::Text(t) => d.set_item(name, t)?,
        }
    }
    Ok(d)
}

/// Checks a planner name and a parameter dict as `plan` would, without planning:
/// raises ValueError naming the field and the value (bench suites check up front).
#[pyfunction]
#[pyo3(signature = (planner, params=None))]
fn check_parameters(planner: &str, params: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    mtrrt_core::planner_by_name(planner).map_err(value_error)?;
    params_from(params).map(|_| ())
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
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(planner_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(default_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(check_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(convex_polygon, m)?)?;
    m.add_function(wrap_pyfunction!(simple_polygon, m)?)?;
    m.add_function(wrap_pyfunction!(_debug_panic, m)?)?;
    m.add("InternalError", m.py().get_type::<InternalError>())?;
    m.add("PLANNERS", mtrrt_core::PLANNERS.to_vec())?;
    Ok(())
}

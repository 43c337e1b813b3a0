//! The native world and robot: built once, shared by every call that plans on them.

use crate::convert::rows;
use crate::errors::{guarded, interruptible, value_error};
use mtrrt_core::model::{Bicycle, Hitch, Model, Steering, Unicycle};
use mtrrt_core::{Footprint, Limits, Raster, Robot, Shapes, State, World};
use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyTimeoutError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Obstacles and map bounds, with the acceleration structures over them.
#[pyclass(name = "World", module = "mtrrt._core", frozen)]
pub struct PyWorld {
    pub inner: Arc<World>,
}

#[pymethods]
impl PyWorld {
    #[new]
    #[pyo3(signature = (bounds, occupancy=None, resolution=1.0, origin=(0.0, 0.0), rectangles=None, circles=None, polygons=None, time_limit=None))]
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
        time_limit: Option<f64>,
    ) -> PyResult<Self> {
        let deadline = match time_limit {
            None => None,
            // Past what an Instant holds, no deadline (as good as never).
            Some(t) if t.is_finite() && t >= 0.0 => Duration::try_from_secs_f64(t)
                .ok()
                .and_then(|d| Instant::now().checked_add(d)),
            Some(t) => {
                return Err(PyValueError::new_err(format!(
                    "time_limit must be a finite number >= 0 or None, got {t}"
                )))
            }
        };
        let mut shapes = Shapes {
            rectangles: rows::<4>("rectangles", rectangles)?,
            circles: rows::<3>("circles", circles)?,
            polygons: Vec::new(),
        };
        for (k, p) in polygons.unwrap_or_default().into_iter().enumerate() {
            shapes
                .polygons
                .push(rows::<2>(&format!("polygons[{k}]"), Some(p))?);
        }
        let cells: Option<(Vec<bool>, usize, usize)> = occupancy.map(|o| {
            let a = o.as_array();
            (a.iter().copied().collect(), a.nrows(), a.ncols())
        });
        let b = [bounds.0, bounds.1, bounds.2, bounds.3];
        // Built without the GIL, polling Ctrl-C like planning does, and the clock.
        let mut timed_out = false;
        let world = interruptible(py, "World", |cancel| {
            let mut cancel = || {
                timed_out |= deadline.is_some_and(|d| Instant::now() >= d);
                timed_out || cancel()
            };
            let raster = cells.as_ref().map(|(c, r, k)| Raster {
                cells: c,
                rows: *r,
                cols: *k,
                resolution,
                origin: [origin.0, origin.1],
            });
            World::build(b, raster.as_ref(), &shapes, &mut cancel)
        })?;
        if timed_out {
            return Err(PyTimeoutError::new_err(format!(
                "World: the time limit of {} s ran out while building the world",
                time_limit.unwrap_or_default()
            )));
        }
        Ok(PyWorld {
            inner: Arc::new(world.map_err(value_error)?),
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
        let s = State::new(x, y, theta, 0.0, 0.0);
        guarded("World.motion_valid", || {
            self.inner.motion_free(&robot.inner, &s, v, omega, duration)
        })
    }

    /// Exact distance from each point (N, 2) to the nearest obstacle or the map's
    /// outside (0 inside one), without the GIL.
    fn distances<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let a = points.as_array();
        if a.ncols() != 2 {
            return Err(PyValueError::new_err(format!(
                "points must have shape (N, 2), got {:?}",
                a.shape()
            )));
        }
        let xy: Vec<[f64; 2]> = a.rows().into_iter().map(|r| [r[0], r[1]]).collect();
        let w = &self.inner;
        let out = py.allow_threads(|| {
            guarded("World.distances", || {
                xy.iter()
                    .map(|p| {
                        if p[0].is_finite() && p[1].is_finite() {
                            w.point_distance(p[0], p[1])
                        } else {
                            0.0
                        }
                    })
                    .collect::<Vec<f64>>()
            })
        })?;
        Ok(PyArray1::from_vec(py, out))
    }

    /// Exact distance from the footprint at (x, y, theta) to the nearest obstacle.
    fn clearance(&self, robot: &PyRobot, x: f64, y: f64, theta: f64) -> PyResult<f64> {
        guarded("World.clearance", || {
            self.inner
                .clearance(&robot.inner, &State::new(x, y, theta, 0.0, 0.0))
        })
    }
}

/// A footprint from `{type: disk, radius}`, `{type: rectangle, length, width}` or
/// `{type: polygon, vertices}`.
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

/// A robot: footprint, velocity and acceleration limits, time step, and the model it
/// moves by: `unicycle`, or `bicycle` with `steering` = (wheelbase, steer_max, steer_rate),
/// towing a trailer with `trailer` = (hitch length, jack-knife limit, its footprint).
#[pyclass(name = "Robot", module = "mtrrt._core", frozen)]
pub struct PyRobot {
    pub inner: Robot,
}

/// The model `name` names over `limits`; a ValueError naming a bad one.
fn model_from(name: &str, limits: Limits, steering: Option<[f64; 3]>) -> PyResult<Model> {
    match (name, steering) {
        ("unicycle", None) => Ok(Model::Unicycle(Unicycle { limits })),
        ("bicycle", Some([wheelbase, steer_max, steer_rate])) => Ok(Model::Bicycle(Bicycle {
            limits,
            steering: Steering {
                wheelbase,
                steer_max,
                steer_rate,
            },
        })),
        ("unicycle", Some(_)) => Err(PyValueError::new_err(
            "robot.model unicycle takes no steering (wheelbase, steer_max, steer_rate)",
        )),
        ("bicycle", None) => Err(PyValueError::new_err(
            "robot.model bicycle needs steering (wheelbase, steer_max, steer_rate)",
        )),
        (other, _) => Err(PyValueError::new_err(format!(
            "robot.model must be unicycle or bicycle, got {other:?}"
        ))),
    }
}

#[pymethods]
impl PyRobot {
    #[new]
    #[pyo3(signature = (footprint, v_min, v_max, omega_max, a_v, a_omega, dt, model="unicycle", steering=None, trailer=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        footprint: &Bound<'_, PyDict>,
        v_min: f64,
        v_max: f64,
        omega_max: f64,
        a_v: f64,
        a_omega: f64,
        dt: f64,
        model: &str,
        steering: Option<[f64; 3]>,
        trailer: Option<(f64, f64, Bound<'_, PyDict>)>,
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
        let model = model_from(model, limits, steering)?;
        let towed = match &trailer {
            Some((length, jackknife, body)) => Some((
                Hitch {
                    length: *length,
                    jackknife: *jackknife,
                },
                footprint_from(body)?,
            )),
            None => None,
        };
        let robot = guarded("Robot", || {
            let car = Robot::new(footprint, limits).and_then(|r| r.with_model(model))?;
            match towed {
                Some((hitch, body)) => car.with_trailer(hitch, body),
                None => Ok(car),
            }
        })?;
        Ok(PyRobot {
            inner: robot.map_err(value_error)?,
        })
    }

    /// Distance from the robot origin to the farthest footprint point.
    #[getter]
    fn bounding_radius(&self) -> f64 {
        self.inner.bounding_radius()
    }
}

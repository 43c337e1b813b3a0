//! The robot: state, limits, footprint and exact constant-control arcs.

use crate::error::{check_positive, check_range, invalid, Result};
use crate::model::{Hitch, Model, Trailer, TrailerBody, Unicycle};
use crate::polygon::{convex_ccw, MAX_COORDINATE};
use crate::trig::sin_cos;
use nalgebra::{Isometry2, Vector2};
use parry2d::shape::SharedShape;
use std::f64::consts::PI;
use std::sync::Arc;

/// A state: position, heading, and the speed v and turn rate omega held on the edge
/// that reached it. `steer` is the steering angle held on that edge, for models that
/// steer (the bicycle: omega = v·tan(steer)/wheelbase); 0 for the unicycle. `trailer`
/// is a towed trailer's heading (0 without one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub v: f64,
    pub omega: f64,
    pub steer: f64,
    pub trailer: f64,
}

impl State {
    pub fn new(x: f64, y: f64, theta: f64, v: f64, omega: f64) -> Self {
        State {
            x,
            y,
            theta,
            v,
            omega,
            steer: 0.0,
            trailer: 0.0,
        }
    }

    pub fn position(&self) -> [f64; 2] {
        [self.x, self.y]
    }

    pub fn isometry(&self) -> Isometry2<f64> {
        Isometry2::new(Vector2::new(self.x, self.y), self.theta)
    }
}

/// Wraps an angle to (-pi, pi].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    // Headings are mostly wrapped already or one turn out: skip fmod for those. The
    // results equal fmod's (a ∓ 2π is exact there, by Sterbenz's lemma), up to the sign of a zero.
    let mut r = if a > -PI && a <= PI {
        return a;
    } else if a > PI && a <= 3.0 * PI {
        a - 2.0 * PI
    } else if a <= -PI && a > -3.0 * PI {
        a + 2.0 * PI
    } else {
        a % (2.0 * PI)
    };
    if r > PI {
        r -= 2.0 * PI;
    } else if r <= -PI {
        r += 2.0 * PI;
    }
    r
}

/// Turning at omega for time t from a heading given as (cos, sin): everything the
/// exact arc needs, from one sin_cos. The arc is in chord form — length
/// v·t·sinc(omega·t/2) along theta + omega·t/2 — exact, with no 1/omega blow-up.
#[derive(Debug, Clone, Copy)]
pub struct Turn {
    /// Direction of the chord, theta + omega·t/2.
    pub chord_cos: f64,
    pub chord_sin: f64,
    /// End heading, theta + omega·t.
    pub end_cos: f64,
    pub end_sin: f64,
    /// t·sinc(omega·t/2): the chord length per unit of v.
    pub chord_per_v: f64,
}

impl Turn {
    #[inline]
    pub fn new(cos0: f64, sin0: f64, omega: f64, t: f64) -> Turn {
        let half = 0.5 * omega * t;
        let (sh, ch) = sin_cos(half);
        let sinc = if half.abs() < 1e-4 {
            1.0 - half * half / 6.0
        } else {
            sh / half
        };
        let (s2, c2) = (2.0 * sh * ch, 1.0 - 2.0 * sh * sh);
        Turn {
            chord_cos: cos0 * ch - sin0 * sh,
            chord_sin: sin0 * ch + cos0 * sh,
            end_cos: cos0 * c2 - sin0 * s2,
            end_sin: sin0 * c2 + cos0 * s2,
            chord_per_v: t * sinc,
        }
    }

    /// Displacement (dx, dy) at linear velocity v.
    #[inline]
    pub fn offset(&self, v: f64) -> (f64, f64) {
        let chord = v * self.chord_per_v;
        (chord * self.chord_cos, chord * self.chord_sin)
    }
}

/// Holds (v, omega) for time `t` from `s`: the exact arc (a line when omega = 0).
#[inline]
pub fn propagate(s: &State, v: f64, omega: f64, t: f64) -> State {
    let (sin0, cos0) = sin_cos(s.theta);
    let (dx, dy) = Turn::new(cos0, sin0, omega, t).offset(v);
    State {
        x: s.x + dx,
        y: s.y + dy,
        theta: wrap_angle(s.theta + omega * t),
        v,
        omega,
        steer: 0.0,
        trailer: 0.0,
    }
}

/// The robot's body outline, in the body frame (x forward, centred at the origin).
#[derive(Debug, Clone, PartialEq)]
pub enum Footprint {
    Disk {
        radius: f64,
    },
    /// `length` along the heading, `width` across it, centred on the robot origin.
    Rectangle {
        length: f64,
        width: f64,
    },
    /// A convex polygon, counter-clockwise or clockwise, in the body frame.
    Polygon {
        vertices: Vec<[f64; 2]>,
    },
}

/// Velocity and acceleration limits plus the time step of one edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub v_min: f64,
    pub v_max: f64,
    pub omega_max: f64,
    pub a_v: f64,
    pub a_omega: f64,
    pub dt: f64,
}

/// The limits of the bundled problems' robot (`maps/*.problem.yaml`, the Python
/// `DEFAULT_ROBOT`): v in [0, 20], |omega| <= 1.5, a_v = 20, a_omega = 3, dt = 0.5.
pub const BUNDLED_LIMITS: Limits = Limits {
    v_min: 0.0,
    v_max: 20.0,
    omega_max: 1.5,
    a_v: 20.0,
    a_omega: 3.0,
    dt: 0.5,
};

/// The dynamics suite's limits (`maps/dynamics/`): a·Δt = 0.025 against speed and
/// turn-rate ranges of 1.0, for tests of tight accelerations.
#[cfg(test)]
pub(crate) const TIGHT_LIMITS: Limits = Limits {
    v_min: -0.5,
    v_max: 0.5,
    omega_max: 0.5,
    a_v: 0.25,
    a_omega: 0.25,
    dt: 0.1,
};

/// A footprint dimension: finite, > 0 and at most `MAX_COORDINATE`.
fn check_size(field: &str, value: f64) -> Result<f64> {
    check_positive(field, value)?;
    if value > MAX_COORDINATE {
        return Err(invalid(
            field,
            crate::error::shown(value),
            &format!("must be at most {MAX_COORDINATE:e} map units"),
        ));
    }
    Ok(value)
}

/// A robot: limits, the model it moves by, and a parry footprint that turns with the
/// heading.
#[derive(Clone)]
pub struct Robot {
    pub limits: Limits,
    pub model: Model,
    pub footprint: Footprint,
    shape: SharedShape,
    bounding_radius: f64,
    /// `inscribed_radius`, computed once: every rejected pose check reads it.
    inscribed_radius: f64,
    /// The towed trailer's body, when the model is `Model::Trailer`.
    pub trailer: Option<Arc<TrailerBody>>,
}

/// Radius of the largest disk about the robot origin inside the footprint (0 when
/// the origin is outside it): where the origin cannot be this close to an
/// obstacle, no pose fits.
fn inscribed_radius(footprint: &Footprint) -> f64 {
    match footprint {
        Footprint::Disk { radius } => *radius,
        Footprint::Rectangle { length, width } => 0.5 * length.min(*width),
        Footprint::Polygon { vertices } => {
            let n = vertices.len();
            let mut r = f64::INFINITY;
            let mut sign = 0.0f64;
            for i in 0..n {
                let a = vertices[i];
                let b = vertices[(i + 1) % n];
                let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                let len = ex.hypot(ey);
                // Signed distance of the origin from the edge's line.
                let d = (ex * (-a[1]) - ey * (-a[0])) / len;
                if sign == 0.0 {
                    sign = d.signum();
                }
                if d * sign <= 0.0 {
                    return 0.0;
                }
                r = r.min(d.abs());
            }
            r
        }
    }
}

impl std::fmt::Debug for Robot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Robot")
            .field("limits", &self.limits)
            .field("model", &self.model)
            .field("footprint", &self.footprint)
            .field("trailer", &self.trailer)
            .finish()
    }
}

impl Robot {
    /// Validates the limits and builds the footprint shape: a unicycle (`with_model`
    /// gives it another model).
    pub fn new(footprint: Footprint, limits: Limits) -> Result<Robot> {
        let l = limits;
        check_range("robot.v_min", l.v_min, -1e12, 1e12)?;
        check_range("robot.v_max", l.v_max, -1e12, 1e12)?;
        if l.v_max <= l.v_min {
            return Err(invalid(
                "robot.v_max",
                l.v_max,
                &format!("must be greater than robot.v_min = {}", l.v_min),
            ));
        }
        check_range("robot.omega_max", l.omega_max, 0.0, 1e12)?;
        check_positive("robot.a_v", l.a_v)?;
        check_range("robot.a_omega", l.a_omega, 0.0, 1e12)?;
        check_positive("robot.dt", l.dt)?;
        let (shape, bounding_radius) = match &footprint {
            Footprint::Disk { radius } => {
                let r = check_size("robot.footprint.radius", *radius)?;
                (SharedShape::ball(r), r)
            }
            Footprint::Rectangle { length, width } => {
                let hl = 0.5 * check_size("robot.footprint.length", *length)?;
                let hw = 0.5 * check_size("robot.footprint.width", *width)?;
                (SharedShape::cuboid(hl, hw), hl.hypot(hw))
            }
            Footprint::Polygon { vertices } => {
                let pts = convex_ccw("robot.footprint.vertices", vertices)?;
                let shape = SharedShape::convex_polyline(pts.clone()).ok_or_else(|| {
                    invalid(
                        "robot.footprint.vertices",
                        format!("{vertices:?}"),
                        "is degenerate",
                    )
                })?;
                let r = pts.iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
                (shape, r)
            }
        };
        let inscribed_radius = inscribed_radius(&footprint);
        Ok(Robot {
            limits,
            model: Model::Unicycle(Unicycle { limits }),
            footprint,
            shape,
            bounding_radius,
            inscribed_radius,
            trailer: None,
        })
    }

    /// The parry shape of the footprint in the body frame.
    pub fn shape(&self) -> &SharedShape {
        &self.shape
    }

    /// Distance from the robot origin to the farthest footprint point.
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }

    /// Radius of the largest disk about the robot origin inside the footprint (0 when
    /// the origin is outside it): where the origin cannot be this close to an
    /// obstacle, no pose fits.
    pub fn inscribed_radius(&self) -> f64 {
        self.inscribed_radius
    }

    /// The same robot moving by `model`, whose parameters are checked here.
    pub fn with_model(mut self, model: Model) -> Result<Robot> {
        model.check(&self.limits)?;
        self.model = model;
        Ok(self)
    }

    /// The same car towing a trailer on `hitch` whose body is `footprint` about the
    /// trailer's axle (x toward the hitch).
    pub fn with_trailer(self, hitch: Hitch, footprint: Footprint) -> Result<Robot> {
        let Model::Bicycle(car) = self.model else {
            return Err(invalid(
                "robot.trailer",
                self.model.name(),
                "needs a car (model bicycle) to tow it",
            ));
        };
        hitch.check()?;
        let body = Robot::new(footprint, self.limits).map_err(|e| {
            invalid(
                "robot.trailer.footprint",
                e.to_string(),
                "must be a valid footprint",
            )
        })?;
        let mut robot = self.with_model(Model::Trailer(Trailer { car, hitch }))?;
        robot.trailer = Some(Arc::new(TrailerBody { hitch, body }));
        Ok(robot)
    }

    /// The farthest any part of the robot (its trailer too) lies from its reference point.
    pub fn reach(&self) -> f64 {
        match &self.trailer {
            Some(t) => self.bounding_radius.max(t.reach()),
            None => self.bounding_radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fine forward-Euler integration of the unicycle as the reference.
    fn integrate(s: &State, v: f64, w: f64, t: f64) -> State {
        let n = 200_000;
        let h = t / n as f64;
        let (mut x, mut y, mut th) = (s.x, s.y, s.theta);
        for _ in 0..n {
            // midpoint rule: second order, plenty at this step count
            let tm = th + 0.5 * w * h;
            x += v * tm.cos() * h;
            y += v * tm.sin() * h;
            th += w * h;
        }
        State::new(x, y, wrap_angle(th), v, w)
    }

    #[test]
    fn arc_matches_fine_integration() {
        let s = State::new(3.0, -2.0, 0.7, 0.0, 0.0);
        for &(v, w, t) in &[
            (5.0, 0.0, 0.5),
            (5.0, 1.3, 0.5),
            (-2.0, -0.9, 1.0),
            (8.0, 1e-7, 0.5),
            (0.0, 2.0, 0.5),
        ] {
            let a = propagate(&s, v, w, t);
            let b = integrate(&s, v, w, t);
            assert!((a.x - b.x).abs() < 1e-8, "x {a:?} {b:?}");
            assert!((a.y - b.y).abs() < 1e-8, "y {a:?} {b:?}");
            assert!(wrap_angle(a.theta - b.theta).abs() < 1e-9);
        }
    }

    #[test]
    fn full_circle_returns_home() {
        let s = State::new(1.0, 1.0, 0.3, 0.0, 0.0);
        let w = 1.0;
        let e = propagate(&s, 2.0, w, 2.0 * PI / w);
        assert!((e.x - 1.0).abs() < 1e-12 && (e.y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn wrap_matches_fmod_everywhere() {
        let fmod_wrap = |a: f64| {
            let mut r = a % (2.0 * PI);
            if r > PI {
                r -= 2.0 * PI;
            } else if r <= -PI {
                r += 2.0 * PI;
            }
            r
        };
        for k in -200_000..200_000 {
            let a = k as f64 * 1.2345e-4;
            // Equal values; only the sign of a zero may differ (fmod keeps the dividend's).
            assert_eq!(wrap_angle(a), fmod_wrap(a), "{a}");
        }
        for a in [PI, -PI, 3.0 * PI, -3.0 * PI, 2.0 * PI, -2.0 * PI, 1e9, -1e9] {
            assert_eq!(wrap_angle(a), fmod_wrap(a), "{a}");
        }
    }

    #[test]
    fn wrap_is_half_open() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5 - 4.0 * PI) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn bad_limits_name_the_field() {
        let lim = Limits {
            v_min: 0.0,
            v_max: 20.0,
            omega_max: 1.5,
            a_v: -1.0,
            a_omega: 3.0,
            dt: 0.5,
        };
        let e = Robot::new(Footprint::Disk { radius: 4.0 }, lim)
            .unwrap_err()
            .to_string();
        assert!(e.contains("robot.a_v") && e.contains("-1"), "{e}");
        let lim = Limits {
            a_v: 1.0,
            dt: f64::NAN,
            ..lim
        };
        let e = Robot::new(Footprint::Disk { radius: 4.0 }, lim)
            .unwrap_err()
            .to_string();
        assert!(e.contains("robot.dt") && e.contains("NaN"), "{e}");
        let e = Robot::new(
            Footprint::Polygon {
                vertices: vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
            },
            Limits { dt: 0.5, ..lim },
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("robot.footprint.vertices"), "{e}");
    }
}

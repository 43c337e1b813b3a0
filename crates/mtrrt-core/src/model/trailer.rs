//! A car towing one trailer, hitched at the car's rear axle (the reference point).
//!
//! The trailer's axle trails the hitch by `length`; its heading beta obeys
//! beta' = (v / length)·sin(psi), psi = theta − beta the hitch angle, so over a step of
//! constant (v, omega) psi' = omega − (v / length)·sin(psi). That is a Riccati equation
//! in tan(psi/2), linear in (sin(psi/2), cos(psi/2)): one step is a 2×2 matrix
//! exponential, exact, with no division by v. Within a step psi is monotone.

use super::{Bicycle, ControlWindow, Propagator};
use crate::error::{check_positive, check_range, invalid, Result};
use crate::robot::{propagate, wrap_angle, Robot, State};
use crate::trig::sin_cos;
use crate::world::{World, CONTACT_EPS};
use std::f64::consts::PI;

/// How the trailer hangs on the car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hitch {
    /// From the hitch (the car's rear axle) to the trailer's axle.
    pub length: f64,
    /// The largest |hitch angle| allowed, in radians: beyond it the two jack-knife.
    pub jackknife: f64,
}

impl Hitch {
    pub fn check(&self) -> Result<()> {
        check_positive("robot.trailer.hitch", self.length)?;
        if self.length > crate::polygon::MAX_COORDINATE {
            return Err(invalid(
                "robot.trailer.hitch",
                self.length,
                "must be at most the largest coordinate",
            ));
        }
        check_range("robot.trailer.jackknife", self.jackknife, 0.0, PI)?;
        if self.jackknife == 0.0 {
            return Err(invalid(
                "robot.trailer.jackknife",
                0.0,
                "must be > 0: the trailer must be able to turn",
            ));
        }
        Ok(())
    }

    /// The hitch angle after holding (v, omega) for `t` from hitch angle `psi`.
    pub fn angle_after(&self, psi: f64, v: f64, omega: f64, t: f64) -> f64 {
        // (p, q) = (sin, cos)(psi/2) evolves by exp(M), M = [[-a, b], [-b, a]],
        // a = v·t/(2·length), b = omega·t/2; M² = (a² − b²)·I.
        let a = 0.5 * v * t / self.length;
        let b = 0.5 * omega * t;
        let k2 = a * a - b * b;
        let (c, s) = even_odd(k2);
        let (p0, q0) = sin_cos(0.5 * psi);
        let p = c * p0 + s * (-a * p0 + b * q0);
        let q = c * q0 + s * (-b * p0 + a * q0);
        wrap_angle(2.0 * p.atan2(q))
    }

    /// True when the hitch angle stays within the jack-knife limit over the step from
    /// `from` holding (v, omega) for `t`: psi is monotone within a step, and samples
    /// closer than a radian of turn cannot skip a wrap-around.
    pub fn holds(&self, from: &State, v: f64, omega: f64, t: f64) -> bool {
        let psi0 = wrap_angle(from.theta - from.trailer);
        let rate = omega.abs() + v.abs() / self.length; // |psi'| at most this
        let n = (rate * t).ceil().clamp(1.0, 1e4) as usize;
        psi0.abs() <= self.jackknife
            && (1..=n).all(|k| {
                let tk = t * k as f64 / n as f64;
                self.angle_after(psi0, v, omega, tk).abs() <= self.jackknife
            })
    }
}

/// (cosh √x, sinh √x / √x) for x ≥ 0, (cos √−x, sin √−x / √−x) below: the even and odd
/// parts of exp of a matrix whose square is x·I, without a division near x = 0.
fn even_odd(x: f64) -> (f64, f64) {
    if x.abs() < 1e-6 {
        return (1.0 + x / 2.0 + x * x / 24.0, 1.0 + x / 6.0 + x * x / 120.0);
    }
    if x > 0.0 {
        let k = x.sqrt();
        (k.cosh(), k.sinh() / k)
    } else {
        let k = (-x).sqrt();
        (k.cos(), k.sin() / k)
    }
}

/// A car and its trailer: the car's controls and limits, and the trailer's heading
/// carried in the state (`State::trailer`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trailer {
    pub car: Bicycle,
    pub hitch: Hitch,
}

impl Trailer {
    /// The car's limits, and the hitch angle within the jack-knife limit.
    pub fn admits(&self, s: &State) -> bool {
        self.car.admits(s) && wrap_angle(s.theta - s.trailer).abs() <= self.hitch.jackknife
    }
}

impl Propagator for Trailer {
    #[inline]
    fn dt(&self) -> f64 {
        self.car.dt()
    }

    #[inline]
    fn window(&self, s: &State) -> ControlWindow {
        self.car.window(s)
    }

    #[inline]
    fn propagate(&self, s: &State, v: f64, phi: f64) -> State {
        let e = self.car.propagate(s, v, phi);
        let psi = self
            .hitch
            .angle_after(wrap_angle(s.theta - s.trailer), v, e.omega, self.dt());
        State {
            trailer: wrap_angle(e.theta - psi),
            ..e
        }
    }

    #[inline]
    fn holding(&self, pose: &State, v: f64, phi: f64) -> State {
        State {
            trailer: pose.trailer,
            ..self.car.holding(pose, v, phi)
        }
    }

    fn turn_name(&self) -> &'static str {
        self.car.turn_name()
    }

    #[inline]
    fn held(&self, s: &State) -> [f64; 2] {
        self.car.held(s)
    }

    fn max_speed(&self) -> f64 {
        self.car.max_speed()
    }

    fn agility(&self) -> f64 {
        self.car.agility()
    }

    fn speed_limit(&self, curvature: f64) -> f64 {
        self.car.speed_limit(curvature)
    }

    fn acceleration(&self) -> f64 {
        self.car.acceleration()
    }

    fn stopping_distance(&self, s: &State) -> f64 {
        self.car.stopping_distance(s)
    }

    fn may_stand_still(&self, s: &State) -> bool {
        self.car.may_stand_still(s)
    }
}

/// The trailer's body: a footprint about the trailer's axle, x pointing to the hitch.
/// Collisions between car and trailer are left to the jack-knife limit.
#[derive(Debug, Clone)]
pub struct TrailerBody {
    pub hitch: Hitch,
    /// A robot only for its footprint (limits unused).
    pub body: Robot,
}

impl TrailerBody {
    /// The trailer's axle pose when the car is at `s`.
    #[inline]
    pub fn pose(&self, s: &State) -> State {
        let (sb, cb) = sin_cos(s.trailer);
        State::new(
            s.x - self.hitch.length * cb,
            s.y - self.hitch.length * sb,
            s.trailer,
            0.0,
            0.0,
        )
    }

    /// The farthest any trailer point lies from the hitch.
    pub fn reach(&self) -> f64 {
        self.hitch.length + self.body.bounding_radius()
    }

    /// True when the trailer fits at `s` within the jack-knife limit.
    pub fn pose_free(&self, world: &World, s: &State) -> bool {
        wrap_angle(s.theta - s.trailer).abs() <= self.hitch.jackknife
            && world.pose_free(&self.body, &self.pose(s))
    }

    /// True when holding `to`'s (v, omega) for `dt` from `from` keeps the trailer free
    /// and within the jack-knife limit. Conservative advancement: the trailer's axle
    /// moves at |v·cos psi| ≤ |v| and it turns at |beta'| ≤ |v| / length, so no trailer
    /// point moves faster than |v|·(1 + R / length), R its footprint's bounding radius.
    pub fn sweep_free(&self, world: &World, from: &State, to: &State, dt: f64) -> bool {
        let (v, omega) = (to.v, to.omega);
        if !self.hitch.holds(from, v, omega, dt) || !self.pose_free(world, to) {
            return false;
        }
        let radius = self.body.bounding_radius();
        let speed = v.abs() * (1.0 + radius / self.hitch.length);
        if speed == 0.0 {
            return self.pose_free(world, from);
        }
        let psi0 = wrap_angle(from.theta - from.trailer);
        let mut t = 0.0;
        for _ in 0..MAX_ADVANCE_STEPS {
            let car = propagate(from, v, omega, t);
            let psi = self.hitch.angle_after(psi0, v, omega, t);
            let at = self.pose(&State {
                trailer: car.theta - psi,
                ..car
            });
            let mut d = world.distance_bound(at.x, at.y) - radius;
            if d < world.field_spacing() {
                d = d.max(world.clearance_lower_bound(&self.body, &at));
                if d <= CONTACT_EPS {
                    return false;
                }
            }
            t += d / speed;
            if t >= dt {
                return true;
            }
        }
        false
    }
}

/// As the car's arcs: a motion needing more advancement steps than this counts as blocked.
const MAX_ADVANCE_STEPS: usize = 20_000;

#[cfg(test)]
mod tests {
    use super::*;

    const HITCH: Hitch = Hitch {
        length: 1.5,
        jackknife: 1.2,
    };

    /// psi' = omega − (v / length)·sin psi in small RK4 steps.
    fn integrate(psi: f64, v: f64, omega: f64, t: f64, length: f64) -> f64 {
        let f = |p: f64| omega - v / length * p.sin();
        let n = 10_000;
        let h = t / n as f64;
        let mut p = psi;
        for _ in 0..n {
            let k1 = f(p);
            let k2 = f(p + 0.5 * h * k1);
            let k3 = f(p + 0.5 * h * k2);
            let k4 = f(p + h * k3);
            p += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        wrap_angle(p)
    }

    #[test]
    fn one_step_of_the_hitch_angle_is_exact_forward_and_in_reverse() {
        for &(psi, v, omega, t) in &[
            (0.3, 2.0, 0.5, 0.5),     // forward, |c| < 1: psi settles
            (-0.8, 1.0, 1.5, 2.0),    // |c| > 1: psi keeps turning
            (0.2, -1.0, 0.0, 1.0),    // reversing straight: psi grows
            (0.5, 0.0, 0.7, 0.5),     // turning on the spot: psi follows omega
            (1.0, 1e-12, 1e-12, 0.5), // nearly still
            (-2.5, -3.0, -0.4, 0.5),
        ] {
            let exact = HITCH.angle_after(psi, v, omega, t);
            let reference = integrate(psi, v, omega, t, HITCH.length);
            assert!(
                wrap_angle(exact - reference).abs() < 1e-9,
                "{psi} {v} {omega} {t}: {exact} vs {reference}"
            );
        }
        // Straight ahead a straight trailer stays straight.
        assert_eq!(HITCH.angle_after(0.0, 2.0, 0.0, 3.0), 0.0);
    }

    #[test]
    fn the_jackknife_limit_holds_along_the_whole_step() {
        let s = State {
            trailer: -1.0, // psi = 1.0
            ..State::new(0.0, 0.0, 0.0, 0.0, 0.0)
        };
        assert!(HITCH.holds(&s, 1.0, 0.0, 0.5)); // forward: psi shrinks
        assert!(!HITCH.holds(&s, -1.0, 0.0, 0.5)); // reverse: it grows past 1.2
                                                   // A turn that swings psi through the limit and back out of range is caught
                                                   // although the end state lies within it.
        let wild = State::new(0.0, 0.0, 0.0, 0.0, 0.0);
        let end = HITCH.angle_after(0.0, 0.0, 4.0, 2.0 * PI / 4.0);
        assert!(end.abs() < 1e-9, "a full turn on the spot: {end}");
        assert!(!HITCH.holds(&wild, 0.0, 4.0, 2.0 * PI / 4.0));
    }

    #[test]
    fn bad_hitches_name_the_field() {
        let e = Hitch {
            length: -1.0,
            ..HITCH
        }
        .check()
        .unwrap_err()
        .to_string();
        assert!(e.contains("robot.trailer.hitch") && e.contains("-1"), "{e}");
        let e = Hitch {
            jackknife: 4.0,
            ..HITCH
        }
        .check()
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("robot.trailer.jackknife") && e.contains('4'),
            "{e}"
        );
    }
}

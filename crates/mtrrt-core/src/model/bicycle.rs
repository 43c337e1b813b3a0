//! The kinematic bicycle (a car): the reference point is the rear axle, the controls
//! are the speed v and the steering angle phi, and holding both for a step turns at
//! omega = v·tan(phi)/wheelbase — an exact arc, like the unicycle's. A step changes v
//! by at most a_v·dt and phi by at most steer_rate·dt; v_min < 0 lets the car reverse.

use super::{braking_distance, ControlWindow, Propagator};
use crate::error::{check_positive, check_range, invalid, Result};
use crate::robot::{propagate, Limits, State};

/// The steering geometry of a car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steering {
    /// Distance from the rear axle to the front axle.
    pub wheelbase: f64,
    /// Largest steering angle either way, in radians, below pi/2.
    pub steer_max: f64,
    /// Fastest change of the steering angle, in radians per second. A first-order car
    /// gives 2·steer_max/dt: any angle next step.
    pub steer_rate: f64,
}

/// Steering angles at most this (rad, about 86°): tan stays below 15.
pub const STEER_LIMIT: f64 = 1.5;

impl Steering {
    pub fn check(&self, limits: &Limits) -> Result<()> {
        check_positive("robot.wheelbase", self.wheelbase)?;
        if self.wheelbase > crate::polygon::MAX_COORDINATE {
            return Err(invalid(
                "robot.wheelbase",
                self.wheelbase,
                "must be at most the largest coordinate",
            ));
        }
        check_range("robot.steer_max", self.steer_max, 0.0, STEER_LIMIT)?;
        if self.steer_max == 0.0 {
            return Err(invalid(
                "robot.steer_max",
                0.0,
                "must be > 0: the car must turn",
            ));
        }
        check_positive("robot.steer_rate", self.steer_rate)?;
        check_positive("robot.dt", limits.dt)?;
        Ok(())
    }
}

/// A car: the robot's speed limits and a steering geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bicycle {
    pub limits: Limits,
    pub steering: Steering,
}

impl Bicycle {
    /// The turn rate of speed `v` at steering angle `phi`.
    #[inline]
    pub fn turn_rate(&self, v: f64, phi: f64) -> f64 {
        v * phi.tan() / self.steering.wheelbase
    }

    /// The largest |omega| the car reaches: full speed at full lock.
    pub fn omega_max(&self) -> f64 {
        self.turn_rate(self.max_speed(), self.steering.steer_max)
    }

    /// True when `s` is within the speed and steering limits and its turn rate is the
    /// one its speed and steering angle give.
    pub fn admits(&self, s: &State) -> bool {
        let l = &self.limits;
        let omega = self.turn_rate(s.v, s.steer);
        s.v >= l.v_min
            && s.v <= l.v_max
            && s.steer.abs() <= self.steering.steer_max
            && (s.omega - omega).abs() <= 1e-9 * (1.0 + omega.abs())
    }
}

impl Propagator for Bicycle {
    #[inline]
    fn dt(&self) -> f64 {
        self.limits.dt
    }

    #[inline]
    fn window(&self, s: &State) -> ControlWindow {
        let l = &self.limits;
        let g = &self.steering;
        let dv = l.a_v * l.dt;
        let dphi = g.steer_rate * l.dt;
        let v_lo = (s.v - dv).max(l.v_min);
        let v_hi = (s.v + dv).min(l.v_max);
        let p_lo = (s.steer - dphi).max(-g.steer_max);
        let p_hi = (s.steer + dphi).min(g.steer_max);
        // A state outside the limits still gets a non-empty window, nearest the limits.
        ControlWindow {
            v: [v_lo.min(v_hi), v_hi.max(v_lo)],
            turn: [p_lo.min(p_hi), p_hi.max(p_lo)],
        }
    }

    #[inline]
    fn propagate(&self, s: &State, v: f64, phi: f64) -> State {
        let e = propagate(s, v, self.turn_rate(v, phi), self.limits.dt);
        State { steer: phi, ..e }
    }

    #[inline]
    fn holding(&self, pose: &State, v: f64, phi: f64) -> State {
        State {
            steer: phi,
            ..State::new(pose.x, pose.y, pose.theta, v, self.turn_rate(v, phi))
        }
    }

    fn turn_name(&self) -> &'static str {
        "steering angle"
    }

    #[inline]
    fn held(&self, s: &State) -> [f64; 2] {
        [s.v, s.steer]
    }

    fn max_speed(&self) -> f64 {
        self.limits.v_max.abs().max(self.limits.v_min.abs())
    }

    fn agility(&self) -> f64 {
        let l = &self.limits;
        let g = &self.steering;
        let share = |change: f64, range: f64| if range > 0.0 { change / range } else { 1.0 };
        share(2.0 * l.a_v * l.dt, l.v_max - l.v_min)
            .min(share(2.0 * g.steer_rate * l.dt, 2.0 * g.steer_max))
            .clamp(0.0, 1.0)
    }

    #[inline]
    fn acceleration(&self) -> f64 {
        self.limits.a_v
    }

    #[inline]
    fn stopping_distance(&self, s: &State) -> f64 {
        let l = &self.limits;
        if l.v_min > 0.0 || l.v_max < 0.0 {
            return f64::INFINITY; // never at rest
        }
        braking_distance(s.v, l.a_v * l.dt, l.dt)
    }

    /// A car at rest stands still whatever its steering angle.
    fn may_stand_still(&self, s: &State) -> bool {
        let w = self.window(s);
        w.v[0] <= 0.0 && w.v[1] >= 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CAR: Bicycle = Bicycle {
        limits: Limits {
            v_min: -1.0,
            v_max: 2.0,
            omega_max: 2.0,
            a_v: 1.0,
            a_omega: 0.0,
            dt: 0.2,
        },
        steering: Steering {
            wheelbase: 0.5,
            steer_max: 0.6,
            steer_rate: 1.0,
        },
    };

    /// The bicycle integrated in small midpoint steps: rear axle (x, y), heading theta.
    fn integrate(s: &State, v: f64, phi: f64, t: f64, wheelbase: f64) -> (f64, f64, f64) {
        let n = 100_000;
        let h = t / n as f64;
        let (mut x, mut y, mut th) = (s.x, s.y, s.theta);
        for _ in 0..n {
            let dth = v * phi.tan() / wheelbase * h;
            let mid = th + 0.5 * dth;
            x += v * mid.cos() * h;
            y += v * mid.sin() * h;
            th += dth;
        }
        (x, y, crate::robot::wrap_angle(th))
    }

    #[test]
    fn one_step_is_the_exact_motion_forward_and_in_reverse() {
        let s = State::new(1.0, -2.0, 2.5, 0.5, 0.0);
        for &(v, phi) in &[
            (1.5, 0.4),
            (-0.8, -0.6),
            (2.0, 0.0),
            (-1.0, 1e-9),
            (0.0, 0.5),
        ] {
            let e = CAR.propagate(&s, v, phi);
            let (x, y, th) = integrate(&s, v, phi, CAR.limits.dt, CAR.steering.wheelbase);
            assert!((e.x - x).abs() < 1e-9 && (e.y - y).abs() < 1e-9, "{e:?}");
            assert!(crate::robot::wrap_angle(e.theta - th).abs() < 1e-9);
            assert_eq!((e.v, e.steer), (v, phi));
            assert!(CAR.admits(&e), "{e:?}");
        }
    }

    #[test]
    fn the_window_limits_speed_and_steering_changes() {
        let s = CAR.propagate(&State::new(0.0, 0.0, 0.0, 0.0, 0.0), 1.9, 0.5);
        let w = CAR.window(&s);
        assert!((w.v[0] - 1.7).abs() < 1e-12 && w.v[1] == 2.0, "{w:?}");
        assert!((w.turn[0] - 0.3).abs() < 1e-12 && w.turn[1] == 0.6, "{w:?}");
        assert_eq!(CAR.held(&s), [1.9, 0.5]);
        // The car turns no tighter than its wheelbase and steering allow.
        let r = 1.0 / (0.6f64.tan() / 0.5);
        let e = CAR.propagate(&s, 2.0, 0.6);
        assert!((e.v / e.omega - r).abs() < 1e-12);
        // At rest it stands still with the wheels turned; it may not stand at v_min > 0.
        assert!(CAR.may_stand_still(&State {
            v: 0.0,
            omega: 0.0,
            ..s
        }));
        let rolling = Bicycle {
            limits: Limits {
                v_min: 0.5,
                ..CAR.limits
            },
            ..CAR
        };
        assert!(!rolling.may_stand_still(&State {
            v: 0.5,
            omega: 0.0,
            ..s
        }));
    }

    #[test]
    fn bad_steering_names_the_field() {
        let bad = |g: Steering| g.check(&CAR.limits).unwrap_err().to_string();
        let e = bad(Steering {
            wheelbase: 0.0,
            ..CAR.steering
        });
        assert!(e.contains("robot.wheelbase") && e.contains('0'), "{e}");
        let e = bad(Steering {
            steer_max: 1.6,
            ..CAR.steering
        });
        assert!(e.contains("robot.steer_max") && e.contains("1.6"), "{e}");
        let e = bad(Steering {
            steer_rate: f64::NAN,
            ..CAR.steering
        });
        assert!(e.contains("robot.steer_rate") && e.contains("NaN"), "{e}");
    }
}

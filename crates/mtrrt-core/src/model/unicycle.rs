//! The paper's unicycle (differential drive): controls (v, omega), each changing by at
//! most its acceleration times dt a step.

use super::{braking_distance, ControlWindow, Propagator};
use crate::robot::{propagate, Limits, State, Turn};

/// The paper's unicycle: v and omega change by at most a_v·dt and a_omega·dt a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unicycle {
    pub limits: Limits,
}

impl Unicycle {
    /// True when (v, omega) of `s` lie inside the velocity limits.
    pub fn admits(&self, s: &State) -> bool {
        let l = &self.limits;
        s.v >= l.v_min && s.v <= l.v_max && s.omega.abs() <= l.omega_max
    }
}

impl Propagator for Unicycle {
    #[inline]
    fn dt(&self) -> f64 {
        self.limits.dt
    }

    #[inline]
    fn window(&self, s: &State) -> ControlWindow {
        let l = &self.limits;
        let dv = l.a_v * l.dt;
        let dw = l.a_omega * l.dt;
        let v_lo = (s.v - dv).max(l.v_min);
        let v_hi = (s.v + dv).min(l.v_max);
        let w_lo = (s.omega - dw).max(-l.omega_max);
        let w_hi = (s.omega + dw).min(l.omega_max);
        // A state outside the limits still gets a non-empty window, nearest the limits.
        ControlWindow {
            v: [v_lo.min(v_hi), v_hi.max(v_lo)],
            turn: [w_lo.min(w_hi), w_hi.max(w_lo)],
        }
    }

    #[inline]
    fn propagate(&self, s: &State, v: f64, omega: f64) -> State {
        propagate(s, v, omega, self.limits.dt)
    }

    #[inline]
    fn successors(
        &self,
        s: &State,
        [cos_t, sin_t]: [f64; 2],
        omega: f64,
        vs: &[f64],
        mut f: impl FnMut(&State, [f64; 2]),
    ) {
        // One sin_cos per omega column, shared by its candidates.
        let turn = Turn::new(cos_t, sin_t, omega, self.limits.dt);
        let theta = crate::robot::wrap_angle(s.theta + omega * self.limits.dt);
        for &v in vs {
            let (ox, oy) = turn.offset(v);
            let e = State::new(s.x + ox, s.y + oy, theta, v, omega);
            f(&e, [turn.end_cos, turn.end_sin]);
        }
    }

    fn max_speed(&self) -> f64 {
        self.limits.v_max.abs().max(self.limits.v_min.abs())
    }

    fn agility(&self) -> f64 {
        let l = &self.limits;
        let share = |change: f64, range: f64| if range > 0.0 { change / range } else { 1.0 };
        share(2.0 * l.a_v * l.dt, l.v_max - l.v_min)
            .min(share(2.0 * l.a_omega * l.dt, 2.0 * l.omega_max))
            .clamp(0.0, 1.0)
    }

    #[inline]
    fn speed_limit(&self, curvature: f64) -> f64 {
        let turn = curvature.abs() * self.max_speed();
        if turn > self.limits.omega_max {
            self.limits.omega_max / curvature.abs()
        } else {
            self.max_speed()
        }
    }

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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::BUNDLED_LIMITS;

    #[test]
    fn window_clips_to_limits() {
        let m = Unicycle {
            limits: BUNDLED_LIMITS,
        };
        let w = m.window(&State::new(0.0, 0.0, 0.0, 5.0, 1.0));
        assert_eq!(w.v, [0.0, 15.0]);
        assert_eq!(w.turn, [-0.5, 1.5]);
    }

    #[test]
    fn agility_is_the_least_share_of_a_control_range_one_step_spans() {
        let m = |limits| Unicycle { limits };
        // The bundled robot's window spans its whole speed and turn-rate ranges.
        assert_eq!(m(BUNDLED_LIMITS).agility(), 1.0);
        // Tight accelerations: 2·0.25·0.1 of a 1.0 speed range, of a 1.0 turn-rate range.
        assert!((m(crate::robot::TIGHT_LIMITS).agility() - 0.05).abs() < 1e-12);
        // The turn rate alone binds; a robot that cannot turn leaves the speed to decide.
        let slow_turns = Limits {
            a_omega: 0.3,
            ..BUNDLED_LIMITS
        };
        assert!((m(slow_turns).agility() - 0.1).abs() < 1e-12);
        let straight = Limits {
            omega_max: 0.0,
            a_v: 5.0,
            ..BUNDLED_LIMITS
        };
        assert!((m(straight).agility() - 0.25).abs() < 1e-12);
    }

    #[test]
    fn shared_turn_successors_equal_propagate() {
        let m = Unicycle {
            limits: BUNDLED_LIMITS,
        };
        let s = State::new(3.0, 4.0, 2.9, 7.0, 0.4);
        let vs = [0.0, 3.0, 9.5, 17.0];
        let mut k = 0;
        let (sin_t, cos_t) = s.theta.sin_cos();
        m.successors(&s, [cos_t, sin_t], -0.7, &vs, |e, [c, sn]| {
            let want = m.propagate(&s, vs[k], -0.7);
            assert!((e.x - want.x).abs() < 1e-12 && (e.y - want.y).abs() < 1e-12);
            assert_eq!(e.theta, want.theta);
            assert!((c - want.theta.cos()).abs() < 1e-12 && (sn - want.theta.sin()).abs() < 1e-12);
            k += 1;
        });
        assert_eq!(k, vs.len());
    }
}

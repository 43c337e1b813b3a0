//! The time-parameterisation of a reference polyline (the path–velocity decomposition
//! of TOPP-style retimers): the fastest speed at each point that the model can turn at
//! the point's curvature, reachable from the start's speed and able to brake to the
//! goal's, by a forward and a backward pass under the model's acceleration. A pursuit
//! of the reference then draws its controls below that speed (`Capped`).

use crate::model::{ControlWindow, Propagator};
use crate::robot::{wrap_angle, State};

/// The speed cap at each point of `reference`: see the module doc. The curvature at a
/// point is the turn between the chords to the points `window` behind and ahead of it,
/// over the arc between those (a pursuit cuts corners by about its lookahead, so that is
/// the window). `v_start` is the speed at the first point, and `end` = (i, v) caps the
/// speed from point i on (where the goal region begins).
pub fn speed_profile<P: Propagator>(
    model: &P,
    reference: &[[f64; 2]],
    window: f64,
    v_start: f64,
    end: (usize, f64),
) -> Vec<f64> {
    let n = reference.len();
    let gap = |a: [f64; 2], b: [f64; 2]| (b[0] - a[0]).hypot(b[1] - a[1]);
    let mut arc = Vec::with_capacity(n);
    let mut along = 0.0;
    for (i, &p) in reference.iter().enumerate() {
        if i > 0 {
            along += gap(reference[i - 1], p);
        }
        arc.push(along);
    }
    let direction = |a: [f64; 2], b: [f64; 2]| (b[1] - a[1]).atan2(b[0] - a[0]);
    // back: the last point at least `window` behind; ahead: the first at least ahead.
    let (mut back, mut ahead) = (0, 0);
    let mut caps: Vec<f64> = (0..n)
        .map(|i| {
            while back + 1 < i && arc[i] - arc[back + 1] >= window {
                back += 1;
            }
            ahead = ahead.max(i);
            while ahead + 1 < n && arc[ahead] - arc[i] < window {
                ahead += 1;
            }
            let (from, to) = (back, ahead);
            if from == i || to == i || arc[to] <= arc[from] {
                return model.max_speed();
            }
            let turn = wrap_angle(
                direction(reference[i], reference[to]) - direction(reference[from], reference[i]),
            );
            model.speed_limit(2.0 * turn.abs() / (arc[to] - arc[from]))
        })
        .collect();
    let accel = model.acceleration();
    if let Some(first) = caps.first_mut() {
        *first = first.min(v_start.abs());
    }
    for cap in caps.iter_mut().skip(end.0) {
        *cap = cap.min(end.1.abs());
    }
    for i in 1..n {
        let reach = (caps[i - 1].powi(2) + 2.0 * accel * (arc[i] - arc[i - 1])).sqrt();
        caps[i] = caps[i].min(reach);
    }
    for i in (0..n.saturating_sub(1)).rev() {
        let reach = (caps[i + 1].powi(2) + 2.0 * accel * (arc[i + 1] - arc[i])).sqrt();
        caps[i] = caps[i].min(reach);
    }
    caps
}

/// `model` with |v| at most `cap`: its windows' speeds clamped to the cap, or to the
/// slowest speed a window reaches when one step cannot brake that far.
pub(super) struct Capped<'a, P> {
    pub model: &'a P,
    pub cap: f64,
}

impl<P: Propagator> Propagator for Capped<'_, P> {
    #[inline]
    fn dt(&self) -> f64 {
        self.model.dt()
    }

    #[inline]
    fn window(&self, s: &State) -> ControlWindow {
        let w = self.model.window(s);
        let lo = w.v[0].max(-self.cap).min(w.v[1]);
        let hi = w.v[1].min(self.cap).max(lo);
        ControlWindow {
            v: [lo, hi],
            turn: w.turn,
        }
    }

    #[inline]
    fn propagate(&self, s: &State, v: f64, turn: f64) -> State {
        self.model.propagate(s, v, turn)
    }

    #[inline]
    fn holding(&self, pose: &State, v: f64, turn: f64) -> State {
        self.model.holding(pose, v, turn)
    }

    fn turn_name(&self) -> &'static str {
        self.model.turn_name()
    }

    #[inline]
    fn held(&self, s: &State) -> [f64; 2] {
        self.model.held(s)
    }

    #[inline]
    fn successors(
        &self,
        s: &State,
        heading: [f64; 2],
        turn: f64,
        vs: &[f64],
        f: impl FnMut(&State, [f64; 2]),
    ) {
        self.model.successors(s, heading, turn, vs, f);
    }

    fn max_speed(&self) -> f64 {
        self.model.max_speed()
    }

    fn agility(&self) -> f64 {
        self.model.agility()
    }

    fn stopping_distance(&self, s: &State) -> f64 {
        self.model.stopping_distance(s)
    }

    fn speed_limit(&self, curvature: f64) -> f64 {
        self.model.speed_limit(curvature)
    }

    fn acceleration(&self) -> f64 {
        self.model.acceleration()
    }

    fn may_stand_still(&self, s: &State) -> bool {
        self.model.may_stand_still(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Unicycle;
    use crate::robot::TIGHT_LIMITS;

    /// An L: 2 m east, then 2 m north, points 0.02 m apart.
    fn corner() -> Vec<[f64; 2]> {
        let mut p: Vec<[f64; 2]> = (0..=100).map(|k| [0.02 * f64::from(k), 0.0]).collect();
        p.extend((1..=100).map(|k| [2.0, 0.02 * f64::from(k)]));
        p
    }

    #[test]
    fn the_profile_accelerates_slows_for_the_corner_and_brakes_to_the_end() {
        let model = Unicycle {
            limits: TIGHT_LIMITS,
        };
        let p = corner();
        let caps = speed_profile(&model, &p, 0.1, 0.0, (p.len() - 1, 0.0));
        let (a, v_max, w_max) = (TIGHT_LIMITS.a_v, TIGHT_LIMITS.v_max, TIGHT_LIMITS.omega_max);
        assert_eq!(caps[0], 0.0);
        assert_eq!(*caps.last().unwrap(), 0.0);
        // Within v_max, and within what accelerating and braking at a_v reach.
        for (i, &v) in caps.iter().enumerate() {
            let s = 0.02 * i as f64;
            assert!(v <= v_max + 1e-12);
            assert!(v <= (2.0 * a * s).sqrt() + 1e-9 && v <= (2.0 * a * (4.0 - s)).sqrt() + 1e-9);
        }
        // At the corner a quarter turn over the 0.2 m window (one point more where the
        // window falls between points): 2·(pi/2)/0.2 = 15.7 per m, so 0.5 / 15.7 m/s.
        let at_corner = caps[100];
        let expected = w_max / (std::f64::consts::PI / 0.2);
        assert!(
            at_corner >= expected - 1e-9 && at_corner <= 1.1 * expected,
            "{at_corner}"
        );
        // Half way down a straight leg, far from the corner's braking, it is faster.
        assert!(caps[40] > 5.0 * at_corner);
        // Speeds change by no more than a_v allows between neighbours.
        for w in caps.windows(2) {
            assert!((w[1] * w[1] - w[0] * w[0]).abs() <= 2.0 * a * 0.02 + 1e-9);
        }
    }

    #[test]
    fn a_capped_window_keeps_within_the_cap_or_brakes_its_hardest() {
        let model = Unicycle {
            limits: TIGHT_LIMITS,
        };
        let capped = Capped {
            model: &model,
            cap: 0.2,
        };
        let slow = State::new(0.0, 0.0, 0.0, 0.1, 0.0);
        let w = capped.window(&slow).v;
        assert!((w[0] - 0.075).abs() < 1e-12 && (w[1] - 0.125).abs() < 1e-12);
        let at_cap = State { v: 0.19, ..slow };
        assert_eq!(capped.window(&at_cap).v[1], 0.2);
        // Too fast to reach the cap in one step: the hardest braking only.
        let fast = State { v: 0.4, ..slow };
        let w = capped.window(&fast);
        assert!((w.v[0] - 0.375).abs() < 1e-12 && w.v[0] == w.v[1]);
        assert_eq!(capped.window(&fast).turn, model.window(&fast).turn);
    }
}

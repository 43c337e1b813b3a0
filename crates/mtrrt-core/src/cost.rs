//! What a path costs: its duration, its length and its control effort, and the
//! objective that weighs them (SST's cost-to-come, the smoother's acceptance, every
//! result's report).

use crate::robot::State;

/// The cost a planner improves and the smoother never worsens.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// Time to drive the path, Σ dt over its edges.
    Duration,
    /// Arc length Σ |v|·dt (the paper's metric).
    Length,
}

/// An objective plus `effort_weight` × control effort.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    pub objective: Objective,
    pub effort_weight: f64,
}

impl Default for Cost {
    fn default() -> Self {
        Cost {
            objective: Objective::Duration,
            effort_weight: 0.0,
        }
    }
}

/// A path's three measures.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measures {
    /// Seconds to drive it.
    pub duration: f64,
    /// Arc length in map units.
    pub length: f64,
    /// ∫ (a² + α²) dt of its piecewise-constant accelerations: each edge changes (v, ω)
    /// by (Δv, Δω) over its dt, so it adds (Δv² + Δω²) / dt.
    pub effort: f64,
}

/// The effort of the edge from `a` into `b`, one step of `dt`.
#[inline]
fn edge_effort(a: &State, b: &State, dt: f64) -> f64 {
    let (dv, dw) = (b.v - a.v, b.omega - a.omega);
    (dv * dv + dw * dw) / dt
}

/// The measures of a path of one-step edges (each state after the first holds the
/// control of the edge into it).
pub fn measure(path: &[State], dt: f64) -> Measures {
    path.windows(2).fold(Measures::default(), |m, w| Measures {
        duration: m.duration + dt,
        length: m.length + w[1].v.abs() * dt,
        effort: m.effort + edge_effort(&w[0], &w[1], dt),
    })
}

impl Cost {
    /// The cost of measures `m`.
    #[inline]
    pub fn of(&self, m: &Measures) -> f64 {
        let base = match self.objective {
            Objective::Duration => m.duration,
            Objective::Length => m.length,
        };
        base + self.effort_weight * m.effort
    }

    /// The cost of the one-step edge from `a` into `b`.
    #[inline]
    pub fn edge(&self, a: &State, b: &State, dt: f64) -> f64 {
        let base = match self.objective {
            Objective::Duration => dt,
            Objective::Length => b.v.abs() * dt,
        };
        base + self.effort_weight * edge_effort(a, b, dt)
    }

    /// The cost of `chain`, one-step edges from `from`.
    pub fn chain(&self, from: &State, chain: &[State], dt: f64) -> f64 {
        let mut before = from;
        let mut cost = 0.0;
        for s in chain {
            cost += self.edge(before, s, dt);
            before = s;
        }
        cost
    }

    /// The cost of the path `path`.
    pub fn of_path(&self, path: &[State], dt: f64) -> f64 {
        self.of(&measure(path, dt))
    }

    /// A lower bound of the cost of covering `distance` at speeds up to `max_speed`.
    #[inline]
    pub fn lower_bound(&self, distance: f64, max_speed: f64) -> f64 {
        match self.objective {
            Objective::Duration if max_speed > 0.0 => distance / max_speed,
            Objective::Duration => 0.0,
            Objective::Length => distance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measures_add_up_edge_by_edge() {
        // Accelerate 0 -> 2 -> 2 -> 1 while turning 0 -> 0.5 -> 0 -> 0, dt 0.5.
        let path = [
            State::new(0.0, 0.0, 0.0, 0.0, 0.0),
            State::new(1.0, 0.0, 0.0, 2.0, 0.5),
            State::new(2.0, 0.0, 0.0, 2.0, 0.0),
            State::new(2.5, 0.0, 0.0, -1.0, 0.0),
        ];
        let m = measure(&path, 0.5);
        assert_eq!(m.duration, 1.5);
        assert_eq!(m.length, 2.5);
        let effort = (4.0 + 0.25) / 0.5 + 0.25 / 0.5 + 9.0 / 0.5;
        assert!((m.effort - effort).abs() < 1e-12);
        let weighted = Cost {
            objective: Objective::Length,
            effort_weight: 0.1,
        };
        assert!((weighted.of(&m) - (2.5 + 0.1 * effort)).abs() < 1e-12);
        let by_edges: f64 = path
            .windows(2)
            .map(|w| weighted.edge(&w[0], &w[1], 0.5))
            .sum();
        assert!((by_edges - weighted.of(&m)).abs() < 1e-12);
        assert_eq!(Cost::default().of_path(&path, 0.5), 1.5);
        assert_eq!(measure(&path[..1], 0.5), Measures::default());
    }
}

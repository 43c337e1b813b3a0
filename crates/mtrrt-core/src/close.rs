//! The states closest to the goal, as OMPL's CloseSamples keeps them: a short list,
//! nearest first, from which goal-biased expansions pick. A pick pushes the picked
//! state back by 10 % of its distance, so repeated picks take turns.

/// How many states are kept (OMPL's default).
pub const CLOSE: usize = 30;

#[derive(Debug, Default, Clone)]
pub struct CloseSamples {
    samples: Vec<(f64, u32)>,
}

impl CloseSamples {
    /// Offers `node` at `distance` from the goal.
    #[inline]
    pub fn consider(&mut self, distance: f64, node: u32) {
        if self.samples.len() == CLOSE && distance >= self.samples[CLOSE - 1].0 {
            return;
        }
        let at = self.samples.partition_point(|s| s.0 <= distance);
        self.samples.insert(at, (distance, node));
        self.samples.truncate(CLOSE);
    }

    /// The closest one; its distance grows by 10 % for the next pick.
    pub fn pick(&mut self) -> Option<u32> {
        if self.samples.is_empty() {
            return None;
        }
        let (d, n) = self.samples.remove(0);
        self.consider(d * 1.1, n);
        Some(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_closest_and_takes_turns() {
        let mut c = CloseSamples::default();
        for n in 0..100u32 {
            c.consider(f64::from(100 - n), n);
        }
        assert_eq!(c.samples.len(), CLOSE);
        assert_eq!(c.pick(), Some(99)); // distance 1, now 1.1
        assert_eq!(c.pick(), Some(99)); // 1.1 < 2: still first, now 1.21
        for _ in 0..8 {
            c.pick();
        }
        assert_ne!(c.pick(), Some(99), "pushed back behind distance 2 by now");
        assert!(c.samples.windows(2).all(|w| w[0].0 <= w[1].0));
    }
}

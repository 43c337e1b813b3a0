//! Rationing of tries that often fail (a sight join, a goal steer).

/// Tries over which the recent success rate is a moving average.
const WINDOW: f64 = 64.0;

/// A share of the chances to try something that often fails: 8x its recent success rate
/// (a moving average over about `WINDOW` tries, from 1), at least 1/32, the chances taken
/// spread evenly without a random draw, so that the rest of the search is not reshuffled.
pub(super) struct TryGate {
    rate: f64,
    credit: f64,
}

impl TryGate {
    pub(super) fn new() -> Self {
        TryGate {
            rate: 1.0,
            credit: 0.0,
        }
    }

    /// Whether this chance is taken.
    pub(super) fn pays(&mut self) -> bool {
        self.credit += (8.0 * self.rate).clamp(1.0 / 32.0, 1.0);
        if self.credit >= 1.0 {
            self.credit -= 1.0;
            return true;
        }
        false
    }

    /// The outcome of a try that was taken.
    pub(super) fn record(&mut self, ok: bool) {
        self.rate += (f64::from(u8::from(ok)) - self.rate) / WINDOW;
    }
}

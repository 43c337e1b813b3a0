//! The budgets of one run: samples, nodes, wall time and the caller's cancel hook, all
//! counted from the first line of set-up.

use super::groups::Budgets;
use crate::outcome::{Stats, Status};
use std::time::{Duration, Instant};

/// Counts a run against its budgets and remembers which one ended it.
pub struct Budget<'a> {
    limits: Budgets,
    started: Instant,
    deadline: Instant,
    cancel: &'a mut dyn FnMut() -> bool,
    stopped: Option<Status>,
}

impl<'a> Budget<'a> {
    /// Starts the clock.
    pub fn new(limits: Budgets, cancel: &'a mut dyn FnMut() -> bool) -> Self {
        let started = Instant::now();
        Budget {
            limits,
            started,
            deadline: started + Duration::from_secs_f64(limits.time_limit),
            cancel,
            stopped: None,
        }
    }

    /// Time since the run began.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Why the run stopped, once a budget has ended it.
    pub fn stopped(&self) -> Option<Status> {
        self.stopped
    }

    /// Polls the clock and the cancel hook: for set-up work outside the sample loop.
    pub fn within(&mut self) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        if Instant::now() >= self.deadline {
            self.stopped = Some(Status::TimeLimit);
        } else if (self.cancel)() {
            self.stopped = Some(Status::Cancelled);
        }
        self.stopped.is_none()
    }

    /// Counts one sample in `stats`; false once any budget is spent.
    pub fn next_iteration(&mut self, stats: &mut Stats) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        if stats.iterations >= self.limits.max_iterations {
            self.stopped = Some(Status::IterationLimit);
            return false;
        }
        if stats.nodes + 1 >= self.limits.max_nodes {
            self.stopped = Some(Status::NodeLimit);
            return false;
        }
        // The clock and the cancel hook are polled every 64 samples: cheap enough
        // to be invisible, frequent enough to stop within microseconds.
        if stats.iterations.is_multiple_of(64) && !self.within() {
            return false;
        }
        stats.iterations += 1;
        true
    }

    /// Nodes left under the node budget, the root's included, for a run that holds `nodes`.
    pub fn node_room(&self, nodes: u64) -> usize {
        self.limits.max_nodes.saturating_sub(nodes + 1) as usize
    }
}

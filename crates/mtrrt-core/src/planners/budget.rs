//! The budgets of one run: samples, nodes, wall time and the caller's cancel hook, all
//! counted from the first line of set-up.

use super::groups::Budgets;
use crate::outcome::{Stats, Status};
use std::time::{Duration, Instant};

/// How often the clock and the cancel hook are read: about every `POLL_EVERY` of work,
/// whatever one unit of work costs (a parameter can make one iteration cost a thousand
/// times another), and at least every `MAX_STRIDE` units.
const POLL_EVERY: Duration = Duration::from_micros(250);
const MAX_STRIDE: u32 = 64;

/// Counts a run against its budgets and remembers which one ended it.
pub struct Budget<'a> {
    limits: Budgets,
    started: Instant,
    deadline: Instant,
    cancel: &'a mut dyn FnMut() -> bool,
    stopped: Option<Status>,
    /// Units of work (`tick`) since the last poll, the units between polls, and its time.
    ticks: u32,
    stride: u32,
    polled: Instant,
}

impl<'a> Budget<'a> {
    /// Starts the clock at `started` (now when None).
    pub fn new(
        limits: Budgets,
        started: Option<Instant>,
        cancel: &'a mut dyn FnMut() -> bool,
    ) -> Self {
        let started = started.unwrap_or_else(Instant::now);
        Budget {
            limits,
            started,
            deadline: started + Duration::from_secs_f64(limits.time_limit),
            cancel,
            stopped: None,
            ticks: 0,
            stride: 1,
            polled: started,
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

    /// Polls the clock and the cancel hook now: for set-up work outside the sample loop.
    pub fn within(&mut self) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        let now = Instant::now();
        self.polled = now;
        if now >= self.deadline {
            self.stopped = Some(Status::TimeLimit);
        } else if (self.cancel)() {
            self.stopped = Some(Status::Cancelled);
        }
        self.stopped.is_none()
    }

    /// Counts one unit of work (a sample, a step of an Extend or a motion); polls once
    /// enough work has passed that about `POLL_EVERY` may have gone by. False once a
    /// budget has ended the run.
    pub fn tick(&mut self) -> bool {
        if self.stopped.is_some() {
            return false;
        }
        self.ticks += 1;
        if self.ticks < self.stride {
            return true;
        }
        self.ticks = 0;
        // The stride follows the cost of the work: halved when the units since the last
        // poll took longer than `POLL_EVERY`, doubled when they took under a quarter.
        let took = self.polled.elapsed();
        if took > POLL_EVERY {
            self.stride = (self.stride / 2).max(1);
        } else if took < POLL_EVERY / 4 {
            self.stride = (self.stride * 2).min(MAX_STRIDE);
        }
        self.within()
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
        if !self.tick() {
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

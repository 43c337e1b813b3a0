//! Anytime improvement for the planners that stop at their first solution (RRT, B2U-RRT,
//! MT-RRT, KPIECE1) when `anytime = on`: the rest of the time budget goes to rounds of
//!
//! 1. smoothing the best path by the objective (`smooth::shortcut`, never worse), then
//! 2. a restart of the planner with a new seed, bounded by the best cost
//!    (`Search::bounded`: informed sampling and pruning by cost-to-come plus a bound of
//!    the cost to go).
//!
//! Every improvement is recorded in `cost_history`; `solution_time_s` stays the first
//! solution's time. The returned trees are the first run's. SST improves inside its own
//! loop and does not read the switch.

use super::groups::{Anytime, Budgets};
use super::{controls_of, run, Options, Search};
use crate::cost::{measure, Cost};
use crate::model::Propagator;
use crate::outcome::{Outcome, Stats, Status};
use crate::params::{ParamValue, Params};
use crate::problem::Problem;
use crate::robot::State;
use crate::smooth::{shortcut, SmoothOptions};
use crate::validity::Validity;
use std::time::{Duration, Instant};

/// The share of the time left that one round's smoothing may take, and its cap in
/// seconds: the smoother reads no cancel hook, so the cap bounds how late Ctrl-C is heard.
const SMOOTH_SHARE: f64 = 0.25;
const SMOOTH_CAP: f64 = 0.05;

/// A restart may take this many times the first solution's time, or this share of the
/// time left when that is more: a restart that cannot beat the bound ends, and the next
/// round smooths and draws again.
const RESTART_FACTOR: f64 = 4.0;
const RESTART_SHARE: f64 = 0.25;

/// Improvements smaller than this (relative) do not count.
const EPS: f64 = 1e-9;

/// True when `params` ask for anytime improvement.
pub(super) fn wanted(params: &Params) -> bool {
    params.group::<Anytime>().0
}

/// What the rounds found, for the run's extras.
#[derive(Default)]
struct Rounds {
    rounds: u64,
    by_smoothing: u64,
    by_restarts: u64,
}

/// `first`, a solved run that began at `options.started`, improved until a budget ends:
/// see the module doc.
pub(super) fn improve<P: Propagator + Copy, V: Validity + Copy>(
    problem: &Problem,
    model: P,
    valid: V,
    params: &Params,
    options: Options,
    cancel: &mut dyn FnMut() -> bool,
    first: Outcome,
) -> Outcome {
    let started = options.started.unwrap_or_else(Instant::now);
    let cost = params.group::<Cost>();
    let limits = params.group::<Budgets>();
    let deadline = started + Duration::from_secs_f64(limits.time_limit);
    let dt = model.dt();
    let first_time = first.stats.solution_time_s.unwrap_or(0.0);
    let mut best = first;
    let mut best_cost = cost.of_path(&best.path, dt);
    best.stats.cost_history.push([first_time, best_cost]);
    let floor = cost_floor(problem, &model, &cost);
    let mut found = Rounds::default();
    while best_cost > floor * (1.0 + EPS) && Instant::now() < deadline && !cancel() {
        found.rounds += 1;
        let left = deadline
            .saturating_duration_since(Instant::now())
            .as_secs_f64();
        let smooth = SmoothOptions {
            time_limit: (SMOOTH_SHARE * left).min(SMOOTH_CAP),
            seed: options.seed.wrapping_add(found.rounds),
            cost,
            ..SmoothOptions::default()
        };
        let smoothed = shortcut(&model, &valid, &problem.goal, &best.path, &smooth);
        if take_if_cheaper(&mut best, &mut best_cost, smoothed, &model, &cost, started) {
            found.by_smoothing += 1;
        }
        let used = best.stats.iterations;
        if used >= limits.max_iterations || Instant::now() >= deadline {
            break;
        }
        let elapsed = started.elapsed().as_secs_f64();
        let slice =
            (RESTART_FACTOR * first_time).max(RESTART_SHARE * (limits.time_limit - elapsed));
        let mut p = params.clone();
        p.set(
            "max_iterations",
            &ParamValue::Whole(limits.max_iterations - used),
        )
        .and_then(|()| {
            p.set(
                "time_limit",
                &ParamValue::Number((elapsed + slice).min(limits.time_limit)),
            )
        })
        .expect("budgets within their own ranges");
        let restart = Options {
            seed: restart_seed(options.seed, found.rounds),
            keep_trees: false,
            record_invalid: false,
            started: Some(started),
        };
        let out = run(Search::new(problem, model, valid, &p, restart, cancel).bounded(best_cost));
        absorb(&mut best.stats, &out.stats);
        let cancelled = out.status == Status::Cancelled;
        if out.solved()
            && take_if_cheaper(&mut best, &mut best_cost, out.path, &model, &cost, started)
        {
            found.by_restarts += 1;
        }
        if cancelled {
            break;
        }
    }
    best.stats.elapsed_s = started.elapsed().as_secs_f64();
    best.stats.extras.extend([
        ("anytime_rounds", found.rounds as f64),
        ("improved_by_smoothing", found.by_smoothing as f64),
        ("improved_by_restarts", found.by_restarts as f64),
    ]);
    best
}

/// No path costs less than this: the bound of the straight way into the goal disk.
fn cost_floor<P: Propagator>(problem: &Problem, model: &P, cost: &Cost) -> f64 {
    let d = problem.goal.distance(problem.start.position());
    cost.lower_bound(d, model.max_speed())
}

/// A seed per restart, far from the run's own and from each other's.
fn restart_seed(seed: u64, round: u64) -> u64 {
    seed.wrapping_add(round.wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// Makes `path` the best when it costs less, recording the improvement; true if it did.
fn take_if_cheaper<P: Propagator>(
    best: &mut Outcome,
    best_cost: &mut f64,
    path: Vec<State>,
    model: &P,
    cost: &Cost,
    started: Instant,
) -> bool {
    let dt = model.dt();
    let c = cost.of_path(&path, dt);
    // NaN is never cheaper.
    if c.is_nan() || c >= *best_cost * (1.0 - EPS) {
        return false;
    }
    best.controls = controls_of(model, &path);
    best.stats.record_solution(&measure(&path, dt));
    best.path = path;
    *best_cost = c;
    let t = started.elapsed().as_secs_f64();
    best.stats.cost_history.push([t, c]);
    true
}

/// Adds a restart's counts of work to the run's.
fn absorb(into: &mut Stats, from: &Stats) {
    into.iterations += from.iterations;
    into.nodes += from.nodes;
    into.extend_calls += from.extend_calls;
    into.collision_checks += from.collision_checks;
    into.invalid_connections += from.invalid_connections;
    into.rooted_invalid += from.rooted_invalid;
}

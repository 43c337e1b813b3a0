//! Many queries on one world: each query is its own problem (start, goal, seed) with its
//! own budgets, run on a pool of threads without the GIL. A query's result depends on
//! its seed alone, so any number of threads gives the same results, in query order.

use crate::convert::goal_region;
use crate::convert::{outcome_object, params_from, PyOutcome};
use crate::errors::{guarded, interruptible, value_error};
use crate::start_state;
use crate::world::{PyRobot, PyWorld};
use mtrrt_core::{Options, Outcome, Problem};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering::Relaxed};
use std::time::Duration;

/// One query, checked: its problem (start and goal on the shared world) and its seed.
struct Query<'a> {
    problem: Problem<'a>,
    seed: u64,
}

/// Plans `starts[i]` to `goals[i]` with `seeds[i]` for every i, on `workers` threads;
/// returns the outcomes in query order. A goal is a `Goal` or an (x, y) pair within
/// `goal_radius`. Every query is checked before any runs (an error names the query);
/// Ctrl-C stops every running query within ~50 ms with KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (world, robot, starts, goals, planner, seeds, params=None, preset="default", workers=1, keep_trees=false, goal_radius=1.0))]
#[allow(clippy::too_many_arguments)]
pub fn plan_many(
    py: Python<'_>,
    world: &PyWorld,
    robot: &PyRobot,
    starts: Vec<Bound<'_, PyAny>>,
    goals: Vec<Bound<'_, PyAny>>,
    planner: &str,
    seeds: Vec<u64>,
    params: Option<&Bound<'_, PyDict>>,
    preset: &str,
    workers: usize,
    keep_trees: bool,
    goal_radius: f64,
) -> PyResult<Vec<PyOutcome>> {
    if goals.len() != starts.len() || seeds.len() != starts.len() {
        return Err(PyValueError::new_err(format!(
            "starts, goals and seeds must have one entry per query, got {}, {} and {}",
            starts.len(),
            goals.len(),
            seeds.len()
        )));
    }
    if workers == 0 {
        return Err(PyValueError::new_err("workers must be at least 1, got 0"));
    }
    let params = params_from(planner, preset, params)?;
    let queries = checked_queries(world, robot, &starts, &goals, goal_radius, &seeds)?;
    let options = |seed| Options {
        seed,
        keep_trees,
        record_invalid: false,
        started: None,
    };
    let outcomes = interruptible(py, "plan_many", |cancel| {
        let solve = |q: &Query, cancel: &mut dyn FnMut() -> bool| {
            guarded("plan_many", || {
                mtrrt_core::solve(&q.problem, &params, options(q.seed), cancel)
            })
        };
        let threads = workers.min(queries.len());
        if threads > 1 {
            return on_pool(&queries, threads, cancel, solve);
        }
        // One thread: this one, which polls Ctrl-C itself; once it has, every query stops.
        let mut stopped = false;
        let mut hook = || {
            stopped = stopped || cancel();
            stopped
        };
        queries.iter().map(|q| solve(q, &mut hook)).collect()
    })?;
    let mut out = Vec::with_capacity(outcomes.len());
    for (k, outcome) in outcomes.into_iter().enumerate() {
        let outcome = outcome.map_err(|e| query_error(k, e))?;
        out.push(outcome_object(
            py,
            outcome.map_err(|e| query_error(k, value_error(e)))?,
            robot.inner.model.state_columns(),
        )?);
    }
    Ok(out)
}

fn query_error(k: usize, e: PyErr) -> PyErr {
    Python::with_gil(|py| {
        let message = format!("query {k}: {}", e.value(py));
        let kind = e.get_type(py);
        PyErr::from_type(kind, message)
    })
}

/// Every query's start and goal checked against the world (as `plan` checks one).
fn checked_queries<'a>(
    world: &'a PyWorld,
    robot: &'a PyRobot,
    starts: &[Bound<'_, PyAny>],
    goals: &[Bound<'_, PyAny>],
    goal_radius: f64,
    seeds: &[u64],
) -> PyResult<Vec<Query<'a>>> {
    let mut queries = Vec::with_capacity(starts.len());
    for (k, ((start, goal), &seed)) in starts.iter().zip(goals).zip(seeds).enumerate() {
        let start = start_state(start, robot).map_err(|e| query_error(k, e))?;
        let goal = goal_region(goal, goal_radius).map_err(|e| query_error(k, e))?;
        let problem = Problem::new(&world.inner, &robot.inner, start, goal)
            .map_err(|e| query_error(k, value_error(e)))?;
        queries.push(Query { problem, seed });
    }
    Ok(queries)
}

type Solved = PyResult<mtrrt_core::Result<Outcome>>;

/// Runs `solve` over `queries` on `threads` scoped threads, taking the next query as each
/// finishes, while this thread polls `cancel` and raises a stop flag every query reads.
fn on_pool(
    queries: &[Query],
    threads: usize,
    cancel: &mut dyn FnMut() -> bool,
    solve: impl Fn(&Query, &mut dyn FnMut() -> bool) -> Solved + Sync,
) -> Vec<Solved> {
    let stop = AtomicBool::new(false);
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let mut slots: Vec<Option<Solved>> = (0..queries.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let k = next.fetch_add(1, Relaxed);
                        let Some(q) = queries.get(k) else { break };
                        done.push((k, solve(q, &mut || stop.load(Relaxed))));
                        finished.fetch_add(1, Relaxed);
                    }
                    done
                })
            })
            .collect();
        while finished.load(Relaxed) < queries.len() && !handles.iter().all(|h| h.is_finished()) {
            if cancel() {
                stop.store(true, Relaxed);
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        for h in handles {
            for (k, solved) in h.join().unwrap_or_default() {
                slots[k] = Some(solved);
            }
        }
    });
    slots
        .into_iter()
        .map(|s| {
            s.unwrap_or_else(|| Err(crate::errors::InternalError::new_err("a query was lost")))
        })
        .collect()
}

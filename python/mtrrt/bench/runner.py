"""Running a suite: the job list, seeds, what a worker does for one run, and streaming
the results into the database.

* Jobs are listed in a fixed order (run index, then map, then planner) and each run's
  seed is derived from (suite, base seed, map, planner, run index) alone, so results do
  not depend on the number or kind of workers or on which runs a resumed bench still
  has to do.
* An executor (:mod:`mtrrt.bench.executors`: local processes or a Dask cluster) runs
  the jobs; each worker loads a problem once per map and keeps it, and returns the
  run's database row. Only this process (the driver) writes the database.
* Results stream back as they finish and each is committed on its own, so a killed bench
  keeps every finished run; ``resume`` skips the runs already in the database, whichever
  executor wrote them. A run whose worker died too often is recorded as crashed.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .database import BenchDatabase, Status, SuiteIds
from .executors import Executor, ExecutorError, Failure, LocalExecutor, default_workers
from .progress import Progress
from .suite import Suite, SuiteError

__all__ = [
    "Backend",
    "validate_suite",
    "BenchOutcome",
    "Job",
    "RunRecord",
    "crashed",
    "default_workers",
    "derive_seed",
    "illustrate",
    "jobs",
    "run_job",
    "run_suite",
]


@dataclass(frozen=True)
class Backend:
    """Where a worker finds the functions it calls, as ``module:attribute`` strings
    (strings, so that a spawned worker can import them)."""

    load_problem: str = "mtrrt.problem:load_problem"
    plan: str = "mtrrt:plan"
    native_world: str = "mtrrt.planning:native_world"
    native_robot: str = "mtrrt.planning:native_robot"
    check_parameters: str = "mtrrt._core:check_parameters"  # "" skips the check
    bounds: str = "mtrrt.bounds:bounds"  # "" records no ratios to the problem's bounds

    @classmethod
    def from_module(cls, module: str) -> Backend:
        """All the functions from one module (e.g. a stand-in for tests); a module
        without ``check_parameters`` gets no parameter check."""
        found = importlib.import_module(module)
        check = f"{module}:check_parameters" if hasattr(found, "check_parameters") else ""
        return cls(
            load_problem=f"{module}:load_problem",
            plan=f"{module}:plan",
            native_world=f"{module}:native_world",
            native_robot=f"{module}:native_robot",
            check_parameters=check,
            bounds=f"{module}:bounds" if hasattr(found, "bounds") else "",
        )

    def resolve(self, name: str) -> Callable[..., Any]:
        module, _, attr = getattr(self, name).partition(":")
        obj: Any = importlib.import_module(module)
        for part in attr.split("."):
            obj = getattr(obj, part)
        return obj


@dataclass(frozen=True)
class Job:
    map: str  # map name
    map_path: str
    planner: str  # label
    algorithm: str  # name passed to plan / the OMPL peer
    peer: bool
    run: int
    seed: int
    params: tuple[tuple[str, Any], ...] = ()
    preset: str = "default"
    keep_trees: bool = False  # return path and trees (for Fig. 2)

    @property
    def key(self) -> tuple[str, str, int]:
        return (self.map, self.planner, self.run)


@dataclass
class RunRecord:
    """What a worker sends back for one job."""

    job: Job
    values: dict[str, Any]  # database columns
    wall_time: float
    error: str | None = None
    illustration: dict[str, Any] | None = None


@dataclass
class BenchOutcome:
    ids: SuiteIds
    total: int  # jobs in the suite
    skipped: int  # already in the database (resume)
    done: int  # run now
    errors: list[str] = field(default_factory=list)
    peers_skipped: str | None = None
    elapsed: float = 0.0


def derive_seed(suite: str, base_seed: int, map_key: str, planner: str, run: int) -> int:
    """A 32-bit seed from the run's identity only (stable across machines and versions)."""
    text = f"mtrrt-bench\x1f{suite}\x1f{base_seed}\x1f{map_key}\x1f{planner}\x1f{run}"
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "little")


def jobs(suite: Suite) -> list[Job]:
    """Every run of ``suite`` in the fixed order: run index, map, planner."""
    out = []
    most = max(p.runs for p in suite.planners)
    for run in range(most):
        for m in suite.maps:
            for p in suite.planners:
                if run < p.runs:
                    out.append(
                        Job(
                            map=m.name,
                            map_path=str(m.path),
                            planner=p.label,
                            algorithm=p.planner,
                            peer=p.peer,
                            run=run,
                            seed=derive_seed(suite.name, suite.seed, m.key, p.label, run),
                            params=tuple(sorted(p.params.items())),
                            preset=p.preset,
                        )
                    )
    return out


# Parameters an OMPL peer reads (peers.solve_peer), checked like ours.
_PEER_PARAMS = ("time_limit", "goal_bias")


def validate_suite(suite: Suite, backend: Backend | None = None) -> None:
    """Check the whole suite before its first run, so a bad entry fails at once with exit 2
    rather than after the bench: every map or problem loads and has a start and a goal, its
    world builds, and every planner name and parameter value passes the native parameter
    table. Raises SuiteError naming the field, the value and the file."""
    backend = backend or Backend()
    where = f" in {suite.source}" if suite.source else ""
    load = backend.resolve("load_problem")
    world = backend.resolve("native_world")
    robot = backend.resolve("native_robot")
    for i, m in enumerate(suite.maps):
        field = f"maps[{i}] ({m.key})"
        try:
            problem = load(str(m.path))
            for name in ("start", "goal"):
                if getattr(problem, name, None) is None:
                    raise SuiteError(
                        f"has no {name}: give it in {m.path.stem}.problem.yaml beside the map, or name a problem file"
                    )
            world(problem.map)
            robot(problem.robot)
        except (ValueError, OSError) as exc:
            raise SuiteError(f"{field}: {exc}{where}") from None
    check = backend.resolve("check_parameters") if backend.check_parameters else None
    for p in suite.planners:
        field = f"planner {p.label!r}"
        if p.peer:
            unknown = sorted(set(p.params) - set(_PEER_PARAMS))
            if unknown:
                raise SuiteError(
                    f"{field}: {unknown[0]} is not a parameter of the OMPL peers "
                    f"(they read {', '.join(_PEER_PARAMS)}){where}"
                )
            if check is not None:
                try:
                    check("rrt", dict(p.params))
                except ValueError as exc:
                    raise SuiteError(f"{field}: {exc}{where}") from None
            continue
        if check is None:
            continue
        try:
            check(p.planner, dict(p.params), p.preset)
        except ValueError as exc:
            raise SuiteError(f"{field}: {exc}{where}") from None


# -- worker side -------------------------------------------------------------------

_WORKER: dict[str, Any] = {}


def _init_worker(backend: Backend) -> None:
    _WORKER.clear()
    _WORKER["backend"] = backend
    _WORKER["problems"] = {}
    _WORKER["natives"] = {}


def run_job(backend: Backend, job: Job) -> RunRecord:
    """One run, in a worker (any executor's): the task an executor is handed, as
    ``functools.partial(run_job, backend)``."""
    if _WORKER.get("backend") != backend:
        _init_worker(backend)
    return _execute(job)


def _problem(path: str) -> Any:
    cache = _WORKER["problems"]
    if path not in cache:
        cache[path] = _WORKER["backend"].resolve("load_problem")(path)
    return cache[path]


def _natives(path: str) -> tuple[Any, Any]:
    cache = _WORKER["natives"]
    if path not in cache:
        b: Backend = _WORKER["backend"]
        problem = _problem(path)
        cache[path] = (b.resolve("native_world")(problem.map), b.resolve("native_robot")(problem.robot))
    return cache[path]


_LIBC: Any = None


def _trim_heap() -> None:
    """Give freed heap memory back to the OS (glibc), so the next run's peak is its own."""
    global _LIBC
    if _LIBC is None:
        try:
            import ctypes

            _LIBC = ctypes.CDLL("libc.so.6")
            _LIBC.malloc_trim.argtypes = [ctypes.c_size_t]
        except (OSError, AttributeError):
            _LIBC = False
    if _LIBC:
        _LIBC.malloc_trim(0)


def _reset_peak_rss() -> float | None:
    """Reset the kernel's peak-RSS mark to the current RSS (Linux >= 4.0); MB or None.

    The run's ``peak memory`` is then the peak RSS during the run minus the RSS before
    it: the memory the run itself added at its peak (0 where it reused freed memory)."""
    _trim_heap()
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return _status_mb("VmRSS")
    except OSError:
        return None


def _status_mb(key: str) -> float | None:
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


_STAT_COLUMNS = {
    "time_s": "time",
    "trajectory_length": "solution_length",
    "invalid_connections": "invalid_connections",
    "iterations": "iterations",
    "nodes": "graph_states",
    "collision_checks": "collision_checks",
}

# mtrrt's stop reasons (Result.status) as OMPL PlannerStatus values; the OMPL enum has
# no "iteration limit", so it is a Timeout too and `time_limit_reached` tells them apart.
_STATUS = {
    "solved": Status.EXACT,
    "time limit": Status.TIMEOUT,
    "iteration limit": Status.TIMEOUT,
    "node limit": Status.TIMEOUT,
    "cancelled": Status.ABORT,
}


def result_values(result: Any) -> dict[str, Any]:
    """Database columns from an ``mtrrt.plan`` Result: every numeric statistic (`Stats`,
    its extras included), under OMPL's column names where OMPL has one."""
    stats: Mapping[str, Any] = result.stats.as_dict()
    solved = bool(result.solved)
    reason = str(getattr(result, "status", "solved" if solved else "iteration limit"))
    values: dict[str, Any] = {
        "solved": solved,
        "approximate_solution": bool(getattr(result, "approximate", False)),
        "status": Status.EXACT if solved else _STATUS.get(reason, Status.UNKNOWN),
        "time_limit_reached": reason == "time limit",
    }
    for key, value in stats.items():
        if value is not None:
            values[_STAT_COLUMNS.get(key, key)] = value
    controls = getattr(result, "controls", None)
    if solved and controls is not None:
        values["solution_segments"] = len(controls)
    if not solved:
        values["solution_length"] = None
    return values


def _illustration(result: Any) -> dict[str, Any]:
    import numpy as np

    trees = []
    for t in getattr(result, "trees", ()) or ():
        get = t.get if isinstance(t, Mapping) else (lambda k, t=t: getattr(t, k))
        trees.append(
            {
                "kind": str(get("kind")),
                "nodes": np.asarray(get("nodes"), float),
                "parents": np.asarray(get("parents"), np.int64),
            }
        )
    return {
        "solved": bool(result.solved),
        "path": np.asarray(getattr(result, "path", np.zeros((0, 5))), float),
        "controls": np.asarray(getattr(result, "controls", np.zeros((0, 3))), float),
        "trees": trees,
    }


def _execute(job: Job) -> RunRecord:
    params = dict(job.params)
    t0 = time.perf_counter()
    base_mb = None
    try:
        problem = _problem(job.map_path)  # loaded once per map and worker
        if job.peer:
            from .peers import run_peer

            world, robot = _natives(job.map_path)
            base_mb = _reset_peak_rss()
            values = run_peer(problem, job.algorithm, job.seed, params, world, robot)
            illustration = None
        else:
            plan = _WORKER["backend"].resolve("plan")
            _natives(job.map_path)  # the world built once per map and worker, outside any run's time
            base_mb = _reset_peak_rss()
            result = plan(problem, planner=job.algorithm, seed=job.seed, preset=job.preset, **params)
            values = result_values(result)
            illustration = _illustration(result) if job.keep_trees else None
        error = None
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as exc:  # noqa: BLE001  (a crashing run, a Rust panic too, is recorded; the bench goes on)
        values = {"solved": False, "approximate_solution": False, "status": Status.CRASH}
        illustration = None
        error = (
            f"{job.planner} on {job.map} run {job.run} (seed {job.seed}): "
            + "".join(traceback.format_exception_only(type(exc), exc)).strip()
        )
    wall = time.perf_counter() - t0
    peak = _status_mb("VmHWM")
    if base_mb is not None and peak is not None and "peak_memory" not in values:
        values["peak_memory"] = max(0.0, peak - base_mb)
    values.setdefault("time", wall)
    if error is None and values.get("solved"):
        _add_ratios(values, job.map_path)
    values["run_index"] = job.run
    values["seed"] = job.seed
    return RunRecord(job, values, wall, error, illustration)


def _add_ratios(values: dict[str, Any], path: str) -> None:
    """A solved run's length and duration over its problem's lower bounds (`mtrrt.bounds`,
    computed once per map and worker)."""
    backend: Backend = _WORKER["backend"]
    if not backend.bounds:
        return
    cache = _WORKER.setdefault("bounds", {})
    if path not in cache:
        try:
            cache[path] = backend.resolve("bounds")(_problem(path))
        except Exception:  # noqa: BLE001  (a map the bounds cannot handle records no ratios; the bench goes on)
            cache[path] = None
    b = cache[path]
    if b is None:
        return
    for column, measure, bound in (
        ("length_ratio", "solution_length", b.length),
        ("duration_ratio", "duration_s", b.duration),
    ):
        if values.get(measure) is not None and bound > 0:
            values[column] = values[measure] / bound


def crashed(job: Job, reason: str) -> RunRecord:
    """The record of a run that gave no result (its worker died too often)."""
    values: dict[str, Any] = {
        "solved": False,
        "approximate_solution": False,
        "status": Status.CRASH,
        "run_index": job.run,
        "seed": job.seed,
    }
    return RunRecord(job, values, 0.0, f"{job.planner} on {job.map} run {job.run} (seed {job.seed}): {reason}")


# -- driver side -------------------------------------------------------------------


def _check_inputs(executor: Executor, todo: list[Job]) -> None:
    """Every worker must see the suite's map (and problem) files at the driver's paths."""
    paths: list[str] = []
    for p in dict.fromkeys(j.map_path for j in todo):
        paths.append(p)
        beside = Path(p).with_name(Path(p).name.split(".")[0] + ".problem.yaml")
        if beside.is_file() and str(beside) != p:
            paths.append(str(beside))
    missing = executor.missing_files(paths)
    if missing:
        worker, files = next(iter(missing.items()))
        raise ExecutorError(
            f"{len(missing)} worker(s) cannot see the suite's files, e.g. {worker} lacks {', '.join(files)}; "
            "the maps must be at the same paths on every worker (a shared file system, or the same checkout "
            "at the same path)"
        )


def _records(
    executor: Executor, backend: Backend, todo: list[Job], note: Callable[[str], None] | None = None
) -> Iterator[RunRecord]:
    """Each job's record. A job whose workers died is a crashed run; one that could not
    run at all (``run_job`` catches every error of the run itself, so: a worker that
    cannot load the task, e.g. another mtrrt on a Dask worker) stops the bench."""
    _check_inputs(executor, todo)
    for job, out in executor.map_unordered(functools.partial(run_job, backend), todo, note=note):
        if isinstance(out, Failure):
            if not out.died:
                raise ExecutorError(
                    f"a worker could not run {job.planner} on {job.map} run {job.run}: {out.reason}\n"
                    "(do the workers and the scheduler have this mtrrt and Python packages?)"
                )
            yield crashed(job, out.reason)
        else:
            yield out


def run_suite(
    suite: Suite,
    db_path: str | Path,
    *,
    workers: int | None = None,
    resume: bool = False,
    backend: Backend | None = None,
    executor: Executor | None = None,
    progress: bool | None = None,
    on_run: Callable[[RunRecord], None] | None = None,
    stream: Any = None,
) -> BenchOutcome:
    """Run every job of ``suite`` not yet in the database at ``db_path``.

    ``executor`` runs them (default: a :class:`LocalExecutor` of ``workers`` processes,
    closed at the end; one passed in is left open for the caller).

    ``on_run`` is called after each run is committed (an exception from it stops the
    bench, like a kill would, with every committed run kept). ``progress``: a bar on
    ``stream`` (stderr) when it is a TTY, a line every few runs otherwise; False: none.
    """
    backend = backend or Backend()
    stream = stream if stream is not None else sys.stderr
    peers_skipped = None
    if suite.peers:
        from .peers import ompl_missing

        peers_skipped = ompl_missing()
        if peers_skipped:
            suite = suite.without_peers()
    all_jobs = jobs(suite)
    t0 = time.perf_counter()
    with BenchDatabase(db_path) as db:
        ids = db.begin_suite(suite, resume=resume)
        finished = db.finished(ids) if resume else set()
        todo = [j for j in all_jobs if j.key not in finished]
        outcome = BenchOutcome(ids, len(all_jobs), len(all_jobs) - len(todo), 0, peers_skipped=peers_skipped)
        bar = Progress(len(todo), stream=stream, enabled=progress)
        own = executor is None
        ex = LocalExecutor(workers) if executor is None else executor
        try:
            for rec in _records(ex, backend, todo, bar.note) if todo else ():
                db.insert_run(
                    ids.experiments[rec.job.map],
                    ids.planners[rec.job.planner],
                    rec.values,
                    wall_time=rec.wall_time,
                )
                outcome.done += 1
                if rec.error:
                    outcome.errors.append(rec.error)
                    bar.note("error: " + rec.error)
                bar.update(rec.job.planner, rec.job.map, bool(rec.values.get("solved")))
                if on_run is not None:
                    on_run(rec)
        finally:
            if own:
                ex.close()
            bar.close()
            db.compute_views()
            outcome.elapsed = time.perf_counter() - t0
    return outcome


def illustrate(
    suite: Suite,
    *,
    workers: int | None = None,
    backend: Backend | None = None,
    run: int = 0,
    executor: Executor | None = None,
) -> dict[tuple[str, str], dict[str, Any]]:
    """Re-plan run ``run`` (same seed, so the same result) of each map and our planners,
    keeping path and trees for Fig. 2. Returns {(map, planner): illustration}."""
    backend = backend or Backend()
    todo = [Job(**{**j.__dict__, "keep_trees": True}) for j in jobs(suite) if j.run == run and not j.peer]
    out: dict[tuple[str, str], dict[str, Any]] = {}
    if not todo:
        return out
    ex = LocalExecutor(workers) if executor is None else executor
    try:
        for rec in _records(ex, backend, todo):
            if rec.illustration is not None:
                out[(rec.job.map, rec.job.planner)] = rec.illustration
    finally:
        if executor is None:
            ex.close()
    return out


def load_problems(suite: Suite, backend: Backend | None = None) -> dict[str, Any]:
    """The suite's problems, loaded in this process (for drawing)."""
    backend = backend or Backend()
    load = backend.resolve("load_problem")
    return {m.name: load(str(m.path)) for m in suite.maps}

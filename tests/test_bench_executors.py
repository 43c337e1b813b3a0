"""Executors: the local process pool and Dask distributed give identical outcomes; a
worker killed mid-sweep loses and doubles nothing; a run that keeps killing its
workers ends as crashed; resume works whichever executor wrote the finished runs."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from mtrrt.bench import cli
from mtrrt.bench.compare import differences, outcomes
from mtrrt.bench.database import Status, duplicate_keys
from mtrrt.bench.executors import DaskMissing, Failure, LocalExecutor, make_executor
from mtrrt.bench.runner import Backend, RunRecord, jobs, run_suite
from mtrrt.bench.suite import Suite, load_suite

import bench_fake

FAKE = Backend.from_module("bench_fake")
TESTS = Path(__file__).resolve().parent


def _same(a: Path, b: Path) -> None:
    diff = differences(outcomes(a), outcomes(b))
    assert diff == [], "\n".join(diff)


def _sound(db: Path, total: int) -> None:
    with sqlite3.connect(db) as conn:
        assert duplicate_keys(conn) == []
        assert conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == total


def _killers(suite: Suite) -> list[int]:
    """Run indices whose fake run kills its worker (seed % 7 == 0, see bench_fake)."""
    return sorted(j.run for j in jobs(suite) if j.seed % 7 == 0)


def _crashed(db: Path) -> list[int]:
    with sqlite3.connect(db) as conn:
        return sorted(r for (r,) in conn.execute("SELECT run_index FROM runs WHERE status = ?", (Status.CRASH,)))


def _without(a: Path, runs: list[int]) -> dict:
    return {k: v for k, v in outcomes(a).items() if k[2] not in runs}


def _square(x: int) -> int:
    return x * x


def test_compare_skips_measurements_only() -> None:
    from mtrrt.bench.compare import is_measured

    assert all(is_measured(c) for c in ("time", "peak_memory", "elapsed_s", "solution_time_s", "rss_mb"))
    assert not any(is_measured(c) for c in ("iterations", "solution_length", "status", "witnesses", "seed"))
    a = {("m", "p", 0): {"iterations": 5, "solved": 1}}
    assert differences(a, {("m", "p", 0): {"iterations": 5, "solved": 1}}) == []
    assert differences(a, {("m", "p", 0): {"iterations": 6, "solved": 1}}) == ["('m', 'p', 0) iterations: 5 != 6"]
    assert differences(a, {}) == ["('m', 'p', 0): only in the first"]


# -- local ---------------------------------------------------------------------------


def test_local_executor_yields_every_item_once_and_survives_abandonment() -> None:
    with LocalExecutor(2) as ex:
        it = ex.map_unordered(_square, list(range(5)))
        next(it)
        it.close()  # abandoned with tasks in flight: their results must not leak
        assert sorted(ex.map_unordered(_square, list(range(20)))) == [(i, i * i) for i in range(20)]
        assert ex.deaths == 0


def test_local_worker_killed_mid_sweep_is_retried(tmp_path: Path) -> None:
    suite = load_suite(
        bench_fake.make_suite(
            tmp_path, runs=2, maps=("open",), params={"time_limit": 1.0, "max_iterations": 1500, "fake_sleep": 0.3}
        )
    )
    total = len(jobs(suite))
    notes: list[str] = []
    with LocalExecutor(2) as ex:

        def kill_one(rec: RunRecord) -> None:
            if not notes:
                notes.append("killed")
                os.kill(ex.pids()[0], signal.SIGKILL)  # a worker busy with its next run

        out = run_suite(suite, tmp_path / "k.db", executor=ex, backend=FAKE, progress=False, on_run=kill_one)
        assert ex.deaths == 1
    assert out.errors == [] and out.done == total
    _sound(tmp_path / "k.db", total)
    fast = suite.with_params(fake_sleep=0.0)  # the sleep changes no outcome
    run_suite(fast, tmp_path / "ref.db", workers=1, backend=FAKE, progress=False)
    _same(tmp_path / "k.db", tmp_path / "ref.db")


def test_local_run_that_kills_its_workers_ends_crashed(tmp_path: Path) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=8, planners=("rrt",), maps=("open",)))
    dying = suite.with_params(fake_die=True)  # same seeds and maps
    killers = _killers(dying)
    assert killers  # the suite has runs that kill their worker
    with LocalExecutor(2, allowed_failures=1) as ex:
        out = run_suite(dying, tmp_path / "d.db", executor=ex, backend=FAKE, progress=False)
        assert ex.deaths == 2 * len(killers)  # each tried allowed_failures + 1 times
    assert len(out.errors) == len(killers) and all("died 2 times" in e for e in out.errors)
    assert _crashed(tmp_path / "d.db") == killers
    _sound(tmp_path / "d.db", 8)
    run_suite(suite, tmp_path / "ref.db", workers=1, backend=FAKE, progress=False)
    # every other run as without fake_die
    a, b = _without(tmp_path / "d.db", killers), _without(tmp_path / "ref.db", killers)
    assert len(a) == 8 - len(killers) and {k[2]: v for k, v in a.items()} == {k[2]: v for k, v in b.items()}


def test_a_raising_task_is_a_failure_not_a_dead_pool() -> None:
    with LocalExecutor(1) as ex:
        out = dict(ex.map_unordered(int, ["1", "x", "3"]))
    assert out["1"] == 1 and out["3"] == 3
    assert isinstance(out["x"], Failure) and "ValueError" in out["x"].reason


class _Unloadable(LocalExecutor):
    """An executor whose workers cannot load the 4th job (as a Dask worker with another mtrrt)."""

    def map_unordered(self, fn, items, *, note=None):  # type: ignore[no-untyped-def]
        for i, (item, out) in enumerate(super().map_unordered(fn, items, note=note)):
            yield item, (Failure("ModuleNotFoundError: no module named 'mtrrt'", died=False) if i == 3 else out)


def test_a_job_that_cannot_run_stops_the_bench_keeping_finished_runs(tmp_path: Path) -> None:
    from mtrrt.bench.executors import ExecutorError

    suite = load_suite(bench_fake.make_suite(tmp_path, runs=2))
    with _Unloadable(1) as ex, pytest.raises(ExecutorError, match="could not run .*ModuleNotFoundError"):
        run_suite(suite, tmp_path / "b.db", executor=ex, backend=FAKE, progress=False)
    _sound(tmp_path / "b.db", 3)  # no crashed rows for it: a resume runs it
    out = run_suite(suite, tmp_path / "b.db", workers=1, backend=FAKE, progress=False, resume=True)
    assert (out.skipped, out.done) == (3, len(jobs(suite)) - 3)


# -- dask ----------------------------------------------------------------------------


# Before any cluster exists (one test hides the distributed package).


def test_dask_missing_is_a_clean_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # `import distributed` raises ImportError
    with pytest.raises(DaskMissing):
        make_executor("dask", 2)
    suite = bench_fake.make_suite(tmp_path, runs=1)
    assert cli.main([str(suite), "--backend", "bench_fake", "--executor", "dask", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert 'pip install "mtrrt[dask]"' in err and "Traceback" not in err
    assert not (tmp_path / "tiny.db").exists()


def test_scheduler_needs_the_dask_executor(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    suite = bench_fake.make_suite(tmp_path, runs=1)
    args = [str(suite), "--backend", "bench_fake", "--executor", "local", "--scheduler", "tcp://127.0.0.1:1"]
    assert cli.main([*args, "--out", str(tmp_path)]) == 2
    assert "--scheduler needs --executor dask" in capsys.readouterr().err


def _dask() -> None:
    pytest.importorskip("distributed", reason="Dask distributed is not installed (pip install 'mtrrt[dask]')")


@pytest.fixture(scope="module")
def dask_executor() -> Iterator[object]:
    """A LocalCluster of 2 workers, shared by the Dask tests; a death counts after one retry."""
    _dask()
    import dask

    with dask.config.set({"distributed.scheduler.allowed-failures": 1}):
        ex = make_executor("dask", 2)
    with ex:
        yield ex


def _ready(ex: object, n: int = 2) -> dict[str, int]:
    client = ex.client  # type: ignore[attr-defined]
    client.wait_for_workers(n, timeout=60)
    return ex.worker_pids()  # type: ignore[attr-defined]


def test_dask_outcomes_identical_to_local_with_1_and_2_workers(tmp_path: Path, dask_executor: object) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=4))
    total = len(jobs(suite))
    run_suite(suite, tmp_path / "one.db", workers=1, backend=FAKE, progress=False)
    run_suite(suite, tmp_path / "two.db", workers=2, backend=FAKE, progress=False)
    _ready(dask_executor)
    out = run_suite(suite, tmp_path / "dask.db", executor=dask_executor, backend=FAKE, progress=False)  # type: ignore[arg-type]
    assert out.done == total and out.errors == []
    _sound(tmp_path / "dask.db", total)
    _same(tmp_path / "one.db", tmp_path / "two.db")
    _same(tmp_path / "one.db", tmp_path / "dask.db")
    rows = outcomes(tmp_path / "dask.db")
    assert {"solved", "iterations", "solution_length", "seed"} <= set(next(iter(rows.values())))
    assert any(v["solved"] for v in rows.values()) and not all(v["solved"] for v in rows.values())


def test_dask_real_planner_identical_to_local(tmp_path: Path, dask_executor: object) -> None:
    from mtrrt.bench.suite import parse_suite

    text = f"""
name: real
runs: 1
maps: [{TESTS.parent / "maps" / "room.png"}]
planners: [rrt, b2u-rrt, mt-rrt]
params: {{time_limit: 20.0, max_iterations: 50000}}
"""
    suite = parse_suite(text, tmp_path / "real.yaml")
    run_suite(suite, tmp_path / "local.db", workers=2, progress=False)
    _ready(dask_executor)
    run_suite(suite, tmp_path / "dask.db", executor=dask_executor, progress=False)  # type: ignore[arg-type]
    _same(tmp_path / "local.db", tmp_path / "dask.db")
    assert all(v["solved"] for v in outcomes(tmp_path / "dask.db").values())


def test_dask_worker_killed_mid_sweep_loses_and_doubles_nothing(tmp_path: Path, dask_executor: object) -> None:
    suite = load_suite(
        bench_fake.make_suite(
            tmp_path, runs=2, maps=("open",), params={"time_limit": 1.0, "max_iterations": 1500, "fake_sleep": 0.3}
        )
    )
    total = len(jobs(suite))
    before = _ready(dask_executor)
    killed: list[int] = []

    def kill_one(rec: RunRecord) -> None:
        if not killed:
            killed.append(next(iter(before.values())))
            os.kill(killed[0], signal.SIGKILL)

    out = run_suite(
        suite,
        tmp_path / "k.db",
        executor=dask_executor,  # type: ignore[arg-type]
        backend=FAKE,
        progress=False,
        on_run=kill_one,
    )
    assert killed and killed[0] not in _ready(dask_executor).values()  # it died and was replaced
    assert out.errors == [] and out.done == total  # its run was retried, not crashed
    _sound(tmp_path / "k.db", total)
    fast = suite.with_params(fake_sleep=0.0)  # the sleep changes no outcome
    run_suite(fast, tmp_path / "ref.db", workers=1, backend=FAKE, progress=False)
    _same(tmp_path / "k.db", tmp_path / "ref.db")


def test_dask_run_that_kills_its_workers_ends_crashed(tmp_path: Path, dask_executor: object) -> None:
    plain = load_suite(bench_fake.make_suite(tmp_path, runs=12, planners=("rrt",), maps=("open",)))
    dying = plain.with_params(fake_die=True)  # same seeds and maps
    killers = _killers(dying)
    assert killers and max(killers) < 11  # runs are queued behind a killer
    _ready(dask_executor)
    out = run_suite(dying, tmp_path / "d.db", executor=dask_executor, backend=FAKE, progress=False)  # type: ignore[arg-type]
    assert len(out.errors) == len(killers) and all("KilledWorker" in e for e in out.errors)
    assert _crashed(tmp_path / "d.db") == killers  # the killers only: no run queued behind them
    _sound(tmp_path / "d.db", 12)
    run_suite(plain, tmp_path / "ref.db", workers=2, backend=FAKE, progress=False)
    a, b = _without(tmp_path / "d.db", killers), _without(tmp_path / "ref.db", killers)
    assert len(a) == 12 - len(killers) and {k[2]: v for k, v in a.items()} == {k[2]: v for k, v in b.items()}


def test_dask_workers_must_see_the_maps(tmp_path: Path, dask_executor: object) -> None:
    from mtrrt.bench.executors import ExecutorError

    workers = _ready(dask_executor)
    missing = dask_executor.missing_files([str(tmp_path), "/no/such/map.png"])  # type: ignore[attr-defined]
    assert missing == {addr: ["/no/such/map.png"] for addr in workers}
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=1))
    (tmp_path / "maps").rename(tmp_path / "elsewhere")  # as on a worker machine without them
    with pytest.raises(ExecutorError, match="cannot see the suite's files"):
        run_suite(suite, tmp_path / "m.db", executor=dask_executor, backend=FAKE, progress=False)  # type: ignore[arg-type]
    _sound(tmp_path / "m.db", 0)  # nothing recorded as crashed: fix the paths and run again


def test_dask_batch_with_a_killer_is_split_and_only_the_killer_crashes(tmp_path: Path, dask_executor: object) -> None:
    plain = load_suite(bench_fake.make_suite(tmp_path, runs=12, planners=("rrt",), maps=("open",)))
    dying = plain.with_params(fake_die=True)
    killers = _killers(dying)
    _ready(dask_executor)
    notes: list[str] = []
    dask_executor.batch = 4  # type: ignore[attr-defined]  # runs 4-7 share a task with killer 7
    try:
        out = run_suite(dying, tmp_path / "d.db", executor=dask_executor, backend=FAKE, stream=_Notes(notes))  # type: ignore[arg-type]
    finally:
        dask_executor.batch = None  # type: ignore[attr-defined]
    assert any("batch of 4 runs killed its workers" in n for n in notes)
    assert len(out.errors) == len(killers) and _crashed(tmp_path / "d.db") == killers
    _sound(tmp_path / "d.db", 12)
    run_suite(plain, tmp_path / "ref.db", workers=2, backend=FAKE, progress=False)
    a, b = _without(tmp_path / "d.db", killers), _without(tmp_path / "ref.db", killers)
    assert {k[2]: v for k, v in a.items()} == {k[2]: v for k, v in b.items()}


class _Notes:
    """A stream that keeps the progress display's lines."""

    def __init__(self, lines: list[str]) -> None:
        self.lines = lines

    def write(self, text: str) -> None:
        self.lines.extend(text.splitlines())

    def flush(self) -> None:
        pass


def test_resume_across_executors(tmp_path: Path, dask_executor: object) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=4))
    total = len(jobs(suite))
    seen: list[int] = []

    def stop_after_7(rec: RunRecord) -> None:
        seen.append(1)
        if len(seen) == 7:
            raise RuntimeError("simulated stop")

    _ready(dask_executor)
    with pytest.raises(RuntimeError, match="simulated stop"):
        run_suite(suite, tmp_path / "b.db", executor=dask_executor, backend=FAKE, progress=False, on_run=stop_after_7)  # type: ignore[arg-type]
    out = run_suite(suite, tmp_path / "b.db", workers=2, backend=FAKE, progress=False, resume=True)
    assert (out.skipped, out.done) == (7, total - 7)
    # and the other way round: local first, Dask completes it
    seen.clear()
    with pytest.raises(RuntimeError, match="simulated stop"):
        run_suite(suite, tmp_path / "c.db", workers=2, backend=FAKE, progress=False, on_run=stop_after_7)
    out = run_suite(suite, tmp_path / "c.db", executor=dask_executor, backend=FAKE, progress=False, resume=True)  # type: ignore[arg-type]
    assert (out.skipped, out.done) == (7, total - 7)
    run_suite(suite, tmp_path / "ref.db", workers=1, backend=FAKE, progress=False)
    for db in ("b.db", "c.db"):
        _sound(tmp_path / db, total)
        _same(tmp_path / db, tmp_path / "ref.db")


def test_bench_cli_with_a_dask_local_cluster(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _dask()
    suite = bench_fake.make_suite(tmp_path, runs=2)
    out = tmp_path / "out"
    args = [str(suite), "--backend", "bench_fake", "--out", str(out), "--no-peers", "--quiet"]
    assert cli.main([*args, "--executor", "dask", "--workers", "2"]) == 0
    err = capsys.readouterr().err
    assert "dask: LocalCluster of 2 worker processes" in err
    for name in ("solved.png", "boxplots.png", "fig3.png", "fig2.png"):
        assert (out / name).read_bytes()[:4] == b"\x89PNG"
    assert cli.main([*args, "--db", str(tmp_path / "local.db"), "--no-figures"]) == 0
    _same(out / "tiny.db", tmp_path / "local.db")


def test_bench_cli_joins_an_existing_cluster(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`dask scheduler`, `dask worker tcp://...`, `mtrrt bench --scheduler tcp://...`, as in the README."""
    _dask()
    env = {
        **os.environ,
        # tests/ for the fake backend; mtrrt itself as this process has it (absolute: cwd differs).
        "PYTHONPATH": os.pathsep.join([str(TESTS), *(os.path.abspath(p) for p in sys.path if p)]),
        "DASK_DISTRIBUTED__SCHEDULER__WORKER_SATURATION": "1.0",
    }
    info = tmp_path / "scheduler.json"
    dask_cli = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    procs = [
        subprocess.Popen(
            [*dask_cli, "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(info)],
            env=env,
            cwd=tmp_path,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
    ]
    try:
        deadline = time.monotonic() + 60
        while not info.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(0.2)
        address = json.loads(info.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(
            subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1", "--nworkers", "2"]
                + ["--no-dashboard"],
                env=env,
                cwd=tmp_path,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
            )
        )
        suite = bench_fake.make_suite(tmp_path, runs=2)
        rc = cli.main(
            [str(suite), "--backend", "bench_fake", "--scheduler", address, "--out", str(tmp_path / "out")]
            + ["--no-peers", "--quiet", "--no-figures"]
        )
        err = capsys.readouterr().err
        assert rc == 0, err
        assert f"dask: scheduler {address}" in err and "mtrrt bench: warning" not in err
        run_suite(load_suite(suite), tmp_path / "local.db", workers=1, backend=FAKE, progress=False)
        _same(tmp_path / "out" / "tiny.db", tmp_path / "local.db")
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()

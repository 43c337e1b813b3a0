"""The runner: results independent of the worker count; kills and resumes lose and
double nothing."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mtrrt.bench.database import BenchDatabase, Status, duplicate_keys, read_runs
from mtrrt.bench.runner import Backend, jobs, run_suite
from mtrrt.bench.suite import load_suite

import bench_fake

FAKE = Backend.from_module("bench_fake")
TESTS = Path(__file__).resolve().parent
# Columns that depend only on (problem, planner, seed, budget), not on timing.
DETERMINISTIC = (
    "seed",
    "solved",
    "status",
    "solution_length",
    "solution_segments",
    "graph_states",
    "invalid_connections",
    "iterations",
    "collision_checks",
    "heuristic_trees_created",
)


def _results(db_path: Path) -> dict[tuple[str, str, int], tuple]:
    with BenchDatabase(db_path) as db:
        rows = read_runs(db.conn)
    return {(r["map"], r["planner"], r["run_index"]): tuple(r.get(c) for c in DETERMINISTIC) for r in rows}


def test_results_identical_with_1_and_2_workers(tmp_path: Path) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=4))
    one = run_suite(suite, tmp_path / "one.db", workers=1, backend=FAKE, progress=False)
    two = run_suite(suite, tmp_path / "two.db", workers=2, backend=FAKE, progress=False)
    assert one.done == two.done == len(jobs(suite)) == 24
    a, b = _results(tmp_path / "one.db"), _results(tmp_path / "two.db")
    assert len(a) == 24 and a == b
    assert any(v[1] for v in a.values()) and not all(v[1] for v in a.values())  # solved and unsolved
    assert all(v[-1] is not None for k, v in a.items() if k[1] == "mt-rrt" and v[1])  # extras kept


def test_resume_after_the_bench_stops_midway(tmp_path: Path) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=5))
    total = len(jobs(suite))
    seen: list[int] = []

    def stop_after_7(rec: object) -> None:
        seen.append(1)
        if len(seen) == 7:
            raise RuntimeError("simulated crash")

    with pytest.raises(RuntimeError, match="simulated crash"):
        run_suite(suite, tmp_path / "b.db", workers=2, backend=FAKE, progress=False, on_run=stop_after_7)
    assert len(_results(tmp_path / "b.db")) == 7
    out = run_suite(suite, tmp_path / "b.db", workers=2, backend=FAKE, progress=False, resume=True)
    assert (out.skipped, out.done) == (7, total - 7)
    with sqlite3.connect(tmp_path / "b.db") as conn:
        assert duplicate_keys(conn) == []
        assert conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == total
    run_suite(suite, tmp_path / "ref.db", workers=1, backend=FAKE, progress=False)
    assert _results(tmp_path / "b.db") == _results(tmp_path / "ref.db")
    # resuming a complete bench runs nothing
    again = run_suite(suite, tmp_path / "b.db", workers=2, backend=FAKE, progress=False, resume=True)
    assert (again.skipped, again.done) == (total, 0)


def _count(db: Path) -> int:
    try:
        with sqlite3.connect(db, timeout=5) as conn:
            return conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    except sqlite3.OperationalError:  # not created yet
        return 0


def test_killed_bench_resumes_with_nothing_lost_or_doubled(tmp_path: Path) -> None:
    suite_file = bench_fake.make_suite(
        tmp_path, runs=12, params={"time_limit": 1.0, "max_iterations": 1500, "fake_sleep": 0.05}
    )
    suite = load_suite(suite_file)
    total = len(jobs(suite))
    db = tmp_path / "killed.db"
    env = {
        **os.environ,
        # tests/ for the fake backend; mtrrt itself comes from the installed package.
        "PYTHONPATH": os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
    }
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "mtrrt.bench",
            str(suite_file),
            "--backend",
            "bench_fake",
            "--workers",
            "2",
            "--db",
            str(db),
            "--no-figures",
            "--quiet",
            "--out",
            str(tmp_path / "out"),
        ],
        env=env,
        cwd=tmp_path,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:
        deadline = time.monotonic() + 60
        while _count(db) < 10 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.02)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)  # the bench and its workers, mid-run
        proc.wait()
    kept = _count(db)
    assert 10 <= kept < total, proc.stderr.read().decode() if proc.stderr else ""
    out = run_suite(suite, db, workers=2, backend=FAKE, progress=False, resume=True)
    assert out.skipped == kept and out.done == total - kept
    with sqlite3.connect(db) as conn:
        assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        assert duplicate_keys(conn) == []
    run_suite(suite, tmp_path / "ref.db", workers=2, backend=FAKE, progress=False)
    assert _results(db) == _results(tmp_path / "ref.db")


def test_a_crashing_run_is_recorded_and_the_bench_goes_on(tmp_path: Path) -> None:
    suite = load_suite(
        bench_fake.make_suite(tmp_path, runs=6, planners=("mt-rrt",), maps=("open",), params={"fake_fail": True})
    )
    out = run_suite(suite, tmp_path / "b.db", workers=1, backend=FAKE, progress=False)
    crashed = [j for j in jobs(suite) if j.seed % 7 == 0]
    assert len(out.errors) == len(crashed)
    with BenchDatabase(tmp_path / "b.db") as db:
        rows = read_runs(db.conn)
    assert len(rows) == 6
    assert sorted(r["run_index"] for r in rows if r["status"] == Status.CRASH) == sorted(j.run for j in crashed)


def test_peers_are_skipped_with_a_message_without_ompl(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from mtrrt.bench import peers

    monkeypatch.setattr(peers, "ompl_missing", lambda: "OMPL peers skipped: no ompl")
    suite = load_suite(
        bench_fake.make_suite(tmp_path, runs=2, maps=("open",), peers={"planners": ["control_RRT"], "runs": 2})
    )
    out = run_suite(suite, tmp_path / "b.db", workers=1, backend=FAKE, progress=False)
    assert out.peers_skipped == "OMPL peers skipped: no ompl"
    assert out.done == 6
    with BenchDatabase(tmp_path / "b.db") as db:
        assert {r["planner"] for r in read_runs(db.conn)} == {"rrt", "b2u-rrt", "mt-rrt"}


def test_progress_lines_when_not_a_tty(tmp_path: Path) -> None:
    import io

    suite = load_suite(bench_fake.make_suite(tmp_path, runs=2, maps=("open",)))
    buf = io.StringIO()
    run_suite(suite, tmp_path / "b.db", workers=1, backend=FAKE, stream=buf)
    lines = buf.getvalue().splitlines()
    assert lines and lines[-1].startswith("bench: 6/6 runs 100%")
    assert "\r" not in buf.getvalue()

"""OMPL compatibility: OMPL's own ompl_benchmark_statistics.py reads our benchmark log
into a database with the same runs; OMPL's control planners solve the identical problem.

Needs the `peers` extra: pip install "ompl==2.0.1".
"""

from __future__ import annotations

import importlib.util
import math
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mtrrt.bench.database import BenchDatabase, read_runs
from mtrrt.bench.ompl_log import write_logs
from mtrrt.bench.runner import Backend, run_suite
from mtrrt.bench.suite import load_suite

import bench_fake

FAKE = Backend.from_module("bench_fake")


def _ompl_script() -> Path:
    spec = importlib.util.find_spec("ompl")
    assert spec is not None and spec.submodule_search_locations, (
        "the OMPL tests need the ompl wheel: pip install 'ompl==2.0.1'"
    )
    script = Path(next(iter(spec.submodule_search_locations))) / "ompl_benchmark_statistics.py"
    assert script.is_file(), script
    return script


def test_ompl_benchmark_statistics_reads_our_log(tmp_path: Path) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=3))
    out = run_suite(suite, tmp_path / "ours.db", workers=2, backend=FAKE, progress=False)
    with BenchDatabase(tmp_path / "ours.db") as db:
        logs = write_logs(db.conn, out.ids.experiments, tmp_path / "tiny.log")
        ours = read_runs(db.conn)
        our_exp = {
            r[0]: r
            for r in db.conn.execute(
                "SELECT name, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, seed, setup, "
                "suite, map, problem FROM experiments"
            )
        }
        our_cfg = set(db.conn.execute("SELECT name, settings FROM plannerConfigs"))
        our_enums = set(db.conn.execute("SELECT * FROM enums"))
    assert [p.name for p in logs] == ["tiny.open.log", "tiny.wall.log"]

    proc = subprocess.run(
        [sys.executable, str(_ompl_script()), *map(str, logs), "-d", str(tmp_path / "ompl.db")],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr

    conn = sqlite3.connect(tmp_path / "ompl.db")
    theirs = read_runs(conn)
    assert len(theirs) == len(ours) == 2 * 3 * 3

    def key(r: dict) -> tuple:
        return (r["map"], r["planner"], r["run_index"])

    theirs_by = {key(r): r for r in theirs}
    assert set(theirs_by) == {key(r) for r in ours}
    for r in ours:
        t = theirs_by[key(r)]
        for col, v in r.items():
            if col in ("id", "experimentid", "plannerid"):
                continue
            assert t.get(col) == v, (key(r), col, t.get(col), v)
    for row in conn.execute(
        "SELECT name, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, "
        "seed, setup, suite, map, problem FROM experiments"
    ):
        assert row == our_exp[row[0]]
    assert set(conn.execute("SELECT name, settings FROM plannerConfigs")) == our_cfg
    assert set(conn.execute("SELECT * FROM enums")) == our_enums
    # OMPL's script also computed its views over our runs
    assert conn.execute("SELECT COUNT(*) FROM bestPlannerConfigs").fetchone()[0] == 3
    conn.close()


def _step(state: np.ndarray, v: float, w: float, d: float) -> np.ndarray:
    x, y, th = state[:3]
    if abs(w) < 1e-12:
        return np.array([x + v * math.cos(th) * d, y + v * math.sin(th) * d])
    return np.array(
        [x + v / w * (math.sin(th + w * d) - math.sin(th)), y - v / w * (math.cos(th + w * d) - math.cos(th))]
    )


@pytest.mark.parametrize("planner", ["control_RRT", "control_KPIECE1"])
def test_ompl_peer_solves_the_identical_problem(tmp_path: Path, planner: str) -> None:
    from mtrrt.bench.peers import ompl_missing, solve_peer

    assert ompl_missing() is None, ompl_missing()
    suite = load_suite(bench_fake.make_suite(tmp_path, maps=("wall",)))
    problem = FAKE.resolve("load_problem")(str(suite.maps[0].path))
    world = FAKE.resolve("native_world")(problem.map)
    robot = FAKE.resolve("native_robot")(problem.robot)
    values, path, controls = solve_peer(problem, planner, 11, {"time_limit": 10.0}, world, robot)
    assert values["solved"] and values["status"] == 6, values
    assert values["invalid_connections"] > 0  # arcs into the wall were rejected
    assert values["collision_checks"] > values["invalid_connections"]
    assert values["graph_states"] >= len(path) > 1
    r = problem.robot
    assert np.allclose(path[0, :3], problem.start) and path[0, 3] == max(r.v_min, 0.0)
    assert math.hypot(path[-1, 0] - problem.goal.x, path[-1, 1] - problem.goal.y) <= problem.goal.radius
    for i, (v, w, d) in enumerate(controls):
        assert d == pytest.approx(r.dt)
        assert r.v_min - 1e-9 <= v <= r.v_max + 1e-9 and abs(w) <= r.omega_max + 1e-9
        assert abs(v - path[i, 3]) <= r.a_v * d + 1e-9 and abs(w - path[i, 4]) <= r.a_omega * d + 1e-9
        assert np.allclose(_step(path[i], v, w, d), path[i + 1, :2], atol=1e-9)  # our unicycle arc
        assert world.motion_valid(robot, *path[i, :3], v, w, d)  # our check accepts every arc
    assert values["solution_length"] == pytest.approx(float(np.sum(controls[:, 0] * controls[:, 2])))


def test_bench_runs_peers_beside_ours(tmp_path: Path) -> None:
    suite = load_suite(
        bench_fake.make_suite(
            tmp_path,
            runs=2,
            maps=("wall",),
            peers={"planners": ["control_RRT", "control_KPIECE1"], "runs": 2, "params": {"time_limit": 5.0}},
        )
    )
    out = run_suite(suite, tmp_path / "b.db", workers=2, backend=FAKE, progress=False)
    assert out.peers_skipped is None and out.errors == []
    with BenchDatabase(tmp_path / "b.db") as db:
        rows = read_runs(db.conn, out.ids)
    peers = [r for r in rows if r["planner"].startswith("control_")]
    assert len(peers) == 4 and all(r["solved"] for r in peers)
    assert all(r["iterations"] is None and r["time"] > 0 for r in peers)

"""The bench with the real planner (mtrrt.plan and the native World) on a bundled map."""

from __future__ import annotations

from pathlib import Path

import pytest

from mtrrt.bench.database import BenchDatabase, read_runs
from mtrrt.bench.runner import run_suite
from mtrrt.bench.suite import parse_suite
from mtrrt.bounds import bounds
from mtrrt.problem import load_problem

REPO = Path(__file__).resolve().parents[1]
DETERMINISTIC = (
    "seed",
    "solved",
    "status",
    "solution_length",
    "graph_states",
    "invalid_connections",
    "iterations",
    "collision_checks",
    "time_limit_reached",
)


def _suite(tmp_path: Path, peers: bool = False) -> object:
    text = f"""
name: real
runs: 2
maps: [{REPO / "maps" / "room.png"}]
planners: [rrt, b2u-rrt, mt-rrt]
params: {{time_limit: 20.0, max_iterations: 50000}}
""" + ("peers: {planners: [control_RRT], runs: 1, params: {time_limit: 20.0}}\n" if peers else "")
    return parse_suite(text, tmp_path / "real.yaml")


def _rows(db: Path) -> dict:
    with BenchDatabase(db) as d:
        return {(r["planner"], r["run_index"]): tuple(r[c] for c in DETERMINISTIC) for r in read_runs(d.conn)}


def test_real_planner_results_do_not_depend_on_workers(tmp_path: Path) -> None:
    suite = _suite(tmp_path)
    run_suite(suite, tmp_path / "one.db", workers=1, progress=False)
    run_suite(suite, tmp_path / "two.db", workers=2, progress=False)
    one, two = _rows(tmp_path / "one.db"), _rows(tmp_path / "two.db")
    assert len(one) == 6 and one == two
    assert all(v[1] for v in one.values())  # the room is solved within the budget
    with BenchDatabase(tmp_path / "one.db") as d:
        runs = read_runs(d.conn)
    mt = [r for r in runs if r["planner"] == "mt-rrt"]
    assert all(r["heuristic_trees_created"] >= 1 for r in mt)  # planner extras are kept
    # Each solved run over its problem's lower bounds, the same bounds for every run.
    room = bounds(load_problem(REPO / "maps" / "room.png"))
    for r in runs:
        assert r["length_ratio"] == pytest.approx(r["solution_length"] / room.length) and r["length_ratio"] >= 1
        assert r["duration_ratio"] == pytest.approx(r["duration_s"] / room.duration) and r["duration_ratio"] >= 1


def test_real_world_for_the_ompl_peer(tmp_path: Path) -> None:
    out = run_suite(_suite(tmp_path, peers=True), tmp_path / "p.db", workers=2, progress=False)
    assert out.errors == [] and out.peers_skipped is None
    with BenchDatabase(tmp_path / "p.db") as d:
        (peer,) = [r for r in read_runs(d.conn) if r["planner"] == "control_RRT"]
    assert peer["solved"] == 1 and peer["invalid_connections"] > 0 and peer["solution_length"] > 0

"""The CLI: `mtrrt plan ... --json` carries everything needed to re-check the path."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

from mtrrt.maps import load_map
from mtrrt.problem import Footprint, Goal, Robot

import conftest
from checker import check_path
from conftest import MAPS

CLI = [sys.executable, "-m", "mtrrt"]


def test_plan_json_rechecks_without_the_planner(tmp_path: Path) -> None:
    plot = tmp_path / "maze.png"
    out = subprocess.run(
        [*CLI, "plan", str(MAPS / "maze.png"), "--planner", "rrt", "--json", "--plot", str(plot)],
        capture_output=True,
        text=True,
        check=True,
    )
    doc = json.loads(out.stdout)
    for key in (
        "solved",
        "planner",
        "seed",
        "map",
        "robot",
        "start",
        "goal",
        "preset",
        "path",
        "controls",
        "stats",
    ):
        assert key in doc
    assert doc["solved"] and doc["planner"] == "rrt"
    for key in ("time_s", "trajectory_length", "invalid_connections", "iterations", "nodes", "collision_checks"):
        assert key in doc["stats"]
    assert {"source", "width", "height", "resolution", "origin", "rule"} <= set(doc["map"])
    fp = doc["robot"]["footprint"]
    assert fp == {"type": "disk", "radius": 4.0}
    robot = Robot(Footprint.disk(fp["radius"]), **{k: v for k, v in doc["robot"].items() if k != "footprint"})
    import numpy as np

    bad = check_path(
        load_map(doc["map"]["source"]),
        robot,
        np.array(doc["path"]),
        np.array(doc["controls"]),
        doc["start"],
        Goal(**doc["goal"]),
    )
    assert not bad, bad[:3]
    assert plot.stat().st_size > 10_000


def test_overrides_and_errors(tmp_path: Path) -> None:
    out = subprocess.run(
        [
            *CLI,
            "plan",
            str(MAPS / "room.png"),
            "--start",
            "30",
            "30",
            "0",
            "--goal",
            "60",
            "30",
            "--goal-radius",
            "5",
            "--radius",
            "3",
            "--v-max",
            "10",
            "--seed",
            "4",
            "--json",
            "--param",
            "connect_radius=15",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    doc = json.loads(out.stdout)
    assert doc["start"] == [30.0, 30.0, 0.0] and (doc["goal"]["x"], doc["goal"]["y"]) == (60.0, 30.0)
    assert doc["goal"]["radius"] == 5.0
    assert doc["robot"]["footprint"]["radius"] == 3.0 and doc["robot"]["v_max"] == 10.0
    assert doc["params"]["connect_radius"] == 15
    assert max(abs(row[3]) for row in doc["path"]) <= 10.0
    bad = subprocess.run([*CLI, "plan", str(tmp_path / "none.png")], capture_output=True, text=True)
    assert bad.returncode == 2 and "none.png" in bad.stderr and "Traceback" not in bad.stderr
    bad = subprocess.run([*CLI, "plan", str(MAPS / "room.png"), "--time-limit", "-3"], capture_output=True, text=True)
    assert bad.returncode == 2 and "time_limit" in bad.stderr and "-3" in bad.stderr


def test_ctrl_c_stops_a_long_plan() -> None:
    # An unreachable goal radius would be rejected, so use a budget that would take minutes.
    # The CLI's main() runs after "ready", so the signal lands in it, not in the imports
    # (which on a loaded machine can take longer than any fixed wait).
    argv = ["plan", str(MAPS / "maze.png"), "--planner", "rrt", "--goal-radius", "0.01"]
    # Without the goal approach a 0.01 px goal takes minutes (with it, about a second).
    argv += ["--param", "approach_bias=0", "--param", "brake_to_goal=off"]
    argv += ["--max-iterations", "1000000000000", "--time-limit", "600"]
    run_main = (
        f"{conftest.DEFAULT_SIGINT}; import sys, mtrrt.cli; print('ready', flush=True); "
        f"sys.exit(mtrrt.cli.main({argv!r}))"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", run_main],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(1.0)  # into loading the map or planning; either must stop
    _, err = conftest.interrupt(proc, timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err

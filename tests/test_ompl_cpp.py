"""The C++ OMPL driver (benches/ompl_cpp) on the car: its paths pass our independent checker,
and its Reeds–Shepp reference is no longer than any path of ours on the same scene.

Optional: needs OMPL's C++ library (`apt-get install libompl-dev`); the driver is built here.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mtrrt

from checker import check_path
from conftest import ROOT

HERE = ROOT / "benches" / "ompl_cpp"


@pytest.fixture(scope="module")
def driver() -> Path:
    if shutil.which("pkg-config") is None or subprocess.run(["pkg-config", "--exists", "ompl"]).returncode != 0:
        pytest.skip("OMPL's C++ library is not installed (apt-get install libompl-dev): the comparison is optional")
    subprocess.run(["make", "-s", "-C", str(HERE)], check=True, capture_output=True, timeout=600)
    return HERE / "driver"


def run_driver(driver: Path, header: Path, planner: str, *extra: str) -> dict[str, str]:
    cmd = [str(driver), str(header), "--planner", planner, "--seed", "1", *extra]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=120).stdout
    return dict(item.split("=", 1) for item in out.split())


def export(problem: Path, out: Path) -> Path:
    cmd = [sys.executable, str(HERE / "export.py"), str(problem), str(out)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=120)
    return out / "problem.txt"


def test_car_paths_of_the_control_planners_pass_our_checker(driver: Path, tmp_path: Path) -> None:
    path = ROOT / "maps" / "car" / "bay.problem.yaml"
    header = export(path, tmp_path / "bay")
    problem = mtrrt.load_problem(path)
    row = run_driver(driver, header, "SST", "--time-limit", "10", "--path", str(tmp_path / "path.txt"))
    assert row["solved"] == "1" and row["checked"] == "1", row
    states = np.loadtxt(tmp_path / "path.txt")
    assert states.shape[1] == 6  # x y theta v omega phi
    controls = np.column_stack([states[1:, 3], states[1:, 5], np.full(len(states) - 1, problem.robot.dt)])
    assert check_path(problem.map, problem.robot, states, controls, problem.start, problem.goal) == []


def test_reeds_shepp_reference_is_no_longer_than_our_paths(driver: Path, tmp_path: Path) -> None:
    path = ROOT / "maps" / "car" / "dead-end.problem.yaml"
    header = export(path, tmp_path / "dead-end")
    row = run_driver(driver, header, "RS-RRTstar", "--time-limit", "2")
    assert row["solved"] == "1", row
    reference = float(row["final_length"])
    assert 0 < reference <= float(row["length"])
    problem = mtrrt.load_problem(path)
    ours = mtrrt.plan(problem, "rrt", seed=0, time_limit=10.0)
    assert ours.solved
    # the geometric curve ignores speed and steering-rate limits: a car path is no shorter
    # (with a little slack for the reference's own conservative footprint margin)
    assert ours.trajectory_length >= 0.97 * reference


def test_the_unicycle_rejects_the_reeds_shepp_reference(driver: Path, tmp_path: Path) -> None:
    header = export(ROOT / "maps" / "maze.png", tmp_path / "maze")
    proc = subprocess.run([str(driver), str(header), "--planner", "RS-RRTstar"], capture_output=True, text=True)
    assert proc.returncode != 0 and "needs a car" in proc.stderr


def test_sst_costs_the_time_driven_under_the_duration_objective(driver: Path, tmp_path: Path) -> None:
    path = ROOT / "maps" / "room.problem.yaml"
    header = export(path, tmp_path / "room")
    problem = mtrrt.load_problem(path)
    dump = tmp_path / "path.txt"
    row = run_driver(driver, header, "SST", "--time-limit", "3", "--objective", "duration", "--path", str(dump))
    assert row["objective"] == "duration" and row["solved"] == "1", row
    steps = len(np.loadtxt(dump)) - 1  # one state a step
    assert float(row["cost"]) == pytest.approx(steps * problem.robot.dt, rel=1e-6)
    assert float(row["final_cost"]) <= float(row["cost"])
    # Under the default objective the cost is the length, as before.
    row = run_driver(driver, header, "SST", "--time-limit", "3")
    assert row["objective"] == "length" and float(row["cost"]) == pytest.approx(float(row["length"]), rel=1e-3)

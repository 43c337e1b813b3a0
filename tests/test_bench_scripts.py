"""The measurement scripts the README documents run, on a small budget, and report what
they promise."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import MAPS

SCRIPTS = Path(__file__).resolve().parents[1] / "benches" / "scripts"


def run(script: str, *args: str) -> str:
    done = subprocess.run(
        [sys.executable, str(SCRIPTS / script), *args], capture_output=True, text=True, timeout=300, check=False
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_many_reports_scaling_identity_and_overhead() -> None:
    out = run("many.py", str(MAPS / "maze.problem.yaml"), "--queries", "6", "--rounds", "2", "--max-iterations", "300")
    rounds = re.findall(r"identical (\w+), solved (\d+)/6", out)
    assert rounds == [("True", rounds[0][1])] * 2
    assert re.search(r"median of 2 rounds, 6 queries: 2 threads / 1 thread = [\d.]+x; overhead per query", out)


def test_call_cost_reports_every_stage() -> None:
    out = run("call_cost.py", str(MAPS / "maze.problem.yaml"), "--calls", "20")
    for stage in ("world:", "parameters:", "result:", "native call beyond solve", "mtrrt.plan", "plan_many"):
        assert re.search(rf"{re.escape(stage)}.* [\d.]+ us", out), stage


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="instructions.py counts with valgrind, not installed")
def test_instructions_counts_per_iteration_and_lists_the_top_functions() -> None:
    out = run("instructions.py", str(MAPS / "maze.problem.yaml"), "rrt", "--seeds", "1", "--top", "3")
    total = re.search(r"seeds 1: ([\d.]+) G, (\d+) per iteration", out)
    assert total and float(total.group(1)) > 0 and int(total.group(2)) > 100, out
    assert len(re.findall(r"^  [\d,]+ \( *[\d.]+%\) ", out, re.M)) == 3, out


def test_smoothing_reports_ratios_to_the_bounds() -> None:
    out = run(
        "smoothing.py", str(MAPS / "room.problem.yaml"), "--planners", "rrt", "--seeds", "2", "--smooth-time", "0.1"
    )
    (row,) = re.findall(
        r"\| \S+room\.problem\.yaml \| rrt \| (\d)/2 \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|", out
    )
    solved, ratios = int(row[0]), [float(x) for x in row[1:]]
    assert solved == 2 and all(x >= 1.0 for x in ratios)
    assert ratios[1] <= ratios[0]  # smoothed for duration: never slower


def test_improvement_reports_first_and_budget_ratios() -> None:
    out = run(
        "improvement.py",
        str(MAPS / "dynamics" / "door.problem.yaml"),
        "--planners",
        "rrt",
        "sst",
        "--seeds",
        "2",
        "--budgets",
        "0.5",
        "1",
    )
    rows = re.findall(
        r"\| \S+door\.problem\.yaml \| (rrt|sst) \| (\d)/2 \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|", out
    )
    assert [r[0] for r in rows] == ["rrt", "sst"], out
    for _, solved, *ratios in rows:
        first, by_half, by_one, length = (float(x) for x in ratios)
        assert int(solved) == 2 and min(first, by_half, by_one, length) >= 1.0
        assert first >= by_half >= by_one  # the best so far never gets worse

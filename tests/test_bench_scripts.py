"""The measurement scripts the README documents run, on a small budget, and report what
they promise."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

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

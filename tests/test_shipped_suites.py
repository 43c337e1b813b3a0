"""Every shipped suite runs end to end through the CLI, one run each, figures included:
what `mtrrt bench SUITE` does for a user, database, tables and figures checked."""

from __future__ import annotations

import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from mtrrt.bench.suite import load_suite

SUITES = ("paper", "hard", "dynamics", "car", "trailer", "improve")
OUTPUTS = ("table.md", "table.csv", "solved.png", "boxplots.png", "fig2.png", "fig3.png")


@pytest.mark.slow
@pytest.mark.parametrize("name", SUITES)
def test_shipped_suite_runs_end_to_end(name: str, tmp_path: Path) -> None:
    out = tmp_path / name
    # Short budgets: this checks the way through the bench, not the planners' results.
    budgets = ["--time-limit", "1", "--max-iterations", "50000"]
    cmd = [sys.executable, "-m", "mtrrt", "bench", name, "--runs", "1", "--workers", "2", "--out", str(out)]
    run = subprocess.run([*cmd, *budgets, "--quiet"], capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr[-3000:]
    for file in OUTPUTS:
        assert (out / file).stat().st_size > 0, file
    suite = load_suite(name)
    with sqlite3.connect(out / f"{name}.db") as db:
        runs = db.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
        crashed = db.execute("SELECT COUNT(*) FROM runs WHERE status = 7").fetchone()[0]
    ours = len(suite.ours) * len(suite.maps)
    assert runs >= ours, f"{runs} runs in the database, {ours} of ours expected"
    assert crashed == 0
    table = (out / "table.md").read_text()
    for planner in suite.ours:
        assert planner.label in table

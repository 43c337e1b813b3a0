"""Which build made a result: one version (Cargo.toml's) everywhere, and the commit, in the
CLI, the --json output and the bench database."""

from __future__ import annotations

import json
import re
import sqlite3
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import mtrrt
from mtrrt import provenance

from conftest import MAPS, ROOT

CLI = [sys.executable, "-m", "mtrrt"]


def test_one_version_from_cargo_toml() -> None:
    cargo = re.search(r'^version = "([^"]+)"', (ROOT / "Cargo.toml").read_text(), re.M)
    assert cargo is not None
    assert mtrrt.__version__ == cargo.group(1) == version("mtrrt")
    assert 'version = "' not in (ROOT / "pyproject.toml").read_text().split("[project]")[1].split("[")[0]


def test_commit_names_a_build() -> None:
    assert re.fullmatch(r"[0-9a-f]{12}(-dirty)?|unknown", mtrrt.__commit__), mtrrt.__commit__
    assert provenance.label().startswith(f"mtrrt {mtrrt.__version__}")
    if mtrrt.__commit__ != "unknown":
        assert provenance.label() == f"mtrrt {mtrrt.__version__}+{mtrrt.__commit__.replace('-', '.')}"


def test_cli_version() -> None:
    out = subprocess.run([*CLI, "--version"], capture_output=True, text=True, check=True).stdout
    assert out.strip() == f"mtrrt {mtrrt.__version__} (commit {mtrrt.__commit__})"


def test_json_output_records_the_build() -> None:
    out = subprocess.run(
        [*CLI, "plan", str(MAPS / "clutter.png"), "--planner", "rrt", "--json"], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["mtrrt"] == {"version": mtrrt.__version__, "commit": mtrrt.__commit__}


def test_bench_database_records_the_build(tmp_path: Path) -> None:
    import bench_fake

    suite = bench_fake.make_suite(tmp_path)
    out = tmp_path / "out"
    done = subprocess.run(
        [*CLI, "bench", str(suite), "--runs", "1", "--workers", "1", "--no-figures", "--quiet", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    (db,) = out.glob("*.db")
    with sqlite3.connect(db) as conn:
        versions = {v for (v,) in conn.execute("SELECT version FROM experiments")}
    assert versions == {provenance.label()}

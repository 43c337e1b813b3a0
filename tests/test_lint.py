"""The Python sources stay ruff-clean and type-check with mypy (the dev extra installs both)."""

from __future__ import annotations

import subprocess
import sys

from conftest import ROOT


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True)


def test_ruff() -> None:
    out = _run("ruff", "check", "python", "tests", "maps", "tools", "benches")
    assert out.returncode == 0, out.stdout + out.stderr
    out = _run("ruff", "format", "--check", "python", "tests", "maps", "tools", "benches")
    assert out.returncode == 0, out.stdout + out.stderr


def test_mypy() -> None:
    out = _run("mypy", "python/mtrrt")
    assert out.returncode == 0, out.stdout + out.stderr


def test_native_stub_matches_the_binary() -> None:
    """`python/mtrrt/_core.pyi` declares what the built module has (mypy's stubtest)."""
    out = _run("mypy.stubtest", "mtrrt._core")
    assert out.returncode == 0, out.stdout + out.stderr


def test_files_and_functions_stay_within_the_house_limits() -> None:
    """No file over 800 lines and no function over 80, Rust or Python (tools/sizes.py)."""
    out = subprocess.run([sys.executable, "tools/sizes.py"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
MAPS = ROOT / "maps"
BUNDLED = ("room", "clutter", "maze")
sys.path.insert(0, str(Path(__file__).resolve().parent))  # for `import checker`


@pytest.fixture(scope="session")
def bundled() -> dict:
    import mtrrt

    return {name: mtrrt.load_problem(MAPS / f"{name}.png") for name in BUNDLED}

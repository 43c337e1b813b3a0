"""Trajectory export: time-stamped states at the control rate, as a controller consumes them."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

from mtrrt.planning import Result

COLUMNS = ("t", "x", "y", "theta", "v", "omega")
SUFFIXES = (".csv", ".json")


def check_file(path: str | os.PathLike[str]) -> Path:
    """The trajectory file as a Path; a ValueError unless it ends in .csv or .json."""
    p = Path(path)
    if p.suffix.lower() not in SUFFIXES:
        raise ValueError(f"--trajectory must end in .csv or .json, got {str(path)!r}")
    return p


def write_trajectory(result: Result, path: str | os.PathLike[str]) -> None:
    """Writes `result.trajectory()` as CSV (a header row, then one row a state) or as JSON
    (`{"columns": [...], "rows": [[...], ...], "approximate": bool}`), by the file's suffix."""
    p = check_file(path)
    rows = result.trajectory().tolist()
    columns = (*COLUMNS, "phi", "beta")[: len(rows[0]) if rows else len(COLUMNS)]
    suffix = p.suffix.lower()
    if suffix == ".csv":
        with p.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(columns)
            w.writerows([[repr(v) for v in row] for row in rows])
    else:
        p.write_text(json.dumps({"columns": list(columns), "rows": rows, "approximate": result.approximate}))

"""Whether two benches got the same results: which run columns are outcomes and which
are measurements.

A run's outcome depends only on (problem, planner, parameters, seed) while the
iteration budget, not the clock, ends it, so it must not depend on the executor, the
number of workers or the order runs finished in. The *measurements* do:

* ``time`` (time to first solution, or the time spent) and ``peak_memory``, and every
  column named ``*_s`` or ``*_mb`` (the core names durations in seconds ``*_s``:
  ``elapsed_s``, ``solution_time_s``; ``*_mb`` for memory);
* the row ``id``s, which follow the order runs finished in, and the experiment and
  planner-config ids (runs are keyed by experiment name, planner name and run index).

Every other column of ``runs`` is an outcome, planner extras included, so that a new
column that is not reproducible shows up as a difference instead of being skipped.
``python -m mtrrt.bench.compare A.db B.db`` prints the differences (exit status 1) or
says the outcomes are identical (0).
"""

from __future__ import annotations

import sqlite3
import sys
from pathlib import Path
from typing import Any

from .database import read_runs

__all__ = ["MEASURED", "differences", "is_measured", "outcomes"]

MEASURED = frozenset({"time", "peak_memory"})
MEASURED_SUFFIXES = ("_s", "_mb")
_IDS = frozenset({"id", "experimentid", "plannerid", "map", "planner"})

RunKey = tuple[str, str, int]


def is_measured(column: str) -> bool:
    """Whether ``column`` of ``runs`` is a measurement (a duration or memory), not an outcome."""
    return column in MEASURED or column.endswith(MEASURED_SUFFIXES)


def outcomes(db: str | Path | sqlite3.Connection) -> dict[RunKey, dict[str, Any]]:
    """Every run's outcome columns, keyed by (experiment name, planner name, run index)."""
    conn = db if isinstance(db, sqlite3.Connection) else sqlite3.connect(str(db))
    try:
        rows = read_runs(conn)
    finally:
        if conn is not db:
            conn.close()
    out: dict[RunKey, dict[str, Any]] = {}
    for r in rows:
        key = (str(r["map"]), str(r["planner"]), int(r["run_index"]))
        if key in out:
            raise ValueError(f"run {key} is in the database twice")
        out[key] = {k: v for k, v in r.items() if not is_measured(k) and k not in _IDS}
    return out


def differences(a: dict[RunKey, dict[str, Any]], b: dict[RunKey, dict[str, Any]], limit: int = 20) -> list[str]:
    """What differs between two :func:`outcomes` (at most ``limit`` lines); empty when identical.
    A column that one database lacks counts as NULL there."""
    out: list[str] = []
    for key in sorted(a.keys() - b.keys()):
        out.append(f"{key}: only in the first")
    for key in sorted(b.keys() - a.keys()):
        out.append(f"{key}: only in the second")
    for key in sorted(a.keys() & b.keys()):
        ra, rb = a[key], b[key]
        for col in sorted(ra.keys() | rb.keys()):
            if ra.get(col) != rb.get(col):
                out.append(f"{key} {col}: {ra.get(col)!r} != {rb.get(col)!r}")
    return out[:limit] if limit else out


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print("usage: python -m mtrrt.bench.compare A.db B.db", file=sys.stderr)
        return 2
    a, b = (outcomes(Path(x)) for x in args)
    diff = differences(a, b, limit=0)
    if diff:
        print(f"{len(diff)} difference(s) between {args[0]} and {args[1]}:")
        for line in diff[:50]:
            print("  " + line)
        return 1
    print(f"identical: {len(a)} runs, outcome columns equal (not compared: {', '.join(sorted(MEASURED))}, *_s, *_mb)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""OMPL benchmark log files (the text format ``ompl::tools::Benchmark`` writes).

``ompl_benchmark_statistics.py LOGFILE -d DB`` turns such a log into a database;
:func:`write_log` writes one from our database so the two agree run for run.  A log
holds one experiment, so a suite of several maps is written as several logs.
"""

from __future__ import annotations

import math
import sqlite3
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .database import STATUS_ENUM

__all__ = ["log_paths", "write_log", "write_logs"]

# Experiment columns that are not experiment properties in the log.
_EXPERIMENT_CORE = {
    "id",
    "name",
    "totaltime",
    "timelimit",
    "memorylimit",
    "runcount",
    "version",
    "hostname",
    "cpuinfo",
    "date",
    "seed",
    "setup",
}


def _fmt(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        if math.isnan(value) or math.isinf(value):
            return ""
        return repr(value)
    return str(value)


def _block(text: str | None) -> list[str]:
    text = text or ""
    lines = text.splitlines()
    return ["<<<|", *lines, "|>>>"]


def _one_line(value: Any) -> str:
    return " ".join(str(value if value is not None else "").split())


def write_log(
    conn: sqlite3.Connection, experiment_id: int, path: str | Path, planner_ids: Sequence[int] | None = None
) -> Path:
    """Write experiment ``experiment_id`` (with the runs of ``planner_ids``, default all)
    as an OMPL benchmark log at ``path``."""
    conn.row_factory = sqlite3.Row
    try:
        exp = conn.execute("SELECT * FROM experiments WHERE id = ?", (experiment_id,)).fetchone()
        if exp is None:
            raise ValueError(f"no experiment with id {experiment_id}")
        exp = dict(exp)
        exp_types = {r[1]: r[2] for r in conn.execute("PRAGMA table_info(experiments)")}
        run_types = {r[1]: r[2] for r in conn.execute("PRAGMA table_info(runs)")}
        if planner_ids is None:
            planner_ids = [
                r[0]
                for r in conn.execute(
                    "SELECT DISTINCT plannerid FROM runs WHERE experimentid = ? ORDER BY plannerid",
                    (experiment_id,),
                )
            ]
        enums: dict[str, list[str]] = {}
        for name, _value, desc in conn.execute("SELECT name, value, description FROM enums ORDER BY name, value"):
            enums.setdefault(name, []).append(desc)
        enums.setdefault("status", list(STATUS_ENUM))

        version = str(exp.get("version") or "mtrrt 0.0.0").split()
        lib, ver = (version[0], version[-1]) if len(version) > 1 else ("mtrrt", version[0])
        lines = [f"{lib} version {ver}", f"Experiment {_one_line(exp['name']).replace(' ', '_')}"]
        props = [k for k in exp_types if k not in _EXPERIMENT_CORE and exp.get(k) is not None]
        lines.append(f"{len(props)} experiment properties")
        for k in props:
            lines.append(f"{k} {exp_types[k] or 'TEXT'} = {_one_line(exp[k])}")
        lines.append(f"Running on {_one_line(exp.get('hostname')) or 'unknown'}")
        lines.append(f"Starting at {_one_line(exp.get('date'))}")
        lines += _block(exp.get("setup"))
        lines += _block(exp.get("cpuinfo"))
        lines.append(f"{_one_line(exp.get('seed')) or '0'} is the random seed")
        lines.append(f"{_fmt(float(exp.get('timelimit') or 0.0))} seconds per run")
        lines.append(f"{_fmt(float(exp.get('memorylimit') or 0.0))} MB per run")
        lines.append(f"{int(exp.get('runcount') or 0)} runs per planner")
        lines.append(f"{_fmt(float(exp.get('totaltime') or 0.0))} seconds spent to collect the data")
        enum_cols = [k for k, t in run_types.items() if (t or "").upper() == "ENUM" and k in enums]
        lines.append(f"{len(enum_cols)} enum type" + ("s" if len(enum_cols) != 1 else ""))
        for k in enum_cols:
            lines.append("|".join([k, *enums[k]]))

        lines.append(f"{len(planner_ids)} planners")
        skip = {"id", "experimentid", "plannerid"}
        for pid in planner_ids:
            name, settings = conn.execute("SELECT name, settings FROM plannerConfigs WHERE id = ?", (pid,)).fetchone()
            lines.append(_one_line(name))
            common = [s for s in (settings or "").split("\n;") if s.strip()]
            lines.append(f"{len(common)} common properties")
            lines += [s.strip("\n") for s in common]
            runs = [
                dict(r)
                for r in conn.execute(
                    "SELECT * FROM runs WHERE experimentid = ? AND plannerid = ? ORDER BY run_index, id",
                    (experiment_id, pid),
                )
            ]
            cols = [k for k in run_types if k not in skip and any(r.get(k) is not None for r in runs)]
            lines.append(f"{len(cols)} properties for each run")
            lines += [f"{k.replace('_', ' ')} {run_types[k] or 'REAL'}" for k in cols]
            lines.append(f"{len(runs)} runs")
            for r in runs:
                lines.append("".join(f"{_fmt(r[k])}; " for k in cols))
            lines.append(".")
    finally:
        conn.row_factory = None
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def log_paths(path: str | Path, names: Sequence[str]) -> list[Path]:
    """Log file names for experiments ``names``: ``path`` itself for one experiment,
    else ``STEM.NAME.SUFFIX`` beside it for each."""
    path = Path(path)
    if len(names) == 1:
        return [path]
    suffix = path.suffix or ".log"
    stem = path.name[: -len(path.suffix)] if path.suffix else path.name
    return [path.with_name(f"{stem}.{n}{suffix}") for n in names]


def write_logs(
    conn: sqlite3.Connection,
    experiments: dict[str, int],
    path: str | Path,
    planner_ids: Sequence[int] | None = None,
) -> list[Path]:
    """Write one log per experiment (map name -> experiment id); returns the files."""
    names = list(experiments)
    paths = log_paths(path, names)
    return [write_log(conn, experiments[n], p, planner_ids) for n, p in zip(names, paths, strict=True)]

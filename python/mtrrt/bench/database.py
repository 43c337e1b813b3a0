"""Benchmark results in OMPL's benchmark database schema (SQLite).

The tables are exactly those ``ompl_benchmark_statistics.py`` creates (OMPL 2.0.1,
``ompl/_benchmark_statistics.py``): ``experiments``, ``plannerConfigs``, ``enums``,
``runs`` (one column per run property, added with ``ALTER TABLE`` as OMPL does) and
``progress``; the ``bestPlannerConfigs*`` views are computed the same way.  So Planner
Arena and OMPL's tools read the file.

One experiment is one map of one suite (``name`` = ``SUITE/MAP``); one planner config
is a planner label with its settings (``name = value\\n;`` lines, as OMPL stores them).
Property columns follow OMPL's names (``time``, ``solved``, ``status``, ``graph_states``,
``solution_length``...) plus ours (``invalid_connections``, ``iterations``,
``collision_checks``, ``peak_memory``, ``run_index``, ``seed`` and any numeric planner
extras).  The resume key is the unique index on (experimentid, plannerid, run_index):
every run is committed on its own, so a killed bench keeps its finished runs and a
resumed one neither repeats nor doubles any.
"""

from __future__ import annotations

import json
import math
import platform
import re
import socket
import sqlite3
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Self

from .status import Status
from .suite import MapSpec, PlannerSpec, Suite

__all__ = [
    "OMPL_SCHEMA",
    "BenchDatabaseError",
    "check_database",
    "RUN_COLUMNS",
    "STATUS_ENUM",
    "BenchDatabase",
    "Status",
    "column_name",
    "settings_string",
]

# Verbatim from OMPL 2.0.1's readBenchmarkLog (ompl/_benchmark_statistics.py).
OMPL_SCHEMA = """CREATE TABLE IF NOT EXISTS experiments
        (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
        totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER,
        version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT,
        date DATETIME, seed VARCHAR(24), setup TEXT);
        CREATE TABLE IF NOT EXISTS plannerConfigs
        (id INTEGER PRIMARY KEY AUTOINCREMENT,
        name VARCHAR(512) NOT NULL, settings TEXT);
        CREATE TABLE IF NOT EXISTS enums
        (name VARCHAR(512), value INTEGER, description TEXT,
        PRIMARY KEY (name, value));
        CREATE TABLE IF NOT EXISTS runs
        (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
        FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
        FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
        CREATE TABLE IF NOT EXISTS progress
        (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
        FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE)"""

# ompl::base::PlannerStatus, as OMPL 2.0.1's Benchmark writes the enum (values 0..9).
STATUS_ENUM = (
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Unknown status",
    "Unknown status",
)


# Run properties every bench declares, in the order they are written (OMPL type names).
RUN_COLUMNS: dict[str, str] = {
    "run_index": "INTEGER",
    "seed": "INTEGER",
    "time": "REAL",
    "solved": "BOOLEAN",
    "approximate_solution": "BOOLEAN",
    "status": "ENUM",
    "solution_length": "REAL",
    "solution_segments": "INTEGER",
    "graph_states": "INTEGER",
    "invalid_connections": "INTEGER",
    "iterations": "INTEGER",
    "collision_checks": "INTEGER",
    "peak_memory": "REAL",
    "time_limit_reached": "BOOLEAN",
}
# `definition`: what the experiment's runs depend on (JSON), compared on resume.
EXPERIMENT_EXTRA = {"suite": "TEXT", "map": "TEXT", "problem": "TEXT", "definition": "TEXT"}
RESERVED = {"id", "experimentid", "plannerid"}
_COLUMN_RE = re.compile(r"[^a-z0-9]+")


def column_name(key: str) -> str:
    """A run property's column: lower case, words joined by single ``_`` (OMPL joins the
    words of a log property name with ``_``, so ``graph states`` becomes ``graph_states``)."""
    name = _COLUMN_RE.sub("_", key.lower()).strip("_")
    if not name or name[0].isdigit():
        name = "p_" + name
    return name


def settings_string(params: Mapping[str, Any]) -> str:
    """Planner settings the way OMPL stores them: ``"name = value\\n;"`` per line, sorted."""
    return "".join(f"{k} = {_fmt_setting(params[k])}\n;" for k in sorted(params))


def _fmt_setting(v: Any) -> str:
    if isinstance(v, bool):
        return "1" if v else "0"
    return str(v)


def _sql_type(value: Any) -> str | None:
    import numbers

    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return "BOOLEAN"
    if isinstance(value, numbers.Integral):
        return "INTEGER"
    if isinstance(value, numbers.Real):
        return "REAL"
    return None


def _cpuinfo() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip() + "\n"
    except OSError:
        pass
    return (platform.processor() or platform.machine()) + "\n"


def _version() -> str:
    from mtrrt import provenance

    return provenance.label()


class BenchDatabaseError(ValueError):
    """The database cannot be opened, or cannot be resumed with this suite (the message
    names the file and what differs)."""


def definition(suite: Suite, m: MapSpec) -> dict[str, Any]:
    """What the runs of map `m` depend on besides their index: the suite's seed, the map
    entry and each planner's settings (how many runs there are is not part of it)."""
    return {"seed": suite.seed, "map": m.key, "planners": {p.label: _settings(p) for p in suite.planners}}


def _settings(spec: PlannerSpec) -> dict[str, Any]:
    preset = {} if spec.peer or spec.preset == "default" else {"preset": spec.preset}
    return {"planner": spec.planner, **preset, **spec.params}


def _difference(stored: Mapping[str, Any], current: Mapping[str, Any]) -> str | None:
    """The first field that differs, as 'FIELD: the database has A, the suite has B'.
    Planners only one of them has are no difference (a resume may add or drop one)."""
    for key in ("seed", "map"):
        if stored.get(key) != current.get(key):
            return f"{key}: the database has {stored.get(key)!r}, the suite has {current.get(key)!r}"
    theirs = stored.get("planners", {})
    for label, now in current.get("planners", {}).items():  # in the suite's order
        before = theirs.get(label)
        if before is None:
            continue
        for name in sorted({*before, *now}):
            if before.get(name) != now.get(name):
                return (
                    f"planner {label!r} {name}: the database has {before.get(name)!r}, the suite has {now.get(name)!r}"
                )
    return None


def check_database(path: Path, suite: Suite, *, resume: bool) -> None:
    """Before a bench, without creating anything: `path` can be its database, and when
    resuming, one of this suite (see `BenchDatabase.check_resume`)."""
    if path.is_dir():
        raise BenchDatabaseError(f"the bench database {path} is a directory; name a file")
    if path.exists():
        with BenchDatabase(path) as db:
            if resume:
                db.check_resume(suite)


@dataclass(frozen=True)
class SuiteIds:
    """Row ids of a suite in the database: experiment per map, config per planner label."""

    experiments: dict[str, int]  # map name -> experiments.id
    planners: dict[str, int]  # planner label -> plannerConfigs.id


class BenchDatabase:
    """An OMPL benchmark database being written by a bench."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.is_dir():
            raise BenchDatabaseError(f"the bench database {self.path} is a directory; name a file")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self.conn = sqlite3.connect(str(self.path), timeout=60.0)
            self.conn.execute("PRAGMA foreign_keys = ON")
            self.conn.executescript(OMPL_SCHEMA)
        except sqlite3.Error as exc:  # not a database, read-only, locked
            raise BenchDatabaseError(f"cannot open the bench database {self.path}: {exc}") from None
        self._runs_columns = self._columns("runs")
        self._add_columns("experiments", EXPERIMENT_EXTRA)
        self._add_columns("runs", RUN_COLUMNS)
        self.conn.execute(
            "CREATE UNIQUE INDEX IF NOT EXISTS mtrrt_run_key ON runs (experimentid, plannerid, run_index)"
        )
        cur = self.conn.execute("SELECT COUNT(*) FROM enums WHERE name = 'status'")
        if cur.fetchone()[0] == 0:
            self.conn.executemany(
                "INSERT INTO enums VALUES (?, ?, ?)",
                [("status", i, d) for i, d in enumerate(STATUS_ENUM)],
            )
        self.conn.commit()

    # -- schema helpers -------------------------------------------------------------

    def _columns(self, table: str) -> dict[str, str]:
        return {row[1]: row[2] for row in self.conn.execute(f"PRAGMA table_info({table})")}

    def _add_columns(self, table: str, columns: Mapping[str, str]) -> None:
        have = self._columns(table)
        for name, sqltype in columns.items():
            if name not in have:
                self.conn.execute(f'ALTER TABLE {table} ADD "{name}" {sqltype}')
        if table == "runs":
            self._runs_columns = self._columns("runs")

    def run_columns(self) -> dict[str, str]:
        """Property columns of ``runs`` (name -> declared type), in table order."""
        return {k: v for k, v in self._runs_columns.items() if k not in RESERVED}

    # -- a suite's rows -------------------------------------------------------------

    def begin_suite(self, suite: Suite, *, resume: bool, time_limit: float | None = None) -> SuiteIds:
        """Find or create the suite's experiments and planner configs.

        Without ``resume`` the suite's earlier experiments (and their runs) are deleted
        first, as ``ompl_benchmark_statistics.py`` replaces a database without ``-a``.
        """
        c = self.conn
        names = {m.name: f"{suite.name}/{m.name}" for m in suite.maps}
        if resume:
            self.check_resume(suite)
        else:
            c.execute(
                f"DELETE FROM experiments WHERE name IN ({','.join('?' * len(names))})",
                list(names.values()),
            )
            c.execute(
                "DELETE FROM plannerConfigs WHERE id NOT IN "
                "(SELECT DISTINCT plannerid FROM runs WHERE plannerid IS NOT NULL)"
            )
        if time_limit is None:
            limits = [float(p.params["time_limit"]) for p in suite.planners if "time_limit" in p.params]
            time_limit = max(limits) if limits else 0.0
        experiments: dict[str, int] = {}
        for m in suite.maps:
            row = c.execute(
                "SELECT id FROM experiments WHERE name = ? ORDER BY id LIMIT 1", (names[m.name],)
            ).fetchone()
            if row is not None:
                experiments[m.name] = row[0]
                c.execute(
                    "UPDATE experiments SET runcount = ?, timelimit = ? WHERE id = ?",
                    (suite.runs, time_limit, row[0]),
                )
                continue
            setup = suite.text if suite.text.endswith("\n") else suite.text + "\n"
            cur = c.execute(
                "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, "
                "version, hostname, cpuinfo, date, seed, setup, suite, map, problem, definition) "
                "VALUES (?, 0.0, ?, 0.0, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    names[m.name],
                    time_limit,
                    suite.runs,
                    _version(),
                    socket.gethostname(),
                    _cpuinfo(),
                    time.strftime("%Y-%m-%d %H:%M:%S"),
                    str(suite.seed),
                    setup,
                    suite.name,
                    m.key,
                    str(m.path),
                    json.dumps(definition(suite, m), sort_keys=True),
                ),
            )
            experiments[m.name] = int(cur.lastrowid or 0)
        planners = {p.label: self.planner_config(p) for p in suite.planners}
        c.commit()
        return SuiteIds(experiments, planners)

    def check_resume(self, suite: Suite) -> None:
        """Refuse to resume runs made with another definition of the suite: they would be
        kept as if made with this one. A database older than the `definition` column is
        checked on the seed and the map entry it has."""
        for m in suite.maps:
            row = self.conn.execute(
                "SELECT seed, map, definition FROM experiments WHERE name = ? ORDER BY id LIMIT 1",
                (f"{suite.name}/{m.name}",),
            ).fetchone()
            if row is None:
                continue
            seed, key, stored = row
            before = json.loads(stored) if stored else {"seed": _int_or_text(seed), "map": key}
            differs = _difference(before, definition(suite, m))
            if differs is not None:
                raise BenchDatabaseError(
                    f"cannot resume {self.path}: map {m.name!r} was benched with another definition of the suite, "
                    f"{differs} (run without --resume to start over, or give another --db)"
                )

    def planner_config(self, spec: PlannerSpec) -> int:
        """The plannerConfigs id for ``spec`` (looked up by name and settings, like OMPL)."""
        settings = settings_string(_settings(spec))
        row = self.conn.execute(
            "SELECT id FROM plannerConfigs WHERE name = ? AND settings = ?", (spec.label, settings)
        ).fetchone()
        if row is not None:
            return int(row[0])
        cur = self.conn.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)", (spec.label, settings))
        return int(cur.lastrowid or 0)

    def finished(self, ids: SuiteIds) -> set[tuple[str, str, int]]:
        """(map name, planner label, run index) of every run already in the database."""
        exp = {v: k for k, v in ids.experiments.items()}
        pl = {v: k for k, v in ids.planners.items()}
        out: set[tuple[str, str, int]] = set()
        for e, p, r in self.conn.execute("SELECT experimentid, plannerid, run_index FROM runs"):
            if e in exp and p in pl and r is not None:
                out.add((exp[e], pl[p], int(r)))
        return out

    def insert_run(
        self, experiment_id: int, planner_id: int, values: Mapping[str, Any], *, wall_time: float = 0.0
    ) -> int:
        """Insert one run and commit it. New numeric properties become new columns."""
        row: dict[str, Any] = {}
        new: dict[str, str] = {}
        for key, value in values.items():
            name = key if key in RUN_COLUMNS else column_name(key)
            if name in RESERVED:
                continue
            if value is not None and _sql_type(value) is None and name not in RUN_COLUMNS:
                continue  # non-numeric extras are not properties
            if name not in self._runs_columns:
                sqltype = _sql_type(value)
                if sqltype is None:
                    continue
                new[name] = sqltype
            row[name] = _to_sql(value)
        if new:
            self._add_columns("runs", new)
        cols = ["experimentid", "plannerid", *row]
        cur = self.conn.execute(
            f"INSERT INTO runs ({', '.join(_q(c) for c in cols)}) VALUES ({', '.join('?' * len(cols))})",
            [experiment_id, planner_id, *row.values()],
        )
        self.conn.execute(
            "UPDATE experiments SET totaltime = COALESCE(totaltime, 0) + ? WHERE id = ?",
            (float(wall_time), experiment_id),
        )
        self.conn.commit()
        return int(cur.lastrowid or 0)

    def compute_views(self) -> None:
        """OMPL's bestPlannerConfigs views (the SQL of ``computeViews``)."""
        s0 = (
            "SELECT plannerid, plannerConfigs.name AS plannerName, experimentid, solved, "
            "time AS total_time FROM plannerConfigs INNER JOIN experiments INNER JOIN runs "
            "ON plannerConfigs.id=runs.plannerid AND experiments.id=runs.experimentid"
        )
        s1 = (
            "SELECT plannerid, plannerName, experimentid, AVG(solved) AS avg_solved, "
            f"AVG(total_time) AS avg_total_time FROM ({s0}) GROUP BY plannerid, experimentid"
        )
        s2 = (
            "SELECT plannerid, experimentid, MIN(avg_solved) AS avg_solved, avg_total_time "
            f"FROM ({s1}) GROUP BY plannerName, experimentid ORDER BY avg_solved DESC, "
            "avg_total_time ASC"
        )
        c = self.conn
        c.execute("DROP VIEW IF EXISTS bestPlannerConfigsPerExperiment")
        c.execute(f"CREATE VIEW IF NOT EXISTS bestPlannerConfigsPerExperiment AS {s2}")
        s1 = (
            "SELECT plannerid, plannerName, AVG(solved) AS avg_solved, AVG(total_time) AS "
            f"avg_total_time FROM ({s0}) GROUP BY plannerid"
        )
        s2 = (
            "SELECT plannerid, MIN(avg_solved) AS avg_solved, avg_total_time FROM "
            f"({s1}) GROUP BY plannerName ORDER BY avg_solved DESC, avg_total_time ASC"
        )
        c.execute("DROP VIEW IF EXISTS bestPlannerConfigs")
        c.execute(f"CREATE VIEW IF NOT EXISTS bestPlannerConfigs AS {s2}")
        c.commit()

    # -- reading back -------------------------------------------------------------

    def runs(self, ids: SuiteIds | None = None) -> list[dict[str, Any]]:
        """Runs as dicts with ``map`` and ``planner`` added, ordered by map, planner, run."""
        return read_runs(self.conn, ids)

    def close(self) -> None:
        self.conn.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _int_or_text(value: Any) -> Any:
    try:
        return int(value)
    except (TypeError, ValueError):
        return value


def _q(name: str) -> str:
    return f'"{name}"'


def _to_sql(value: Any) -> Any:
    if value is None:
        return None
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return int(bool(value))
    if hasattr(value, "item"):  # numpy scalar
        value = value.item()
    if isinstance(value, float) and math.isnan(value):  # NaN -> NULL, as OMPL's reader does
        return None
    return value


def read_runs(conn: sqlite3.Connection, ids: SuiteIds | None = None) -> list[dict[str, Any]]:
    """Read runs joined with their experiment and planner names.

    With ``ids`` only that suite's current experiments and planner configs are read and
    ``map``/``planner`` are the suite's map names and planner labels; without, every
    run is read with ``map`` = experiment name and ``planner`` = planner config name.
    """
    conn.row_factory = sqlite3.Row
    try:
        rows = conn.execute(
            "SELECT runs.*, experiments.name AS _experiment, plannerConfigs.name AS _planner "
            "FROM runs JOIN experiments ON experiments.id = runs.experimentid "
            "JOIN plannerConfigs ON plannerConfigs.id = runs.plannerid "
            "ORDER BY runs.experimentid, runs.plannerid, runs.run_index, runs.id"
        ).fetchall()
    finally:
        conn.row_factory = None
    out = []
    exp = {v: k for k, v in ids.experiments.items()} if ids else None
    pl = {v: k for k, v in ids.planners.items()} if ids else None
    for r in rows:
        d = dict(r)
        if exp is not None and pl is not None:
            if d["experimentid"] not in exp or d["plannerid"] not in pl:
                continue
            d["map"], d["planner"] = exp[d["experimentid"]], pl[d["plannerid"]]
        else:
            d["map"], d["planner"] = d["_experiment"], d["_planner"]
        del d["_experiment"], d["_planner"]
        out.append(d)
    return out


def duplicate_keys(conn: sqlite3.Connection) -> list[tuple[Any, ...]]:
    """(experimentid, plannerid, run_index, count) of any doubled run; empty when sound."""
    return list(
        conn.execute(
            "SELECT experimentid, plannerid, run_index, COUNT(*) FROM runs "
            "GROUP BY experimentid, plannerid, run_index HAVING COUNT(*) > 1"
        )
    )

"""The database is OMPL's benchmark schema; a run reads back with its values."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from mtrrt.bench.database import (
    STATUS_ENUM,
    BenchDatabase,
    BenchDatabaseError,
    duplicate_keys,
    read_runs,
    settings_string,
)
from mtrrt.bench.suite import load_suite

import bench_fake

# Columns (name, declared type) of OMPL 2.0.1's tables, from ompl/_benchmark_statistics.py.
OMPL_TABLES = {
    "experiments": [
        ("id", "INTEGER"),
        ("name", "VARCHAR(512)"),
        ("totaltime", "REAL"),
        ("timelimit", "REAL"),
        ("memorylimit", "REAL"),
        ("runcount", "INTEGER"),
        ("version", "VARCHAR(128)"),
        ("hostname", "VARCHAR(1024)"),
        ("cpuinfo", "TEXT"),
        ("date", "DATETIME"),
        ("seed", "VARCHAR(24)"),
        ("setup", "TEXT"),
    ],
    "plannerConfigs": [("id", "INTEGER"), ("name", "VARCHAR(512)"), ("settings", "TEXT")],
    "enums": [("name", "VARCHAR(512)"), ("value", "INTEGER"), ("description", "TEXT")],
    "runs": [("id", "INTEGER"), ("experimentid", "INTEGER"), ("plannerid", "INTEGER")],
    "progress": [("runid", "INTEGER"), ("time", "REAL")],
}


def _columns(conn: sqlite3.Connection, table: str) -> list[tuple[str, str]]:
    return [(r[1], r[2]) for r in conn.execute(f"PRAGMA table_info({table})")]


def test_schema_is_ompls(tmp_path: Path) -> None:
    with BenchDatabase(tmp_path / "b.db") as db:
        for table, cols in OMPL_TABLES.items():
            have = _columns(db.conn, table)
            assert have[: len(cols)] == cols, table
        runs = dict(_columns(db.conn, "runs"))
        for name, sqltype in [
            ("time", "REAL"),
            ("solved", "BOOLEAN"),
            ("status", "ENUM"),
            ("graph_states", "INTEGER"),
            ("solution_length", "REAL"),
            ("invalid_connections", "INTEGER"),
            ("iterations", "INTEGER"),
            ("collision_checks", "INTEGER"),
            ("peak_memory", "REAL"),
            ("run_index", "INTEGER"),
        ]:
            assert runs[name] == sqltype
        enums = db.conn.execute("SELECT value, description FROM enums WHERE name='status' ORDER BY value").fetchall()
        assert [d for _, d in enums] == list(STATUS_ENUM)
        assert enums[6] == (6, "Exact solution") and enums[4] == (4, "Timeout")
        fks = {(r[2], r[3]) for r in db.conn.execute("PRAGMA foreign_key_list(runs)")}
        assert fks == {("experiments", "experimentid"), ("plannerConfigs", "plannerid")}


def test_a_run_reads_back(tmp_path: Path) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=2))
    with BenchDatabase(tmp_path / "b.db") as db:
        ids = db.begin_suite(suite, resume=False)
        values = {
            "run_index": 1,
            "seed": 12345,
            "time": 0.125,
            "solved": True,
            "status": 6,
            "solution_length": 42.5,
            "graph_states": 77,
            "invalid_connections": 3,
            "iterations": 120,
            "collision_checks": 3000,
            "peak_memory": 1.5,
            "heuristic trees created": 4,
            "note": "not a number",
        }
        db.insert_run(ids.experiments["wall"], ids.planners["mt-rrt"], values, wall_time=0.25)
        (row,) = read_runs(db.conn, ids)
        assert row["map"] == "wall" and row["planner"] == "mt-rrt"
        for k, v in values.items():
            if k == "note":
                assert "note" not in row
            elif k == "heuristic trees created":
                assert row["heuristic_trees_created"] == 4
            else:
                assert row[k] == v, k
        exp = db.conn.execute(
            "SELECT name, totaltime, runcount, seed, suite, map FROM experiments WHERE id = ?",
            (ids.experiments["wall"],),
        ).fetchone()
        assert exp == ("tiny/wall", 0.25, 2, "3", "tiny", "maps/wall.png")
        name, settings = db.conn.execute(
            "SELECT name, settings FROM plannerConfigs WHERE id = ?", (ids.planners["mt-rrt"],)
        ).fetchone()
        assert name == "mt-rrt"
        assert settings == "max_iterations = 1500\n;planner = mt-rrt\n;time_limit = 1.0\n;"
        assert settings == settings_string({"planner": "mt-rrt", "time_limit": 1.0, "max_iterations": 1500})
        # the resume key refuses a second copy of the same run
        with pytest.raises(sqlite3.IntegrityError):
            db.insert_run(ids.experiments["wall"], ids.planners["mt-rrt"], {"run_index": 1})
        assert duplicate_keys(db.conn) == []
        assert db.finished(ids) == {("wall", "mt-rrt", 1)}


def test_rerun_without_resume_replaces_the_suite(tmp_path: Path) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=2))
    with BenchDatabase(tmp_path / "b.db") as db:
        ids = db.begin_suite(suite, resume=False)
        db.insert_run(ids.experiments["open"], ids.planners["rrt"], {"run_index": 0, "solved": True})
        again = db.begin_suite(suite, resume=True)
        assert again == ids and db.finished(again) == {("open", "rrt", 0)}
        fresh = db.begin_suite(suite, resume=False)
        assert db.finished(fresh) == set()
        assert db.conn.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == 2


def test_resume_refuses_another_definition_of_the_suite(tmp_path: Path) -> None:
    path = bench_fake.make_suite(tmp_path, runs=2)
    suite = load_suite(path)
    with BenchDatabase(tmp_path / "b.db") as db:
        db.begin_suite(suite, resume=False)
    path.write_text(path.read_text().replace("seed: 3", "seed: 4"))
    reseeded = load_suite(path)
    with BenchDatabase(tmp_path / "b.db") as db, pytest.raises(BenchDatabaseError) as info:
        db.begin_suite(reseeded, resume=True)
    assert "seed: the database has 3, the suite has 4" in str(info.value) and "b.db" in str(info.value)
    slower = suite.with_params(time_limit=9.0)
    with BenchDatabase(tmp_path / "b.db") as db, pytest.raises(BenchDatabaseError, match="'rrt' time_limit"):
        db.begin_suite(slower, resume=True)
    with BenchDatabase(tmp_path / "b.db") as db:
        db.conn.execute("UPDATE experiments SET definition = NULL")  # a database made before the column
        db.conn.commit()
        with pytest.raises(BenchDatabaseError, match="seed: the database has 3"):
            db.begin_suite(reseeded, resume=True)
        assert db.begin_suite(suite, resume=True).experiments  # the same suite resumes
        assert db.begin_suite(suite.with_runs(5), resume=True).experiments  # more runs are no other suite


def test_a_directory_is_no_database(tmp_path: Path) -> None:
    with pytest.raises(BenchDatabaseError, match=f"{tmp_path} is a directory"):
        BenchDatabase(tmp_path)
    (tmp_path / "text.db").write_text("not a database, but long enough to be read as one's header" * 10)
    with pytest.raises(BenchDatabaseError, match="text.db"):
        BenchDatabase(tmp_path / "text.db")

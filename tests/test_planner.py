"""`mtrrt.Planner`: one world for many queries. `plan_many` gives, on any number of
threads, exactly what one query at a time gives, in order; every path checks out."""

from __future__ import annotations

import dataclasses
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mtrrt
from mtrrt import Goal, Planner, ProblemError
from mtrrt.queries import random_queries

from checker import check_path
from conftest import MAPS, interrupt

CLI = [sys.executable, "-m", "mtrrt"]
BUDGET = {"max_iterations": 20000, "time_limit": 60.0}


def _queries(n: int, seed: int = 0) -> tuple[list[tuple[float, float, float]], list[tuple[float, float]]]:
    """n start-goal pairs of the maze at least 100 px apart."""
    queries = random_queries(mtrrt.load_problem(MAPS / "maze.png"), n, seed, min_distance=100)
    return queries.starts, queries.goals


def test_random_queries_are_reproducible_and_valid() -> None:
    maze = mtrrt.load_problem(MAPS / "maze.png")
    a, b = random_queries(maze, 5, seed=4, min_distance=100), random_queries(maze, 5, seed=4, min_distance=100)
    assert a == b and a.seeds == [0, 1, 2, 3, 4]
    assert a != random_queries(maze, 5, seed=5, min_distance=100)
    for start, goal in zip(a.starts, a.goals, strict=True):
        assert np.hypot(start[0] - goal[0], start[1] - goal[1]) >= 100
        query = dataclasses.replace(maze, start=start, goal=Goal(*goal))
        mtrrt.plan(query, "rrt", max_iterations=1)  # raises for a start or goal in collision


@pytest.mark.parametrize("planner", ["mt-rrt", "rrt"])
def test_plan_many_is_the_same_on_one_and_two_threads(planner: str) -> None:
    starts, goals = _queries(12)
    p = Planner(MAPS / "maze.png", planner=planner, **BUDGET)
    one = p.plan_many(starts, goals, seeds=range(12), workers=1)
    two = p.plan_many(starts, goals, seeds=range(12), workers=2)
    assert sum(r.solved for r in one) >= 10
    for k, (a, b) in enumerate(zip(one, two, strict=True)):
        assert a.seed == b.seed == k
        assert a.solved == b.solved and a.stats.iterations == b.stats.iterations
        np.testing.assert_array_equal(a.path, b.path)
        if a.solved:
            start = starts[k]
            assert check_path(p.problem.map, p.robot, a.path, a.controls, start, p.goal(goals[k])) == []


def test_plan_many_agrees_with_plan_and_with_mtrrt_plan() -> None:
    starts, goals = _queries(3, seed=1)
    p = Planner(MAPS / "maze.png", **BUDGET)
    many = p.plan_many(starts, goals, seeds=[5, 6, 7], workers=2)
    for start, goal, seed, r in zip(starts, goals, [5, 6, 7], many, strict=True):
        single = p.plan(start, goal, seed=seed, keep_trees=False)
        problem = dataclasses.replace(p.problem, start=start, goal=Goal(*goal, radius=p.goal_radius))
        direct = mtrrt.plan(problem, "mt-rrt", seed=seed, keep_trees=False, **BUDGET)
        np.testing.assert_array_equal(r.path, single.path)
        np.testing.assert_array_equal(r.path, direct.path)
        assert r.stats == dataclasses.replace(
            single.stats, elapsed_s=r.stats.elapsed_s, solution_time_s=r.stats.solution_time_s
        )
    as_arrays = p.plan_many(np.asarray(starts), np.asarray(goals), seeds=[5, 6, 7])
    assert [r.path.tolist() for r in as_arrays] == [r.path.tolist() for r in many]


def test_results_are_built_with_every_field() -> None:
    """Results skip their dataclasses' __init__ (for speed): each must still hold every
    field, and compare and copy as a dataclass does."""
    starts, goals = _queries(1, seed=3)
    result = Planner(MAPS / "maze.png", **BUDGET).plan(starts[0], goals[0], seed=1)
    assert set(vars(result)) == {f.name for f in dataclasses.fields(mtrrt.Result)}
    assert set(vars(result.stats)) == {f.name for f in dataclasses.fields(mtrrt.Stats)}
    copy = dataclasses.replace(result)
    assert copy.stats == result.stats and copy.status == result.status
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.solved = False  # type: ignore[misc]


def test_a_planner_from_a_map_or_a_problem_plans_alike() -> None:
    starts, goals = _queries(1, seed=2)
    problem = mtrrt.load_problem(MAPS / "maze.png")
    by_map = Planner(problem.map, robot=problem.robot, **BUDGET).plan(starts[0], goals[0], seed=3)
    by_problem = Planner(problem, **BUDGET).plan(starts[0], goals[0], seed=3)
    np.testing.assert_array_equal(by_map.path, by_problem.path)
    assert by_map.solved


def test_bad_queries_name_the_query() -> None:
    p = Planner(MAPS / "maze.png", **BUDGET)
    starts, goals = _queries(3)
    with pytest.raises(ValueError, match="one entry per query, got 3, 2 and 3"):
        p.plan_many(starts, goals[:2], seeds=[0, 1, 2])
    with pytest.raises(ValueError, match=r"workers must be a whole number in \[1, 256\], got 0"):
        p.plan_many(starts, goals, workers=0)
    with pytest.raises(ValueError, match=r"workers must be a whole number in \[1, 256\], got 100000"):
        p.plan_many(starts, goals, workers=100_000)
    with pytest.raises(ValueError, match=r"seeds\[1\] must be a whole number"):
        p.plan_many(starts, goals, seeds=[0, -1, 2])
    inside_wall = Goal(0.0, 0.0, radius=0.5)  # the maze's border is a wall, and all the goal disk with it
    with pytest.raises(ValueError, match="query 2: "):
        p.plan_many(starts, [goals[0], goals[1], inside_wall])
    with pytest.raises(ProblemError, match=r"query 0: goal must be a Goal or \(x, y\) numbers, got \('a', 1.0\)"):
        p.plan_many(starts[:1], [("a", 1.0)])
    with pytest.raises(ProblemError, match=r"query 1: start must be \[x, y, theta\] or"):
        p.plan_many([starts[0], ("x", 1, 2)], goals[:2])
    with pytest.raises(ValueError, match=r"query 0: goal must be finite: \[NaN, 1\]"):
        p.plan_many(starts[:1], [(float("nan"), 1.0)])
    with pytest.raises(ProblemError, match="goal must be a Goal or"):
        p.plan(starts[0], (1.0, 2.0, 3.0))


def test_bad_parameters_are_refused_when_the_planner_is_made() -> None:
    with pytest.raises(mtrrt.ParameterError, match="no_such_parameter"):
        Planner(MAPS / "maze.png", planner="rrt", no_such_parameter=1)
    with pytest.raises(ValueError, match="planner must be one of"):
        Planner(MAPS / "maze.png", planner="nope")


MANY_FOREVER = """
import signal
signal.signal(signal.SIGINT, signal.default_int_handler)  # as at a terminal (conftest.DEFAULT_SIGINT)
import sys
import mtrrt
p = mtrrt.Planner(sys.argv[1], planner="rrt", max_iterations=10**12, time_limit=1e6, goal_bias=0.0)
print("planning", flush=True)
try:
    # The goal lies in a closed pocket (free, but out of reach): each query runs until stopped.
    p.plan_many([(20, 20, 0)] * 4, [p.goal((float(sys.argv[2]), float(sys.argv[3])))] * 4, workers=2)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


def test_plan_many_stops_on_ctrl_c(tmp_path: object) -> None:
    pocket = _pocket_map(tmp_path)
    proc = subprocess.Popen(
        [sys.executable, "-c", MANY_FOREVER, str(pocket), "100", "100"], stdout=subprocess.PIPE, text=True
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "planning"
    import time

    time.sleep(1.0)  # inside the queries (which never end), not a timed assertion
    out, _ = interrupt(proc, timeout=60)
    assert out.strip() == "interrupted"


def _pocket_map(tmp: object) -> object:
    """A 200 x 200 px map with a walled 50 px pocket around its centre."""
    from pathlib import Path

    from PIL import Image

    img = np.full((200, 200), 255, dtype=np.uint8)
    img[70:131, 70:131] = 0
    img[75:126, 75:126] = 255
    path = Path(str(tmp)) / "pocket.png"
    Image.fromarray(img).save(path)
    return path


# -- mtrrt plan-many ---------------------------------------------------------


def _movingai(tmp: Path) -> tuple[Path, Path]:
    """A 120 x 120 open MovingAI map with a wall across its middle, and a .scen of 4 queries
    in two buckets, each around the wall."""
    rows = ["." * 120 for _ in range(120)]
    rows[60] = "." * 20 + "@" * 80 + "." * 20
    (tmp / "w.map").write_text("type octile\nheight 120\nwidth 120\nmap\n" + "\n".join(rows) + "\n")
    lines = ["version 1"]
    for bucket, (sx, sy, gx, gy) in [
        (0, (60, 20, 60, 100)),
        (0, (30, 100, 90, 20)),
        (1, (90, 100, 30, 20)),
        (1, (60, 100, 60, 20)),
    ]:
        lines.append(f"{bucket}\tw.map\t120\t120\t{sx}\t{sy}\t{gx}\t{gy}\t100.0")
    (tmp / "w.map.scen").write_text("\n".join(lines) + "\n")
    return tmp / "w.map", tmp / "w.map.scen"


def test_cli_plan_many_on_a_scen_bucket(tmp_path: Path) -> None:
    world, scen = _movingai(tmp_path)
    cmd = [*CLI, "plan-many", str(world), "--queries", str(scen), "--bucket", "1", "--workers", "2"]
    out = subprocess.run([*cmd, "--max-iterations", "50000", "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rows = [json.loads(line) for line in out.stdout.splitlines()]
    assert [r["query"] for r in rows] == [0, 1] and all(r["solved"] for r in rows)
    assert rows[0]["start"] == [90.5, 19.5, 0.0] and rows[0]["goal"] == [30.5, 99.5]  # y up: row 100 -> y 19.5
    assert "2 queries, 2 solved" in out.stderr and "on 2 threads" in out.stderr


def test_cli_plan_many_on_a_csv_matches_the_api(tmp_path: Path) -> None:
    starts, goals = _queries(3, seed=4)
    csv = tmp_path / "q.csv"
    csv.write_text(
        "start_x,start_y,start_theta,goal_x,goal_y,seed\n"
        + "".join(
            f"{s[0]},{s[1]},{s[2]},{g[0]},{g[1]},{7 + k}\n" for k, (s, g) in enumerate(zip(starts, goals, strict=True))
        )
    )
    cmd = [*CLI, "plan-many", str(MAPS / "maze.png"), "--queries", str(csv), "--max-iterations", "20000", "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rows = [json.loads(line) for line in out.stdout.splitlines()]
    api = Planner(MAPS / "maze.png", max_iterations=20000).plan_many(starts, goals, seeds=[7, 8, 9])
    assert [r["seed"] for r in rows] == [7, 8, 9]
    assert [r["length"] for r in rows] == [r.stats.trajectory_length for r in api]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("start_x,start_y\n1,2\n", "needs the columns"),
        ("start_x,start_y,start_theta,goal_x,goal_y\n1,2,x,4,5\n", "line 2 .* non-numeric"),
        ("start_x,start_y,start_theta,goal_x,goal_y\n", "holds no query"),
    ],
)
def test_cli_plan_many_bad_queries_file(tmp_path: Path, text: str, message: str) -> None:
    csv = tmp_path / "q.csv"
    csv.write_text(text)
    out = subprocess.run(
        [*CLI, "plan-many", str(MAPS / "maze.png"), "--queries", str(csv)], capture_output=True, text=True
    )
    assert out.returncode == 2
    assert re.search(message, out.stderr), out.stderr


def test_cli_plan_many_names_a_missing_queries_file(tmp_path: Path) -> None:
    missing = tmp_path / "none.csv"
    out = subprocess.run(
        [*CLI, "plan-many", str(MAPS / "maze.png"), "--queries", str(missing)], capture_output=True, text=True
    )
    assert out.returncode == 2
    assert f"queries: no such file: {missing}" in out.stderr, out.stderr


def test_cli_plan_many_keeps_its_status_when_stdout_breaks(tmp_path: Path) -> None:
    # `mtrrt plan-many ... | head -1` with a query left unsolved: exit 1, quietly.
    starts, goals = _queries(2, seed=5)
    csv = tmp_path / "q.csv"
    csv.write_text(
        "start_x,start_y,start_theta,goal_x,goal_y\n"
        + "".join(f"{s[0]},{s[1]},{s[2]},{g[0]},{g[1]}\n" for s, g in zip(starts, goals, strict=True))
    )
    cmd = [*CLI, "plan-many", str(MAPS / "maze.png"), "--queries", str(csv), "--max-iterations", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # before anything is read: every write fails
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 1, err
    assert re.fullmatch(r"2 queries, 0 solved, .*\n", err), err


def test_a_planner_builds_the_warehouse_world_once(monkeypatch: pytest.MonkeyPatch) -> None:
    builds = []
    native = mtrrt._core.World

    def counted(*args: object, **kwargs: object) -> object:
        builds.append(1)
        return native(*args, **kwargs)

    monkeypatch.setattr(mtrrt._core, "World", counted)
    warehouse = MAPS / "hard" / "warehouse.problem.yaml"
    planner = Planner(warehouse, planner="mt-rrt", **BUDGET)
    assert len(builds) == 1
    queries = random_queries(planner.problem, 4, seed=0, min_distance=5)
    for k in range(3):
        planner.plan(queries.starts[k], queries.goals[k], seed=k, keep_trees=False)
    assert len(planner.plan_many(queries.starts, queries.goals, workers=2)) == 4
    assert len(builds) == 1  # one build for 7 queries
    other = mtrrt.load_problem(warehouse)  # a map loaded anew is a new world: the count sees it
    assert mtrrt.plan(other, "rrt", seed=0, **BUDGET).planner == "rrt"
    assert len(builds) == 2

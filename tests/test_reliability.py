"""Reliability: bad input at the edges of the documented ranges, interrupted builds, corrupt
files, and footprints far from their reference point; each test failed before its fix."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import mtrrt
from mtrrt import _core, cli
from mtrrt.maps import MapData, MapError, load_map
from mtrrt.problem import Footprint, Goal, Problem, ProblemError, Robot, load_problem

from checker import check_path
from conftest import MAPS, interrupt

CLI = [sys.executable, "-m", "mtrrt"]


def run_cli(*args: str, **kw: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*CLI, *args], capture_output=True, text=True, **kw)  # type: ignore[call-overload]


def write(path: Path, text: str) -> Path:
    path.write_text(textwrap.dedent(text))
    return path


# -- huge coordinates, panics ---------------------------------------------


@pytest.mark.parametrize(
    ("scene", "field", "at"),
    [
        ("bounds: [0, 0, 1e155, 1e155]\nshapes: []\n", "bounds.xmax", "1"),
        ("bounds: [-1, -9.66e170, 0, 0]\nshapes: []\n", "bounds.ymin", "-0.5"),
    ],
)
def test_huge_bounds_are_bad_input_naming_field_and_value(tmp_path: Path, scene: str, field: str, at: str) -> None:
    path = write(tmp_path / "huge.yaml", scene)
    out = run_cli("plan", str(path), "--start", at, at, "0", "--goal", at, at, "--radius", "0.1")
    assert out.returncode == 2, out.stderr
    assert field in out.stderr and "e1" in out.stderr and "huge.yaml" in out.stderr
    assert "Traceback" not in out.stderr and "panic" not in out.stderr.lower()


def test_huge_ros_resolution_names_the_resolution(tmp_path: Path) -> None:
    (tmp_path / "m.pgm").write_bytes(b"P5\n4 4\n255\n" + bytes([255] * 16))
    path = write(tmp_path / "m.yaml", "image: m.pgm\nresolution: 1e155\norigin: [0, 0, 0]\n")
    with pytest.raises(MapError, match=r"resolution .*1e155.* in .*m\.yaml"):
        mtrrt.planning.native_world(load_map(path))


def test_a_panic_is_an_internal_error_not_bad_input() -> None:
    with pytest.raises(mtrrt.InternalError, match="boom") as info:
        _core._debug_panic("boom")
    assert not isinstance(info.value, ValueError)
    assert issubclass(mtrrt.InternalError, RuntimeError)


def test_the_cli_exits_3_on_an_internal_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def panicking_plan(*args: object, **kw: object) -> None:
        _core._debug_panic("simulated bug")

    monkeypatch.setattr(cli, "plan", panicking_plan)
    assert cli.main(["plan", str(MAPS / "maze.png")]) == 3
    assert "simulated bug" in capsys.readouterr().err


# -- world building honours Ctrl-C ----------------------------------------

BUILD_SLOWLY = """
import signal
signal.signal(signal.SIGINT, signal.default_int_handler)  # as at a terminal (conftest.DEFAULT_SIGINT)
import numpy as np, sys
from mtrrt import _core
occ = np.zeros((8000, 8000), dtype=bool)
occ[::7, ::5] = True
rng = np.random.default_rng(0)
circles = np.c_[rng.uniform(0, 8000, (400, 2)), rng.uniform(1, 5, 400)]
print("building", flush=True)
try:
    # Circles make every one of the 64 M cells ask parry: ~15 s of work, so that the signal
    # lands inside it even when a loaded machine delays the parent.
    _core.World((0.0, 0.0, 8000.0, 8000.0), occupancy=occ, circles=circles)
    print("built", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


def test_world_building_stops_on_ctrl_c() -> None:
    proc = subprocess.Popen([sys.executable, "-c", BUILD_SLOWLY], stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "building"
    import time

    time.sleep(0.5)  # inside the build (~15 s), not a timed assertion
    out, _ = interrupt(proc, timeout=120)
    assert out.strip() == "interrupted"


# -- corrupt images --------------------------------------------------------


def test_a_corrupt_png_is_an_error_naming_the_file(tmp_path: Path) -> None:
    data = bytearray((MAPS / "maze.png").read_bytes())
    mid = len(data) // 2
    data[mid : mid + 64] = bytes(64)
    bad = tmp_path / "maze.png"
    bad.write_bytes(bytes(data))
    with pytest.raises(MapError, match=str(bad)):
        load_map(bad)


def test_a_truncated_png_is_an_error(tmp_path: Path) -> None:
    data = (MAPS / "maze.png").read_bytes()
    bad = tmp_path / "cut.png"
    bad.write_bytes(data[: len(data) - 100])
    with pytest.raises(MapError, match="cut.png"):
        load_map(bad)


# -- bench suites are checked before the first run -------------------------


def _suite(tmp_path: Path, body: str, planners: str = "[rrt]") -> Path:
    head = f"name: s\nruns: 2\nmaps: [{MAPS / 'maze.png'}]\nplanners: {planners}\nparams: {{max_iterations: 200}}\n"
    return write(tmp_path / "s.yaml", head + body)


@pytest.mark.parametrize(
    ("body", "planners", "expected"),
    [
        ("", "[rrt, nope]", "'nope'"),
        ("planner_params: {rrt: {n_v: 0}}\n", "[rrt]", "n_v"),
        ("planner_params: {rrt: {time_limit: abc}}\n", "[rrt]", "time_limit"),
    ],
)
def test_bad_suites_exit_2_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], body: str, planners: str, expected: str
) -> None:
    path = _suite(tmp_path, body, planners)
    out = tmp_path / "out"
    status = cli.main(["bench", str(path), "--out", str(out), "--no-figures", "--quiet"])
    assert status == 2
    assert expected in capsys.readouterr().err
    assert not (out / "s.db").exists()  # nothing ran


def test_suite_errors_name_field_value_and_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _suite(tmp_path, "planner_params: {rrt: {time_limit: abc}}\n")
    assert cli.main(["bench", str(path), "--out", str(tmp_path / "o"), "--no-figures", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "time_limit" in err and "abc" in err and str(path) in err
    assert "could not convert" not in err


def test_a_map_without_a_start_fails_the_suite_up_front(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "bare.pgm").write_bytes(b"P5\n8 8\n255\n" + bytes([255] * 64))
    path = write(tmp_path / "s.yaml", f"name: s\nmaps: [{tmp_path / 'bare.pgm'}]\nplanners: [rrt]\n")
    assert cli.main(["bench", str(path), "--out", str(tmp_path / "o"), "--no-figures", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "no start" in err and "bare" in err and str(path) in err


# -- footprints that reach far from the reference point --------------------

FAR = Robot(Footprint.polygon([[25.0, 0.0], [26.0, 0.0], [25.0, 1.0]]), 0.0, 2.0, 1.0, 4.0, 2.0, 0.5)


def test_a_far_footprint_cannot_be_placed_on_a_small_map() -> None:
    small = MapData.from_shapes((0.0, 0.0, 10.0, 10.0))
    with pytest.raises(ValueError, match="start .*collision"):
        mtrrt.plan(Problem(small, (5.0, 5.0, 0.0), Goal(5.0, 8.0, 1.0), robot=FAR), "rrt", seed=0)


def test_a_far_footprint_plans_inside_a_large_map() -> None:
    big = MapData.from_shapes((0.0, 0.0, 80.0, 80.0), rectangles=[[60.0, 0.0, 62.0, 30.0]])
    problem = Problem(big, (30.0, 40.0, 0.0), Goal(40.0, 45.0, 3.0), robot=FAR)
    r = mtrrt.plan(problem, "rrt", seed=1, max_iterations=20000)
    assert r.solved
    assert check_path(big, FAR, r.path, r.controls, problem.start, problem.goal) == []


# -- one polygon check -----------------------------------------------------


def test_python_and_rust_agree_on_hard_polygons(tmp_path: Path) -> None:
    with pytest.raises(ProblemError, match="degenerate"):
        Footprint.polygon([[0, 0], [5.96e-8, 1], [0, 0.5]])
    scene = write(
        tmp_path / "s.yaml",
        "bounds: [0, 0, 10, 10]\nshapes:\n  - {type: polygon, vertices: [[0, 0], [1.0e-5, 2], [0, 1]]}\n",
    )
    with pytest.raises(MapError, match=r"shapes\[0\].*degenerate.* in .*s\.yaml"):
        load_map(scene)


def test_a_non_convex_obstacle_is_never_hulled() -> None:
    notched = [[0, 0], [4, 0], [4, 1.5], [2, 2], [4, 2.5], [4, 4], [0, 4]]
    m = MapData.from_shapes((-1, -1, 10, 10), polygons=(notched,))
    world, robot = mtrrt.planning.native_world(m), _core.Robot({"type": "disk", "radius": 0.1}, 0, 1, 1, 1, 1, 0.5)
    assert world.state_valid(robot, 3.7, 2.0, 0.0)  # in the notch: the hull would fill it
    assert not world.state_valid(robot, 1.0, 2.0, 0.0) and not world.state_valid(robot, 3.5, 3.5, 0.0)
    with pytest.raises(ValueError, match="self-intersecting"):
        _core.World((0, 0, 10, 10), polygons=[np.array([[0, 0], [2, 2], [2, 0], [0, 2]], dtype=float)])


def star_scene(n: int) -> MapData:
    """One star-shaped polygon of n vertices, slow to build into a world."""
    k = np.arange(n)
    r = np.where(k % 2 == 0, 300.0, 120.0)
    a = 2 * np.pi * k / n
    return MapData.from_shapes((0, 0, 1000, 1000), polygons=[np.c_[500 + r * np.cos(a), 500 + r * np.sin(a)]])


def test_the_time_limit_covers_building_the_world() -> None:
    # Building this world takes ~0.3 s; the call's 1 ms budget runs out inside the build.
    problem = Problem(star_scene(4000), (50.0, 50.0, 0.0), Goal(950.0, 950.0, 10.0))
    r = mtrrt.plan(problem, "rrt", seed=0, time_limit=1e-3)
    assert (r.solved, r.status, r.approximate, r.stats.iterations) == (False, "time limit", True, 0)
    assert r.path.tolist() == [[50.0, 50.0, 0.0, 0.0, 0.0]] and r.stats.approximate_length == 0.0
    assert r.stats.goal_distance == pytest.approx(math.hypot(900, 900) - 10)
    assert id(problem.map) not in mtrrt.planning._worlds  # nothing half-built is kept
    # A bad parameter is still an error, not a timed-out build.
    with pytest.raises(ValueError, match="time_limit"):
        mtrrt.plan(problem, "rrt", time_limit="soon")
    # The same world with time to build it: the run's elapsed time includes the build.
    r = mtrrt.plan(problem, "rrt", seed=0, time_limit=30.0, max_iterations=1)
    assert r.status == "iteration limit" and id(problem.map) in mtrrt.planning._worlds
    cached = mtrrt.plan(problem, "rrt", seed=0, time_limit=30.0, max_iterations=1)
    assert r.stats.elapsed_s > cached.stats.elapsed_s
    with pytest.raises(TimeoutError, match="time limit of 0 s"):
        _core.World((0, 0, 1000, 1000), polygons=list(star_scene(4000).polygons), time_limit=0.0)


# -- unsolved output -------------------------------------------------------


def test_unsolved_output_has_no_time_or_length() -> None:
    args = ["plan", str(MAPS / "maze.png"), "--planner", "rrt", "--max-iterations", "5"]
    text = run_cli(*args)
    assert text.returncode == 1
    assert "time to first solution" not in text.stdout and "trajectory length" not in text.stdout
    assert "no solution after" in text.stdout
    doc = json.loads(run_cli(*args, "--json").stdout)
    assert not doc["solved"]
    assert doc["stats"]["time_s"] is None and doc["stats"]["trajectory_length"] is None
    assert doc["stats"]["elapsed_s"] > 0


# -- small breakages ------------------------------------------------------


def test_a_broken_pipe_is_not_bad_input() -> None:
    # `mtrrt plan maze | head -1`: the reader closes after one line.
    proc = subprocess.Popen([*CLI, "plan", "maze", "--planner", "rrt"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # before anything is read: every write fails
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 0, err
    assert err == ""


def test_a_huge_triangle_says_what_is_wrong() -> None:
    with pytest.raises(ProblemError, match="magnitude at most") as info:
        Footprint.polygon([[0, 0], [1e308, 0], [0, 1e308]])
    assert "degenerate" not in str(info.value)


def test_a_ros_yaml_may_name_an_image_anywhere(tmp_path: Path) -> None:
    # Documented in docs/INTERFACES.md: absolute paths and '..' are allowed.
    (tmp_path / "img").mkdir()
    (tmp_path / "img" / "m.pgm").write_bytes(b"P5\n4 4\n255\n" + bytes([255] * 16))
    (tmp_path / "yaml").mkdir()
    rel = write(tmp_path / "yaml" / "m.yaml", "image: ../img/m.pgm\nresolution: 1\norigin: [0, 0, 0]\n")
    absolute = write(tmp_path / "a.yaml", f"image: {tmp_path / 'img' / 'm.pgm'}\nresolution: 1\norigin: [0, 0, 0]\n")
    assert load_map(rel).occupancy is not None and load_map(absolute).occupancy is not None


def test_a_400_digit_integer_is_a_map_error_not_an_overflow(tmp_path: Path) -> None:
    # Found while fuzzing the loaders: float() of a huge YAML integer raised OverflowError.
    scene = write(tmp_path / "s.yaml", "bounds: [0, 0, 1" + "0" * 400 + ", 1]\nshapes: []\n")
    with pytest.raises(MapError, match="bounds"):
        load_map(scene)
    (tmp_path / "m.pgm").write_bytes(b"P5\n4 4\n255\n" + bytes([255] * 16))
    problem = write(tmp_path / "p.problem.yaml", "map: m.pgm\nstart: [1" + "0" * 400 + ", 0, 0]\ngoal: [1, 1]\n")
    with pytest.raises(ProblemError, match="start"):
        load_problem(problem)


def test_the_docs_list_the_exit_statuses() -> None:
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert "3 internal error" in readme
    assert os.path.exists(Path(__file__).resolve().parents[1] / "docs" / "RELIABILITY.md")


def test_load_problem_bare_name_still_works() -> None:
    assert load_problem("maze").start is not None

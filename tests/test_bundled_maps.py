"""The bundled maps: size, format, problem files, and that they match their generator."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from PIL import Image

from mtrrt.maps import load_map
from mtrrt.problem import DEFAULT_ROBOT, load_problem

from checker import collision_mask

MAPS = Path(__file__).resolve().parent.parent / "maps"
NAMES = ("room", "clutter", "maze")


def generator() -> ModuleType:
    spec = importlib.util.spec_from_file_location("make_maps", MAPS / "make_maps.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", NAMES)
def test_bundled_map_loads_as_450_by_350(name: str) -> None:
    with Image.open(MAPS / f"{name}.png") as img:
        assert img.mode == "L" and img.size == (450, 350)
        assert set(np.unique(np.asarray(img)).tolist()) == {0, 255}
    m = load_map(MAPS / f"{name}.png")
    assert m.occupancy.shape == (350, 450)
    assert (m.width, m.height, m.resolution, m.origin) == (450.0, 350.0, 1.0, (0.0, 0.0))
    border = np.concatenate(
        [m.occupancy[:2].ravel(), m.occupancy[-2:].ravel(), m.occupancy[:, :2].ravel(), m.occupancy[:, -2:].ravel()]
    )
    assert border.all(), "a black border of at least 2 px"
    assert 0.03 < m.occupancy.mean() < 0.5


@pytest.mark.parametrize("name", NAMES)
def test_problem_start_and_goal_are_free(name: str) -> None:
    p = load_problem(MAPS / f"{name}.problem.yaml")
    assert p.map.source == str(MAPS / f"{name}.png")
    assert p.robot == DEFAULT_ROBOT and p.goal.radius == 10.0
    assert p.start[0] < 225 and p.start[1] < 175, "start in the bottom-left region (y up)"
    assert p.goal.x > 225 and p.goal.y > 175, "goal in the top-right region"
    hit, out = collision_mask(p.map, p.robot, np.array([p.start, (*p.goal.centre, 0.0)]))
    assert not hit.any() and not out.any()
    # The map alone finds the same problem file beside it.
    assert load_problem(MAPS / f"{name}.png").start == p.start


@pytest.mark.parametrize("name", NAMES)
def test_bundled_files_match_the_generator(name: str) -> None:
    gen = generator()
    occ, start, goal = getattr(gen, name)()
    assert np.array_equal(occ, load_map(MAPS / f"{name}.png").occupancy)
    p = load_problem(MAPS / f"{name}.problem.yaml")
    assert p.start[:2] == start and p.goal.centre == goal
    assert gen.reachable(occ, start, goal, gen.ROBOT_RADIUS + 1)


def test_solvability_check_detects_a_blocked_map() -> None:
    gen = generator()
    occ, start, goal = gen.room()
    occ[:, 140:160] = True  # seal the left column wall's door
    assert not gen.reachable(occ, start, goal, gen.ROBOT_RADIUS + 1)


def test_package_copies_match_the_repository() -> None:
    # The wheel ships python/mtrrt/data; maps/ and benches/ are the repository's copies.
    import mtrrt.problem

    data = Path(mtrrt.problem.__file__).resolve().parent / "data"
    root = Path(__file__).resolve().parent.parent
    for name in ("room", "clutter", "maze"):
        for suffix in (".png", ".problem.yaml"):
            assert (data / "maps" / f"{name}{suffix}").read_bytes() == (root / "maps" / f"{name}{suffix}").read_bytes()
    for suite in ("paper", "hard", "dynamics", "car", "trailer"):
        assert (data / "benches" / f"{suite}.yaml").read_bytes() == (root / "benches" / f"{suite}.yaml").read_bytes()
    for scenes in ("dynamics", "car"):
        names = sorted(p.name for p in (root / "maps" / scenes).iterdir())
        assert sorted(p.name for p in (data / "maps" / scenes).iterdir()) == names
        for name in names:
            assert (data / "maps" / scenes / name).read_bytes() == (root / "maps" / scenes / name).read_bytes()


def test_package_copies_of_the_hard_suite_match_the_repository() -> None:
    # Everything the hard suite's problems need is shipped (the .scen files only feed the generator).
    import mtrrt.problem

    shipped = Path(mtrrt.problem.__file__).resolve().parent / "data" / "maps" / "hard"
    repo = Path(__file__).resolve().parent.parent / "maps" / "hard"
    expected = sorted(p.name for p in repo.iterdir() if not p.name.endswith(".scen"))
    assert sorted(p.name for p in shipped.iterdir()) == expected
    for name in expected:
        assert (shipped / name).read_bytes() == (repo / name).read_bytes(), name


def test_packaged_hard_suite_resolves_its_problems() -> None:
    import mtrrt.problem
    from mtrrt.bench.suite import load_suite

    suite = load_suite(Path(mtrrt.problem.__file__).resolve().parent / "data" / "benches" / "hard.yaml")
    assert all(m.path.is_file() and "data" in m.path.parts for m in suite.maps)
    for spec in suite.maps:
        problem = load_problem(spec.path)
        assert problem.start is not None and Path(problem.map.source).parent == spec.path.parent


def test_bare_bundled_name_loads_the_package_copy(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    problem = load_problem("maze")
    assert Path(problem.map.source).parent.name == "maps"
    assert problem.start is not None and problem.goal is not None
    assert problem.map.occupancy is not None and problem.map.occupancy.shape == (350, 450)


def test_packaged_paper_suite_resolves_its_maps() -> None:
    import mtrrt.problem
    from mtrrt.bench.suite import load_suite

    suite = load_suite(Path(mtrrt.problem.__file__).resolve().parent / "data" / "benches" / "paper.yaml")
    assert [m.path.name for m in suite.maps] == ["room.png", "clutter.png", "maze.png"]
    assert all(m.path.is_file() and "data" in m.path.parts for m in suite.maps)

"""`anytime="on"`: the planners that stop at their first solution keep improving it until
the time budget ends; every path they return checks out and never costs more than the
first solution."""

from __future__ import annotations

import numpy as np
import pytest

import mtrrt

from checker import check_path
from conftest import MAPS

IMPROVING = [p for p in mtrrt.PLANNERS if p != "sst"]


def _improved(problem: mtrrt.Problem, planner: str, **params: object) -> mtrrt.Result:
    result = mtrrt.plan(problem, planner, seed=1, keep_trees=False, anytime="on", **params)
    assert result.solved, planner
    assert check_path(problem.map, problem.robot, result.path, result.controls, problem.start, problem.goal) == []
    history = result.cost_history
    assert history.shape[1] == 2 and len(history) >= 1
    # Each entry is cheaper and later than the one before; the last is the path returned.
    assert np.all(np.diff(history[:, 1]) < 0) and np.all(np.diff(history[:, 0]) >= 0)
    assert history[0, 0] == pytest.approx(result.stats.solution_time_s)
    return result


@pytest.mark.parametrize("planner", IMPROVING)
def test_every_planner_improves_the_kinked_corridor_and_the_path_checks_out(planner: str) -> None:
    problem = mtrrt.load_problem(MAPS / "dynamics" / "kinked.problem.yaml")
    first = mtrrt.plan(problem, planner, seed=1, keep_trees=False, time_limit=2.0)
    result = _improved(problem, planner, time_limit=2.0)
    history = result.cost_history
    # The first entry is the run without anytime: the same seed finds the same first path.
    assert history[0, 1] == pytest.approx(first.stats.duration_s)
    assert result.stats.duration_s == pytest.approx(history[-1, 1])
    assert result.stats.duration_s <= first.stats.duration_s
    # A first solution winds through the corridor: seconds of improvement always find better.
    assert len(history) > 1 and result.stats.extras["anytime_rounds"] >= 1
    assert result.stats.iterations > first.stats.iterations


def test_length_is_improved_when_it_is_the_objective() -> None:
    problem = mtrrt.load_problem(MAPS / "maze.problem.yaml")
    result = _improved(problem, "mt-rrt", time_limit=1.0, objective="length")
    assert result.cost_history[-1, 1] == pytest.approx(result.stats.trajectory_length)


def test_a_car_is_improved_too() -> None:
    problem = mtrrt.load_problem(MAPS / "car" / "bugtrap.problem.yaml")
    result = _improved(problem, "mt-rrt", time_limit=2.0)
    assert result.path.shape[1] == 6


def test_sst_has_no_switch_and_bad_values_name_themselves() -> None:
    problem = mtrrt.load_problem(MAPS / "room.problem.yaml")
    with pytest.raises(ValueError, match="anytime"):
        mtrrt.plan(problem, "sst", anytime="on")
    with pytest.raises(ValueError, match=r"anytime.*maybe"):
        mtrrt.plan(problem, "rrt", anytime="maybe")

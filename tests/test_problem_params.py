"""Planner parameters reach the planner from problem files, with Rust's range checks."""

from __future__ import annotations

from pathlib import Path

import pytest

import mtrrt

from conftest import MAPS


def _problem_file(tmp_path: Path, planner_section: str) -> Path:
    p = tmp_path / "room.problem.yaml"
    p.write_text(
        f"map: {MAPS / 'room.png'}\nstart: [30, 30, 0]\ngoal: [420, 320]\ngoal_radius: 10\nplanner:\n{planner_section}"
    )
    return p


def test_problem_file_parameters_are_used(tmp_path: Path) -> None:
    problem = mtrrt.load_problem(_problem_file(tmp_path, "  max_iterations: 25\n  mt-rrt:\n    connect_radius: 12.5\n"))
    r = mtrrt.plan(problem, "mt-rrt", seed=0)
    assert r.params["connect_radius"] == 12.5
    assert r.stats.iterations <= 25 and r.status == "iteration limit"
    # A keyword argument overrides the file.
    r = mtrrt.plan(problem, "rrt", seed=0, max_iterations=200_000)
    assert r.solved


def test_problem_file_parameter_out_of_range(tmp_path: Path) -> None:
    problem = mtrrt.load_problem(_problem_file(tmp_path, "  mt-rrt: {gmm_sigma_x: -2}\n"))
    with pytest.raises(ValueError, match=r"gmm_sigma_x.*-2"):
        mtrrt.plan(problem, "mt-rrt")


def test_default_parameters_come_from_the_registry() -> None:
    infos = {i["name"]: i for i in mtrrt.planner_info()}
    assert list(infos) == list(mtrrt.PLANNERS)
    for name, info in infos.items():
        defaults = mtrrt.default_parameters(name)
        assert list(defaults) == [p[0] for p in info["params"]]
        assert isinstance(defaults["max_iterations"], int)
    defaults = mtrrt.default_parameters("mt-rrt")
    assert isinstance(defaults["n_v"], int) and isinstance(defaults["w2"], float) and defaults["w2"] == 0.3
    assert defaults["guidance"] == "follow"
    paper = mtrrt.default_parameters("mt-rrt", preset="paper")
    assert (paper["guidance"], paper["contact"], paper["goal_tree"], paper["extend_steps"]) == (
        "gmm",
        "distance",
        "off",
        1,
    )
    assert "gmm_nodes" not in mtrrt.default_parameters("rrt")


def test_a_parameter_the_planner_does_not_read_is_an_error(bundled: dict) -> None:
    with pytest.raises(ValueError, match=r"gmm_nodes.*planner rrt"):
        mtrrt.plan(bundled["maze"], "rrt", gmm_nodes=5)
    with pytest.raises(ValueError, match=r"planner\.prm.*must name a planner"):
        mtrrt.plan(bundled["maze"].replace(params={"prm": {"x": 1}}), "rrt")

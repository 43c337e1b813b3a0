"""Figures and animations are bounded in pixels and memory whatever the map's shape: a
figure's sides are clamped, and a large raster is drawn max-pooled."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

import mtrrt
from mtrrt.animation import animate
from mtrrt.plotting import LONGEST_INCHES, MAX_DRAWN_CELLS, SHORTEST_INCHES, drawn_occupancy, figure_size, plot_result


def test_a_figure_is_clamped_whatever_the_aspect() -> None:
    for bounds in ([0, 0, 1, 2000], [0, 0, 2000, 1], [0, 0, 1, 100], [0, 0, 100, 100]):
        width, height = figure_size(bounds)
        assert SHORTEST_INCHES <= width <= 6.0 and SHORTEST_INCHES <= height <= LONGEST_INCHES + 0.4, bounds
    assert figure_size([0, 0, 100, 50]) == (6.0, 3.4)  # an ordinary map keeps its aspect


def test_a_large_raster_is_drawn_max_pooled_keeping_every_obstacle() -> None:
    occupancy = np.zeros((5000, 300), dtype=bool)
    occupancy[4999, 299] = occupancy[0, 0] = True
    drawn, step = drawn_occupancy(occupancy)
    assert step == 3 and drawn.shape == (1667, 100) and max(drawn.shape) <= MAX_DRAWN_CELLS
    assert drawn[0, 0] and drawn[-1, -1] and drawn.sum() == 2
    small = np.ones((10, 10), dtype=bool)
    assert drawn_occupancy(small)[0] is small


TALL_PROBLEM = """map: tall.yaml
start: [0.5, 1.0, 1.57]
goal: [0.5, 30.0]
goal_radius: 1.0
robot: {footprint: {type: disk, radius: 0.2}, v_min: 0.0, v_max: 1.0, omega_max: 1.5, a_v: 1.0, a_omega: 3.0, dt: 0.5}
"""


def _tall_problem(tmp_path: Path) -> mtrrt.Problem:
    """A 1 x 2000 corridor: a figure at its aspect would be 6 x 12000 inches."""
    (tmp_path / "tall.yaml").write_text("bounds: [0.0, 0.0, 1.0, 2000.0]\nshapes: []\n")
    (tmp_path / "tall.problem.yaml").write_text(TALL_PROBLEM)
    return mtrrt.load_problem(tmp_path / "tall.problem.yaml")


def test_a_tall_map_plots_and_animates_in_a_bounded_image(tmp_path: Path) -> None:
    problem = _tall_problem(tmp_path)
    result = mtrrt.plan(problem, "rrt", seed=1, max_iterations=3000, record_invalid=True)
    plot_result(problem, result, tmp_path / "tall.png")
    with Image.open(tmp_path / "tall.png") as image:
        assert max(image.size) <= 150 * (LONGEST_INCHES + 0.4), image.size
    animate(problem, result, tmp_path / "tall.gif", frames=4)
    with Image.open(tmp_path / "tall.gif") as image:
        assert max(image.size) <= 80 * (LONGEST_INCHES + 0.4), image.size

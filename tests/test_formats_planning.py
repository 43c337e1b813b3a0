"""All three planners on every map format, each path passing the independent checker."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import mtrrt
from mtrrt.maps import load_scen, scenario_to_world

from checker import check_path

ROBOT = mtrrt.Robot(mtrrt.Footprint.disk(0.8), v_min=0.0, v_max=4.0, omega_max=1.5, a_v=4.0, a_omega=3.0, dt=0.5)


def _room_pixels() -> np.ndarray:
    """A 40 x 60 image (0 = wall): border and a wall with a gap, row 0 at the top."""
    img = np.full((40, 60), 255, np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 0
    img[8:, 29:32] = 0  # wall from the bottom line up to row 8: the gap is at the top
    return img


def _make(kind: str, tmp: Path) -> tuple[Path, float]:
    """Writes one map file of `kind`; returns it and its resolution."""
    img = _room_pixels()
    if kind == "pgm":
        p = tmp / "room.pgm"
        Image.fromarray(img).save(p)
        return p, 1.0
    if kind == "ros":
        Image.fromarray(img).save(tmp / "room.png")
        p = tmp / "room.yaml"
        p.write_text(
            "image: room.png\nresolution: 0.5\norigin: [-3.0, 2.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
        )
        return p, 0.5
    if kind == "movingai":
        rows = ["".join("@" if v == 0 else "." for v in row) for row in img]
        p = tmp / "room.map"
        p.write_text(f"type octile\nheight {img.shape[0]}\nwidth {img.shape[1]}\nmap\n" + "\n".join(rows) + "\n")
        return p, 1.0
    shapes = [
        {"type": "rectangle", "min": [29.0, 0.0], "max": [32.0, 32.0]},
        {"type": "circle", "center": [45.0, 10.0], "radius": 3.0},
        {"type": "polygon", "vertices": [[10.0, 25.0], [16.0, 25.0], [13.0, 31.0]]},
    ]
    doc = {"bounds": [0.0, 0.0, 60.0, 40.0], "shapes": shapes}
    if kind == "vector-json":
        p = tmp / "scene.json"
        p.write_text(json.dumps(doc))
    else:
        p = tmp / "scene.yaml"
        import yaml

        p.write_text(yaml.safe_dump(doc))
    return p, 1.0


@pytest.mark.parametrize("kind", ["pgm", "ros", "movingai", "vector-yaml", "vector-json"])
def test_every_planner_on_every_format(tmp_path: Path, kind: str) -> None:
    path, res = _make(kind, tmp_path)
    m = mtrrt.load_map(path)
    ox, oy = m.origin
    # Start in the left half, goal in the right half, in world units of this map.
    start = (ox + 8.0 * res, oy + 8.0 * res, 0.0)
    goal = (ox + 52.0 * res, oy + 8.0 * res)
    robot = mtrrt.Robot(
        mtrrt.Footprint.disk(0.8 * res), v_min=0.0, v_max=4.0 * res, omega_max=1.5, a_v=4.0 * res, a_omega=3.0, dt=0.5
    )
    problem = mtrrt.Problem(
        map=m,
        start=start,
        goal=mtrrt.Goal(*goal, 2.0 * res),
        robot=robot,
        params={
            name: {"connect_radius": 4.0 * res, "gmm_sigma_x": res, "gmm_sigma_y": res}
            for name in ("mt-rrt", "b2u-rrt")
        },
    )
    for planner in mtrrt.PLANNERS:
        r = mtrrt.plan(problem, planner, seed=1, time_limit=20.0)
        assert r.solved, f"{planner} on {kind}: {r.status}"
        bad = check_path(m, robot, r.path, r.controls, start, problem.goal)
        assert not bad, f"{planner} on {kind}: {bad[:3]}"
        # It had to go round the wall: through the gap near the top.
        assert r.path[:, 1].max() > oy + 28.0 * res


def test_movingai_scenario_plans(tmp_path: Path) -> None:
    path, _ = _make("movingai", tmp_path)
    scen = tmp_path / "room.map.scen"
    scen.write_text("version 1\n0\troom.map\t60\t40\t8\t31\t52\t31\t60.0\n")
    m = mtrrt.load_map(path)
    (sx, sy), (gx, gy) = scenario_to_world(load_scen(scen)[0], m)
    problem = mtrrt.Problem(
        map=m,
        start=(sx, sy, 0.0),
        goal=mtrrt.Goal(gx, gy, 2.0),
        robot=ROBOT,
        params={"mt-rrt": {"connect_radius": 4.0, "gmm_sigma_x": 1.0, "gmm_sigma_y": 1.0}},
    )
    r = mtrrt.plan(problem, "mt-rrt", seed=0)
    assert r.solved
    assert not check_path(m, ROBOT, r.path, r.controls, problem.start, problem.goal)
    # The listed optimal length is a lower bound for a unicycle path.
    assert r.trajectory_length >= 0.99 * (gx - sx)

"""The independent checker must catch every kind of broken path or tree, and accept valid ones."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mtrrt.maps import MapData
from mtrrt.problem import Footprint, Goal, Robot

from checker import arc_end, check_path, check_tree, collision_mask, rk4_end

ROBOT = Robot(Footprint.disk(2.0), v_min=0.0, v_max=10.0, omega_max=1.5, a_v=10.0, a_omega=3.0, dt=0.5)
H, W = 60, 100


def _goal(xy: object, radius: float, heading: float | None = None, tolerance: float | None = None) -> Goal:
    x, y = (float(v) for v in xy)  # type: ignore[attr-defined]
    return Goal(x, y, radius, heading=heading, heading_tolerance=tolerance)


def grid(*cells: tuple[int, int]) -> np.ndarray:
    """A free H x W grid with the given (column, y-row from the bottom) cells occupied."""
    occ = np.zeros((H, W), dtype=bool)
    for c, k in cells:
        occ[H - 1 - k, c] = True
    return occ


def wall_map() -> MapData:
    """A 3-cell thick wall at x in [50, 53), y in [20, 60)."""
    occ = np.zeros((H, W), dtype=bool)
    occ[: H - 20, 50:53] = True
    return MapData.from_occupancy(occ)


def drive(start: tuple[float, float, float], controls: list[tuple[float, float]]) -> tuple[np.ndarray, np.ndarray]:
    """Path (N, 5) and controls (N-1, 3) from holding each (v, omega) for dt."""
    states = [np.array([*start, 0.0, 0.0])]
    for v, w in controls:
        x, y, th = arc_end(states[-1][:3], v, w, ROBOT.dt)
        states.append(np.array([x, y, th, v, w]))
    ctrl = np.array([[v, w, ROBOT.dt] for v, w in controls]).reshape(-1, 3)
    return np.array(states), ctrl


VALID = [
    (5.0, 0.0),
    (10.0, 0.0),
    (10.0, 0.4),
    (10.0, 0.4),
    (10.0, -0.5),
    (10.0, -0.5),
    (10.0, 0.0),
    (10.0, 0.0),
    (10.0, 0.0),
    (5.0, 0.0),
]


def test_accepts_a_valid_path() -> None:
    path, ctrl = drive((10.0, 10.0, 0.0), VALID)
    assert path[-1, 0] > 53, "the path passes under the wall"
    assert check_path(wall_map(), ROBOT, path, ctrl, (10, 10, 0), _goal(path[-1, :2] + (1.0, 0.0), 2.0)) == []


def test_path_through_a_wall() -> None:
    path, ctrl = drive((10.0, 40.0, 0.0), [(5.0, 0.0)] + [(10.0, 0.0)] * 9)
    out = check_path(wall_map(), ROBOT, path, ctrl, (10, 40, 0), _goal(path[-1, :2], 1.0))
    assert out and all("collides with an obstacle" in m for m in out)
    # the disk (radius 2) first overlaps x = 50 past centre x = 48, in segment 8 (x 47.5 -> 52.5)
    assert out[0].startswith("segment 8: footprint collides")


def test_corner_clip_between_coarse_samples() -> None:
    # One pixel [30, 31] x [14, 15]; a 45-degree line passes 1.95 from its corner (31, 14): overlap depth 0.05.
    m = MapData.from_occupancy(grid((30, 14)))
    d = np.array([1.0, 1.0]) / math.sqrt(2)
    n = np.array([1.0, -1.0]) / math.sqrt(2)
    start_xy = np.array([31.0, 14.0]) + 1.95 * n - 6.5 * d
    start = (*start_xy, math.pi / 4)
    path, ctrl = drive(start, [(5.0, 0.0)] * 2 + [(10.0, 0.0)])
    coarse = np.concatenate([path[:, :3], (path[1:, :3] + path[:-1, :3]) / 2])
    assert not collision_mask(m, ROBOT, coarse)[0].any(), "nodes and midpoints alone look free"
    out = check_path(m, ROBOT, path, ctrl, start, _goal(path[-1, :2], 1.0))
    assert len(out) == 1 and out[0].startswith("segment 2: footprint collides")


def test_acceleration_and_limit_violations() -> None:
    path, ctrl = drive((10.0, 10.0, 0.0), [(10.0, 0.0), (10.0, 1.5), (10.0, -1.5)])
    out = check_path(wall_map(), ROBOT, path, ctrl, (10, 10, 0), _goal(path[-1, :2], 1.0))
    assert any(m.startswith("segment 0: |dv| = 10 exceeds a_v * dt = 5") for m in out), out
    assert any(m.startswith("segment 2: |d omega| = 3 exceeds a_omega * dt = 1.5") for m in out), out
    assert not any("segment 1" in m for m in out), out
    path, ctrl = drive((10.0, 10.0, 0.0), [(5.0, 0.0), (10.0, 1.0), (11.0, 1.6)])
    out = check_path(wall_map(), ROBOT, path, ctrl, (10, 10, 0), _goal(path[-1, :2], 1.0))
    assert "segment 2: v = 11 outside [v_min, v_max] = [0, 10]" in out
    assert "segment 2: |omega| = 1.6 exceeds omega_max = 1.5" in out
    assert len(out) == 2


def test_broken_arc_and_mismatched_state() -> None:
    path, ctrl = drive((10.0, 10.0, 0.0), VALID)
    goal = path[-1, :2]
    bad = path.copy()
    bad[3, 1] += 1e-4
    out = check_path(wall_map(), ROBOT, bad, ctrl, (10, 10, 0), _goal(goal, 2.0))
    assert any(m.startswith("segment 2: the arc ends at") and "not at path[3]" in m for m in out), out
    assert any(m.startswith("segment 3: the arc ends at") for m in out), out  # path[3] also starts segment 3
    bad = path.copy()
    bad[3, 2] += 2 * math.pi  # heading only modulo 2 pi
    assert check_path(wall_map(), ROBOT, bad, ctrl, (10, 10, 0), _goal(goal, 2.0)) == []
    bad = path.copy()
    bad[4, 4] = 0.0
    out = check_path(wall_map(), ROBOT, bad, ctrl, (10, 10, 0), _goal(goal, 2.0))
    assert any(m.startswith("segment 3: path[4] (v, omega)") for m in out), out
    bad_ctrl = ctrl.copy()
    bad_ctrl[1, 2] = 0.4
    out = check_path(wall_map(), ROBOT, path, bad_ctrl, (10, 10, 0), _goal(goal, 2.0))
    assert "segment 1: duration 0.4 != dt 0.5" in out
    out = check_path(wall_map(), ROBOT, path, ctrl, (10, 10.1, 0), _goal(goal, 2.0))
    assert out[0].startswith("path[0]") and "does not equal start" in out[0]
    assert check_path(wall_map(), ROBOT, path, ctrl[:-1], (10, 10, 0), _goal(goal, 2.0))[0].startswith("controls must")


def test_goal_checks() -> None:
    path, ctrl = drive((10.0, 10.0, 0.0), VALID)
    end = path[-1]
    out = check_path(wall_map(), ROBOT, path, ctrl, (10, 10, 0), _goal(end[:2] + (3.0, 0.0), 2.0))
    assert len(out) == 1 and out[0].startswith("goal: the path ends 3 from the goal")
    assert check_path(wall_map(), ROBOT, path, ctrl, (10, 10, 0), _goal(end[:2], 2.0, end[2] + 0.1, 0.15)) == []
    out = check_path(wall_map(), ROBOT, path, ctrl, (10, 10, 0), _goal(end[:2], 2.0, end[2] + 0.1, 0.05))
    assert len(out) == 1 and out[0].startswith("goal: final heading")


def test_leaving_the_bounds() -> None:
    m = MapData.from_occupancy(np.zeros((H, W), dtype=bool))
    path, ctrl = drive((10.0, 3.0, -math.pi / 2), [(2.0, 0.0)])  # centre ends at y = 2: the disk touches y = 0
    assert check_path(m, ROBOT, path, ctrl, path[0, :3], _goal(path[-1, :2], 1.0)) == []
    path, ctrl = drive((10.0, 3.0, -math.pi / 2), [(3.0, 0.0)])
    out = check_path(m, ROBOT, path, ctrl, path[0, :3], _goal(path[-1, :2], 1.0))
    assert len(out) == 1 and "leaves the map bounds" in out[0]


def test_exact_arc_matches_rk4() -> None:
    rng = np.random.default_rng(0)
    n = 400
    states = np.column_stack([rng.uniform(-50, 50, n), rng.uniform(-50, 50, n), rng.uniform(-4, 4, n)])
    v = rng.uniform(-5, 20, n)
    w = np.concatenate([np.zeros(20), np.full(20, 1e-12), np.full(20, -1e-7), rng.uniform(-3, 3, n - 60)])
    t = np.where(rng.random(n) < 0.5, 0.5, rng.uniform(0.01, 3.0, n))
    exact = arc_end(states, v, w, t)
    numeric = rk4_end(states, v, w, t, steps=1000)
    assert np.max(np.abs(exact - numeric)) < 1e-9
    # and a quarter circle by hand: v = 1, omega = 1, t = pi/2 from the origin facing +x ends at (1, 1)
    np.testing.assert_allclose(arc_end(np.zeros(3), 1.0, 1.0, math.pi / 2), [1.0, 1.0, math.pi / 2], atol=1e-15)


def test_polygon_footprints_use_exact_overlap() -> None:
    rect = Robot(Footprint.rectangle(4.0, 2.0), 0.0, 10.0, 1.5, 10.0, 3.0, 0.5)
    m = MapData.from_occupancy(grid((12, 10)))  # square [12, 13] x [10, 11]
    # heading 0 at x = 10: body spans x in [8, 12] -> touches the square's left edge only
    poses = np.array([[10.0, 10.0, 0.0], [10.01, 10.0, 0.0], [10.01, 10.0, math.pi / 2]])
    assert collision_mask(m, rect, poses)[0].tolist() == [False, True, False]
    # rotated 45 degrees: the square sits inside the bounding box but outside the rectangle
    diamond = Robot(Footprint.rectangle(4.0, 4.0), 0.0, 10.0, 1.5, 10.0, 3.0, 0.5)
    poses = np.array([[10.6, 8.4, math.pi / 4], [11.0, 9.0, math.pi / 4]])
    assert collision_mask(m, diamond, poses)[0].tolist() == [False, True]
    tri = Robot(Footprint.polygon([[2, 0], [-1, 1], [-1, -1]]), 0.0, 10.0, 1.5, 10.0, 3.0, 0.5)
    # tip (2, 0) forward; the back edge x = -1 spans y in [-1, 1]
    poses = np.array([[10.1, 10.5, 0.0], [9.9, 10.5, 0.0], [10.5, 10.5, math.pi], [11.5, 10.5, math.pi]])
    assert collision_mask(m, tri, poses)[0].tolist() == [True, False, False, True]


def test_vector_scene_shapes() -> None:
    m = MapData.from_shapes(
        (0, 0, 40, 40), rectangles=[[10, 10, 12, 20]], circles=[[30, 30, 3]], polygons=([[20, 0], [24, 0], [20, 4]],)
    )
    disk = ROBOT  # radius 2
    poses = np.array(
        [
            [7.9, 15, 0],
            [8.1, 15, 0],  # rectangle's left edge at x = 10
            [30, 34.9, 0],
            [30, 35.1, 0],  # circle reaches y = 33
            [23.3, 3.3, 0],
            [24.0, 4.0, 0],  # polygon's hypotenuse x + y = 24: distances 1.84 and 2.83
            [22.9, 3.0, 0],
        ]
    )
    assert collision_mask(m, disk, poses)[0].tolist() == [False, True, True, False, True, False, True]
    rect = Robot(Footprint.rectangle(4.0, 2.0), 0.0, 10.0, 1.5, 10.0, 3.0, 0.5)
    poses = np.array([[7.9, 15, 0], [8.1, 15, 0], [30, 34.1, math.pi / 2], [30, 34.9, 0], [30, 33.9, 0]])
    assert collision_mask(m, rect, poses)[0].tolist() == [False, True, True, False, True]
    hit, out = collision_mask(m, disk, np.array([[1.9, 20, 0], [2.0, 20, 0]]))
    assert out.tolist() == [True, False] and not hit.any()


def rooted_tree() -> tuple[np.ndarray, np.ndarray]:
    """A small tree grown by arcs; children listed before parents to exercise arbitrary order."""
    root = np.array([10.0, 10.0, 0.0, 0.0, 0.0])

    def child(parent: np.ndarray, v: float, w: float) -> np.ndarray:
        return np.array([*arc_end(parent[:3], v, w, ROBOT.dt), v, w])

    a = child(root, 5.0, 0.5)
    b = child(a, 8.0, 1.0)
    c = child(root, 5.0, -0.5)
    nodes = np.array([b, c, a, root])
    parents = np.array([2, 3, 3, -1])
    return nodes, parents


def test_tree_valid_and_arbitrary_order() -> None:
    nodes, parents = rooted_tree()
    assert check_tree(wall_map(), ROBOT, nodes, parents, "rooted") == []


def test_tree_parent_errors() -> None:
    nodes, parents = rooted_tree()
    m = wall_map()
    cyc = parents.copy()
    cyc[2] = 0  # 0 -> 2 -> 0
    assert any("cycle" in s for s in check_tree(m, ROBOT, nodes, cyc, "rooted"))
    assert check_tree(m, ROBOT, nodes, np.array([2, 3, 7, -1]), "rooted") == ["node 2: invalid parent 7"]
    assert check_tree(m, ROBOT, nodes, np.array([0, 3, 3, -1]), "rooted") == ["node 0: invalid parent 0"]
    two_roots = check_tree(m, ROBOT, nodes, np.array([2, -1, 3, -1]), "rooted")
    assert any("exactly one root" in s for s in two_roots)
    with pytest.raises(ValueError, match="kind"):
        check_tree(m, ROBOT, nodes, parents, "forest")


def test_tree_edges() -> None:
    nodes, parents = rooted_tree()
    m = wall_map()
    moved = nodes.copy()
    moved[0, 0] += 0.01
    out = check_tree(m, ROBOT, moved, parents, "rooted")
    expected = (
        f"edge 2->0: the arc ends at ({', '.join(f'{v:.9g}' for v in nodes[0, :3])}), "
        f"not at node 0 ({', '.join(f'{v:.9g}' for v in moved[0, :3])})"
    )
    assert out == [expected]
    jerk = nodes.copy()
    jerk[0, 3] = 10.5  # too fast and too big a jump
    out = check_tree(m, ROBOT, jerk, parents, "rooted")
    assert any("v = 10.5 outside" in s for s in out) and any("|dv|" in s for s in out)
    # straight edges: through the wall, then around it
    # (each child faces along the edge into it, as the planners store it)
    straight = np.array(
        [[45.0, 40.0, 0, 0, 0], [58.0, 40.0, 0, 0, 0], [45.0, 10.0, -np.pi / 2, 0, 0], [58.0, 10.0, 0, 0, 0]]
    )
    out = check_tree(m, ROBOT, straight, np.array([-1, 0, 0, 2]), "heuristic")
    assert out == ["edge 0->1: footprint collides with an obstacle"]
    # A stored heading that is not the edge's direction is reported.
    turned = straight.copy()
    turned[3, 2] = 1.0
    assert any("not the edge's direction" in s for s in check_tree(m, ROBOT, turned, np.array([-1, 0, 0, 2]), "goal"))
    assert check_tree(m, ROBOT, straight[[0, 2, 3]], np.array([-1, 0, 1]), "goal") == []
    outside = straight.copy()
    outside[3, 0] = 120.0
    out = check_tree(m, ROBOT, outside[[0, 2, 3]], np.array([-1, 0, 1]), "goal")
    assert "node 2 (120, 10) is outside the map bounds" in out and "edge 1->2: footprint leaves the map bounds" in out


def test_two_hundred_arc_segments_check_out() -> None:
    m = MapData.from_occupancy(np.zeros((400, 400), dtype=bool))
    controls = [(5.0, 0.0)] + [(10.0, 0.5)] * 199  # circles of radius 20
    path, ctrl = drive((200.0, 180.0, 0.0), controls)
    assert check_path(m, ROBOT, path, ctrl, path[0, :3], _goal(path[-1, :2], 1.0)) == []

"""Every planner on every bundled map: solved, and every path and tree passes the
independent checker in tests/checker.py (fine sampling against the occupancy grid)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mtrrt

from checker import check_path, check_tree
from conftest import BUNDLED

SEEDS = range(100)
ANYTIME = {p["name"] for p in mtrrt.planner_info() if p["anytime"]}


def _violations(problem: mtrrt.Problem, r: mtrrt.Result) -> list[str]:
    return check_path(problem.map, problem.robot, r.path, r.controls, problem.start, problem.goal)


@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
@pytest.mark.parametrize("name", BUNDLED)
def test_solves_98_of_100_seeds_and_every_path_is_valid(bundled: dict, name: str, planner: str) -> None:
    problem = bundled[name]
    solved = 0
    # An anytime planner (SST) improves until its budget ends: a smaller one keeps this quick.
    budget = {"max_iterations": 20_000} if planner in ANYTIME else {}
    for seed in SEEDS:
        r = mtrrt.plan(problem, planner, seed=seed, keep_trees=False, **budget)
        if not r.solved:
            assert r.approximate and r.status in ("iteration limit", "time limit")
            continue
        solved += 1
        bad = _violations(problem, r)
        assert not bad, f"{planner} on {name}, seed {seed}: {bad[:3]}"
        assert r.trajectory_length == pytest.approx(np.abs(r.controls[:, 0] * r.controls[:, 2]).sum())
    assert solved >= 98, f"{planner} solved {name} in only {solved} of {len(SEEDS)} seeds"


@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
def test_tree_invariants(bundled: dict, planner: str) -> None:
    problem = bundled["clutter"]
    r = mtrrt.plan(problem, planner, seed=5, **({"max_iterations": 20_000} if planner in ANYTIME else {}))
    assert r.solved
    kinds = [t.kind for t in r.trees]
    assert kinds[0] == "rooted"
    assert set(kinds[1:]) <= {"mt-rrt": {"heuristic"}, "b2u-rrt": {"goal"}}.get(planner, set())
    total = 0
    for t in r.trees:
        total += len(t.nodes)
        bad = check_tree(problem.map, problem.robot, t.nodes, t.parents, t.kind)
        assert not bad, f"{planner} {t.kind} tree: {bad[:3]}"
    # The path is a branch of the rooted tree.
    rooted = r.trees[0].nodes
    for state in r.path:
        assert np.any(np.all(np.isclose(rooted, state, atol=0, rtol=0), axis=1))
    if planner != "mt-rrt":
        # Nothing is ever deleted: every node counted is in a returned tree.
        assert total == r.stats.nodes
    if planner == "mt-rrt":
        s = r.stats.extras
        alive = len(r.trees) - 1
        assert s["heuristic_trees_alive"] == alive
        # Every heuristic tree ever planted is alive, merged into another, or consumed.
        assert s["heuristic_trees_created"] == alive + s["heuristic_trees_merged"] + s["heuristic_trees_consumed"]
        assert s["heuristic_trees_consumed"] >= 1
        assert total <= r.stats.nodes


@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
def test_same_seed_same_result_bit_for_bit(bundled: dict, planner: str) -> None:
    problem = bundled["room"]
    a = mtrrt.plan(problem, planner, seed=11)
    b = mtrrt.plan(problem, planner, seed=11)
    c = mtrrt.plan(problem, planner, seed=12)
    assert a.path.tobytes() == b.path.tobytes()
    assert a.controls.tobytes() == b.controls.tobytes()
    for ta, tb in zip(a.trees, b.trees, strict=True):
        assert ta.nodes.tobytes() == tb.nodes.tobytes() and ta.parents.tobytes() == tb.parents.tobytes()
    clock = {"time_s", "elapsed_s", "solution_time_s"}

    def counts(r: mtrrt.Result) -> dict:
        return {k: v for k, v in r.stats.as_dict().items() if k not in clock}

    assert counts(a) == counts(b)
    assert a.path.tobytes() != c.path.tobytes()


def test_goal_heading_is_honoured(bundled: dict) -> None:
    clutter = bundled["clutter"]
    problem = clutter.replace(goal=clutter.goal.replace(heading=np.pi / 2, heading_tolerance=0.3))
    r = mtrrt.plan(problem, "rrt", seed=3)
    assert r.solved
    end = r.path[-1]
    assert abs((end[2] - np.pi / 2 + np.pi) % (2 * np.pi) - np.pi) <= 0.3


def test_iteration_budget_stops_the_search(bundled: dict) -> None:
    for planner in mtrrt.PLANNERS:
        r = mtrrt.plan(bundled["maze"], planner, seed=0, max_iterations=50)
        assert not r.solved and r.status == "iteration limit"
        assert r.stats.iterations <= 50
        # The approximate path leads from the start to the closest state reached.
        assert r.approximate and len(r.path) >= 1 and len(r.controls) == len(r.path) - 1
        assert np.allclose(r.path[0, :3], bundled["maze"].start)
        assert r.stats.trajectory_length is None and r.stats.solution_time_s is None
        goal = bundled["maze"].goal
        d = max(0.0, float(np.hypot(r.path[-1, 0] - goal.x, r.path[-1, 1] - goal.y)) - goal.radius)
        assert r.goal_distance == pytest.approx(d)
    # A run that adds no state: its approximate path is the start alone, of length +0.0.
    one = mtrrt.plan(bundled["maze"], "rrt", seed=0, max_iterations=1)
    length = one.stats.approximate_length
    assert len(one.path) == 1 and length is not None and math.copysign(1.0, length) == 1.0


def test_rectangle_footprint_paths_are_valid(bundled: dict) -> None:
    problem = bundled["clutter"]
    robot = problem.robot.__class__(
        mtrrt.Footprint.rectangle(10.0, 6.0),
        **{k: getattr(problem.robot, k) for k in ("v_min", "v_max", "omega_max", "a_v", "a_omega", "dt")},
    )
    problem = problem.replace(robot=robot)
    for planner in mtrrt.PLANNERS:
        r = mtrrt.plan(problem, planner, seed=2)
        assert r.solved, planner
        assert not _violations(problem, r), planner


def _as_box(problem: mtrrt.Problem) -> mtrrt.Problem:
    """The same problem with a 6 x 4 box for the robot (same limits)."""
    limits = ("v_min", "v_max", "omega_max", "a_v", "a_omega", "dt")
    robot = problem.robot.__class__(
        mtrrt.Footprint.rectangle(6.0, 4.0), **{k: getattr(problem.robot, k) for k in limits}
    )
    return problem.replace(robot=robot)


def test_sight_filter_drops_samples_for_a_disk_and_leaves_other_footprints_alone(bundled: dict) -> None:
    # A box would be swept turned to face each sample, a pose it may never need: the filter
    # stays off for it, even under the position metric, so both settings make the same run.
    def run(problem: mtrrt.Problem, sight: str) -> mtrrt.Stats:
        return mtrrt.plan(problem, "rrt", seed=4, metric="position", sight_filter=sight).stats

    disk = bundled["maze"]
    assert run(disk, "on").extend_calls < run(disk, "off").extend_calls
    box = _as_box(disk)
    on, off = run(box, "on"), run(box, "off")
    assert on.extend_calls == off.extend_calls and on.nodes == off.nodes


def test_sample_gap_thins_a_disk_under_the_position_metric_only(bundled: dict) -> None:
    # Crowded samples are dropped only where the distance to the nearest node is a
    # position's: a box picks its node by pose, so both settings make the same run.
    def run(problem: mtrrt.Problem, gap: float) -> mtrrt.Stats:
        return mtrrt.plan(problem, "rrt", seed=4, sample_gap=gap).stats

    disk = bundled["maze"]
    assert run(disk, 0.25).extend_calls < run(disk, 0.0).extend_calls
    box = _as_box(disk)
    on, off = run(box, 0.25), run(box, 0.0)
    assert on.extend_calls == off.extend_calls and on.nodes == off.nodes


def test_kiddo_remove_miss_does_not_break_nearest(bundled: dict) -> None:
    # This seed made kiddo 5.3's `remove` miss a retired node's point: the k-d tree kept an
    # empty site and the next nearest-neighbour query panicked. The index is now rebuilt then.
    r = mtrrt.plan(bundled["maze"], "b2u-rrt", seed=3199471822, time_limit=30.0, max_iterations=200_000)
    assert r.solved


def _depths(parents: np.ndarray) -> list[int]:
    """Edges from each node up to its tree's root."""
    out = []
    for n in range(len(parents)):
        d = 0
        while parents[n] >= 0:
            n, d = int(parents[n]), d + 1
        out.append(d)
    return out


def test_b2u_guides_along_the_branch_that_met_or_the_whole_tree(bundled: dict) -> None:
    problem = bundled["maze"]
    met = 0
    for seed in range(6):
        branch = mtrrt.plan(problem, "b2u-rrt", seed=seed)
        whole = mtrrt.plan(problem, "b2u-rrt", seed=seed, guide="tree")
        assert branch.solved and whole.solved
        if whole.stats.extras["trees_met"]:
            # The paper's reading: every goal-tree node is a GMM component.
            assert whole.stats.extras["guide_nodes"] == whole.stats.extras["goal_tree_nodes"]
        if branch.stats.extras["trees_met"]:
            met += 1
            goal_tree = next(t for t in branch.trees if t.kind == "goal")
            # One branch: as many components as some node's depth + 1, fewer than the tree.
            assert branch.stats.extras["guide_nodes"] - 1 in set(_depths(goal_tree.parents))
            assert branch.stats.extras["guide_nodes"] < branch.stats.extras["goal_tree_nodes"]
    assert met >= 3

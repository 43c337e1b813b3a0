"""Statistics against hand computations."""

from __future__ import annotations

import csv
import io
import math

import pytest

from mtrrt.bench.stats import compute_table, peers_markdown, summarize, t_quantile, to_csv, to_markdown


@pytest.mark.parametrize(
    "df, q",
    [
        (1, 12.706204736),
        (2, 4.302652730),
        (3, 3.182446305),
        (10, 2.228138852),
        (49, 2.009575237),
        (1000, 1.962339081),
    ],
)
def test_t_quantile_matches_tables(df: int, q: float) -> None:
    assert t_quantile(0.975, df) == pytest.approx(q, abs=1e-7)
    assert t_quantile(0.025, df) == pytest.approx(-q, abs=1e-7)


def test_summary_by_hand() -> None:
    s = summarize([4.0, 1.0, 3.0, 2.0])
    assert (s.n, s.mean, s.median) == (4, 2.5, 2.5)
    assert s.variance == pytest.approx(5.0 / 3.0)  # divisor n - 1
    half = 3.182446305284263 * math.sqrt(5.0 / 3.0 / 4.0)
    assert (s.ci_low, s.ci_high) == (pytest.approx(2.5 - half), pytest.approx(2.5 + half))
    assert summarize([7.0, 1.0, 4.0]).median == 4.0
    one = summarize([3.0])
    assert one.mean == 3.0 and math.isnan(one.variance) and math.isnan(one.ci_low)
    assert summarize([]).n == 0 and summarize([None, float("nan"), 2.0]).n == 1


def _runs() -> list[dict]:
    rows = []
    # rrt on "a": times 1, 3 (mean 2, var 2); an unsolved run is left out of the metrics
    for t, n in [(1.0, 10), (3.0, 20)]:
        rows.append(
            {
                "map": "a",
                "planner": "rrt",
                "solved": 1,
                "time": t,
                "solution_length": 10.0,
                "invalid_connections": n,
            }
        )
    rows.append(
        {
            "map": "a",
            "planner": "rrt",
            "solved": 0,
            "time": 99.0,
            "solution_length": None,
            "invalid_connections": 1000,
        }
    )
    # mt-rrt on "a": times 0.5, 1.5 (mean 1, var 0.5)
    for t, n in [(0.5, 5), (1.5, 5)]:
        rows.append(
            {
                "map": "a",
                "planner": "mt-rrt",
                "solved": 1,
                "time": t,
                "solution_length": 12.0,
                "invalid_connections": n,
            }
        )
    return rows


def test_normalized_to_rrt() -> None:
    table = compute_table(_runs(), reference="rrt", maps=["a"], planners=["rrt", "mt-rrt"])
    assert table.runs[("a", "rrt")] == 3 and table.solved[("a", "rrt")] == 2
    assert table.success("a", "rrt") == pytest.approx(2 / 3)
    rrt, mt = table.cell("a", "rrt", "time"), table.cell("a", "mt-rrt", "time")
    assert (rrt.summary.mean, rrt.summary.variance) == (2.0, 2.0)
    assert (rrt.mean_norm, rrt.var_norm) == (1.0, 1.0)
    assert (mt.mean_norm, mt.var_norm) == (0.5, 0.25)
    inv = table.cell("a", "mt-rrt", "invalid_connections")
    assert inv.mean_norm == pytest.approx(5 / 15)
    assert math.isnan(inv.var_norm) is False and inv.var_norm == 0.0
    assert table.cell("a", "mt-rrt", "solution_length").mean_norm == pytest.approx(1.2)
    # rrt's length has zero variance: the ratio is undefined, not infinite
    assert math.isnan(table.cell("a", "mt-rrt", "solution_length").var_norm)


def test_markdown_and_csv() -> None:
    table = compute_table(_runs(), reference="rrt", maps=["a"], planners=["rrt", "mt-rrt"])
    md = to_markdown(table)
    assert "| a | mt-rrt | 2/2 | 0.5 | 1.2 | 0.333 | 0.25 | — | 0 |" in md
    rows = list(csv.DictReader(io.StringIO(to_csv(table))))
    row = next(r for r in rows if r["planner"] == "mt-rrt" and r["metric"] == "time")
    assert float(row["mean"]) == 1.0 and float(row["variance"]) == 0.5 and float(row["mean_norm"]) == 0.5
    assert row["runs"] == "2" and row["n"] == "2"
    half = 12.706204736174698 * math.sqrt(0.5 / 2)
    assert float(row["ci95_high"]) == pytest.approx(1.0 + half)


def test_peer_ratio() -> None:
    runs = _runs() + [
        {"map": "a", "planner": "control_RRT", "solved": 1, "time": 4.0},
        {"map": "a", "planner": "control_RRT", "solved": 0, "time": 30.0},
    ]
    table = compute_table(runs, reference="rrt", maps=["a"], planners=["rrt", "mt-rrt", "control_RRT"])
    md = peers_markdown(table, ["rrt", "mt-rrt"], ["control_RRT"])
    assert "| a | control_RRT | 1/2 | 4 | 4 |" in md
    assert "| a | mt-rrt | 0.25 |" in md and "| a | rrt | 0.5 |" in md


def test_peer_control_effort_is_the_cores_on_one_step_controls() -> None:
    import mtrrt
    from mtrrt import _core
    from mtrrt.bench.peers import control_effort

    room = mtrrt.load_problem("room")
    r = mtrrt.plan(room, "rrt", seed=3, max_iterations=20000)
    assert r.solved and r.stats.control_effort is not None and r.stats.control_effort > 0
    assert control_effort(r.path[0, 3:], r.controls) == pytest.approx(r.stats.control_effort, rel=1e-12)
    assert _core.path_measures(r.path, room.robot.dt)[2] == pytest.approx(r.stats.control_effort, rel=1e-12)
    # Twice the duration for the same changes: half the effort.
    slow = r.controls.copy()
    slow[:, 2] *= 2
    assert control_effort(r.path[0, 3:], slow) == pytest.approx(r.stats.control_effort / 2, rel=1e-12)

"""Statistics per map and planner: mean, variance, median and a 95 % confidence
interval, normalized to the reference planner (RRT) as in the paper's Fig. 3.

* variance is the sample variance (divisor n - 1);
* the confidence interval is the t-based interval for the mean,
  mean +/- t(0.975, n - 1) * s / sqrt(n) (Student t quantile computed here, no SciPy);
* the paper's three metrics (time to first solution, trajectory length, invalid
  connections) and the counts behind them are taken over the *solved* runs; the
  success rate is over all runs;
* normalized values are ours / reference for the same map and metric (the paper's
  "normalized to the corresponding value of RRT"), so the reference is 1.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "EXTRA_METRICS",
    "METRICS",
    "Cell",
    "Summary",
    "Table",
    "compute_table",
    "peers_markdown",
    "solve_times",
    "summarize",
    "t_quantile",
    "to_csv",
    "to_markdown",
]

# (database column, label) of the paper's three metrics, in Fig. 3 order.
METRICS: tuple[tuple[str, str], ...] = (
    ("time", "Time"),
    ("solution_length", "Trajectory Length"),
    ("invalid_connections", "Invalid Connection"),
)
EXTRA_METRICS: tuple[tuple[str, str], ...] = (
    ("duration_s", "Duration (s)"),
    ("control_effort", "Control effort"),
    ("length_ratio", "Length / its lower bound"),
    ("duration_ratio", "Duration / its lower bound"),
    ("extend_calls", "Extend calls"),
    ("rooted_invalid", "Invalid connections (rooted tree)"),
    ("iterations", "Iterations"),
    ("graph_states", "Nodes"),
    ("collision_checks", "Collision checks"),
    ("peak_memory", "Peak memory (MB)"),
)


# -- Student t quantile ------------------------------------------------------------


def t_quantile(p: float, df: float) -> float:
    """The p-quantile of Student's t distribution with ``df`` degrees of freedom (scipy.stats)."""
    if not 0.0 < p < 1.0 or df <= 0:
        raise ValueError(f"t_quantile needs 0 < p < 1 and df > 0, got p={p}, df={df}")
    from scipy import stats

    return float(stats.t.ppf(p, df))


# -- summaries ---------------------------------------------------------------------


@dataclass(frozen=True)
class Summary:
    n: int
    mean: float
    variance: float  # sample variance, divisor n - 1 (NaN for n < 2)
    median: float
    ci_low: float  # t-based 95 % confidence interval of the mean (NaN for n < 2)
    ci_high: float

    @property
    def std(self) -> float:
        return math.sqrt(self.variance) if not math.isnan(self.variance) else math.nan


def summarize(values: Iterable[float | None], confidence: float = 0.95) -> Summary:
    xs = sorted(float(v) for v in values if v is not None and not math.isnan(float(v)))
    n = len(xs)
    if n == 0:
        nan = math.nan
        return Summary(0, nan, nan, nan, nan, nan)
    mean = math.fsum(xs) / n
    median = xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])
    if n < 2:
        return Summary(n, mean, math.nan, median, math.nan, math.nan)
    var = math.fsum((x - mean) ** 2 for x in xs) / (n - 1)
    half = t_quantile(0.5 + confidence / 2.0, n - 1) * math.sqrt(var / n)
    return Summary(n, mean, var, median, mean - half, mean + half)


def solve_times(runs: Iterable[Mapping[str, Any]], map_: str, planner: str) -> tuple[list[float], int]:
    """The sorted times to first solution of ``planner``'s solved runs on ``map_``, and
    how many runs it had (solved, unsolved and crashed): the fraction solved by time t
    is ``bisect_right(times, t) / n``, Planner Arena's solved-over-time curve."""
    n = 0
    times: list[float] = []
    for r in runs:
        if r.get("map") != map_ or r.get("planner") != planner:
            continue
        n += 1
        t = r.get("time")
        if r.get("solved") and t is not None and math.isfinite(float(t)):
            times.append(float(t))
    return sorted(times), n


@dataclass(frozen=True)
class Cell:
    """One metric of one planner on one map."""

    map: str
    planner: str
    metric: str
    summary: Summary
    mean_norm: float  # mean / reference mean (NaN when undefined)
    var_norm: float  # variance / reference variance


@dataclass(frozen=True)
class Table:
    maps: tuple[str, ...]
    planners: tuple[str, ...]
    reference: str
    metrics: tuple[tuple[str, str], ...]
    cells: dict[tuple[str, str, str], Cell]  # (map, planner, metric)
    runs: dict[tuple[str, str], int]  # (map, planner) -> number of runs
    solved: dict[tuple[str, str], int]

    def cell(self, map_: str, planner: str, metric: str) -> Cell:
        return self.cells[(map_, planner, metric)]

    def success(self, map_: str, planner: str) -> float:
        n = self.runs.get((map_, planner), 0)
        return self.solved.get((map_, planner), 0) / n if n else math.nan


def _ratio(a: float, b: float) -> float:
    if math.isnan(a) or math.isnan(b) or b == 0.0:
        return math.nan
    return a / b


def compute_table(
    runs: Sequence[Mapping[str, Any]],
    *,
    reference: str = "rrt",
    maps: Sequence[str] | None = None,
    planners: Sequence[str] | None = None,
    metrics: Sequence[tuple[str, str]] = METRICS + EXTRA_METRICS,
) -> Table:
    """Statistics of ``runs`` (dicts with ``map``, ``planner``, ``solved`` and metric
    columns, as :func:`mtrrt.bench.database.read_runs` returns them)."""
    maps = list(maps) if maps is not None else list(dict.fromkeys(r["map"] for r in runs))
    planners = list(planners) if planners is not None else list(dict.fromkeys(r["planner"] for r in runs))
    groups: dict[tuple[str, str], list[Mapping[str, Any]]] = {}
    for r in runs:
        groups.setdefault((r["map"], r["planner"]), []).append(r)
    cells: dict[tuple[str, str, str], Cell] = {}
    n_runs: dict[tuple[str, str], int] = {}
    n_solved: dict[tuple[str, str], int] = {}
    summaries: dict[tuple[str, str, str], Summary] = {}
    for m in maps:
        for p in planners:
            group = groups.get((m, p), [])
            solved = [r for r in group if r.get("solved")]
            n_runs[(m, p)] = len(group)
            n_solved[(m, p)] = len(solved)
            for col, _ in metrics:
                summaries[(m, p, col)] = summarize(r.get(col) for r in solved)
    for (m, p, col), s in summaries.items():
        ref = summaries.get((m, reference, col))
        mean_norm = _ratio(s.mean, ref.mean) if ref else math.nan
        var_norm = _ratio(s.variance, ref.variance) if ref else math.nan
        cells[(m, p, col)] = Cell(m, p, col, s, mean_norm, var_norm)
    return Table(tuple(maps), tuple(planners), reference, tuple(metrics), cells, n_runs, n_solved)


# -- formatting --------------------------------------------------------------------


def _g(x: float, digits: int = 4) -> str:
    if math.isnan(x):
        return "—"
    if x == 0:
        return "0"
    if abs(x) >= 10**digits or abs(x) < 10 ** -(digits - 1):
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def to_markdown(table: Table, paper_metrics: int = 3) -> str:
    """Two Markdown tables: the Fig. 3 values (mean and variance normalized to the
    reference) and the details (n, mean, variance, median, 95 % CI per metric)."""
    ref = table.reference
    fig = table.metrics[:paper_metrics]
    out = io.StringIO()
    out.write(f"### Mean and variance normalized to {ref} (Fig. 3)\n\n")
    out.write(f"Over solved runs; variance with divisor n − 1; a value below 1 beats {ref}.\n\n")
    head = ["map", "planner", "success"]
    head += [f"{label} mean" for _, label in fig] + [f"{label} var" for _, label in fig]
    out.write("| " + " | ".join(head) + " |\n")
    out.write("|" + "|".join([":--", ":--"] + ["--:"] * (len(head) - 2)) + "|\n")
    for m in table.maps:
        for p in table.planners:
            row = [m, p, f"{table.solved[(m, p)]}/{table.runs[(m, p)]}"]
            row += [_g(table.cell(m, p, c).mean_norm, 3) for c, _ in fig]
            row += [_g(table.cell(m, p, c).var_norm, 3) for c, _ in fig]
            out.write("| " + " | ".join(row) + " |\n")
    out.write("\n### Details\n\n")
    out.write("n = solved runs; 95 % CI: t-based interval of the mean.\n\n")
    head = [
        "map",
        "planner",
        "metric",
        "n",
        "mean",
        "variance",
        "median",
        "95% CI",
        f"mean/{ref}",
        f"var/{ref}",
    ]
    out.write("| " + " | ".join(head) + " |\n")
    out.write("|" + "|".join([":--"] * 3 + ["--:"] * (len(head) - 3)) + "|\n")
    for m in table.maps:
        for p in table.planners:
            for col, label in table.metrics:
                c = table.cell(m, p, col)
                s = c.summary
                if s.n == 0 and col not in {k for k, _ in fig}:
                    continue
                ci = "—" if math.isnan(s.ci_low) else f"[{_g(s.ci_low)}, {_g(s.ci_high)}]"
                out.write(
                    "| "
                    + " | ".join(
                        [
                            m,
                            p,
                            label,
                            str(s.n),
                            _g(s.mean),
                            _g(s.variance),
                            _g(s.median),
                            ci,
                            _g(c.mean_norm, 3),
                            _g(c.var_norm, 3),
                        ]
                    )
                    + " |\n"
                )
    return out.getvalue()


CSV_FIELDS = (
    "map",
    "planner",
    "metric",
    "runs",
    "solved",
    "n",
    "mean",
    "variance",
    "std",
    "median",
    "ci95_low",
    "ci95_high",
    "mean_norm",
    "var_norm",
)


def to_csv(table: Table, path: str | Path | None = None) -> str:
    """The statistics in long form (one row per map, planner and metric)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_FIELDS)
    for m in table.maps:
        for p in table.planners:
            for col, _ in table.metrics:
                c = table.cell(m, p, col)
                s = c.summary
                w.writerow(
                    [
                        m,
                        p,
                        col,
                        table.runs[(m, p)],
                        table.solved[(m, p)],
                        s.n,
                        *(
                            _csvf(v)
                            for v in (
                                s.mean,
                                s.variance,
                                s.std,
                                s.median,
                                s.ci_low,
                                s.ci_high,
                                c.mean_norm,
                                c.var_norm,
                            )
                        ),
                    ]
                )
    text = buf.getvalue()
    if path is not None:
        Path(path).write_text(text, encoding="utf-8")
    return text


def _csvf(v: float) -> str:
    return "" if math.isnan(v) else repr(float(v))


def peers_markdown(table: Table, ours: Sequence[str], peers: Sequence[str]) -> str:
    """Ours beside OMPL's planners: success and time per planner, then the ratio of our
    mean time to each peer's (over solved runs; below 1 means ours is faster)."""
    out = io.StringIO()
    out.write("### Side by side with OMPL (identical problem)\n\n")
    out.write("Time: time to first solution over solved runs (s).\n\n")
    out.write("| map | planner | success | mean time | median time |\n|:--|:--|--:|--:|--:|\n")
    for m in table.maps:
        for p in [*ours, *peers]:
            s = table.cell(m, p, "time").summary
            out.write(f"| {m} | {p} | {table.solved[(m, p)]}/{table.runs[(m, p)]} | {_g(s.mean)} | {_g(s.median)} |\n")
    out.write("\nRatio of our mean time to each peer's (— where the peer never solved):\n\n")
    out.write("| map | planner | " + " | ".join(f"÷ {q}" for q in peers) + " |\n")
    out.write("|:--|:--|" + "--:|" * len(peers) + "\n")
    for m in table.maps:
        for p in ours:
            mine = table.cell(m, p, "time").summary.mean
            ratios = [_g(_ratio(mine, table.cell(m, q, "time").summary.mean), 3) for q in peers]
            out.write(f"| {m} | {p} | " + " | ".join(ratios) + " |\n")
    return out.getvalue()

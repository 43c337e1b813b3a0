"""The paper's figures with matplotlib (Agg backend, PNG files).

* :func:`figure3` — Fig. 3: a 2 x 3 grid (mean row, variance row; one column per map),
  bars per metric and planner, normalized to the reference planner (RRT = 1).
* :func:`figure2` — Fig. 2: a planner x map grid of the trees and the path of one run:
  map black on white, the tree rooted at the start orange, heuristic trees and the
  goal tree blue, the path red, the start a red dot, the goal a green dot (and its
  region a green circle).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mtrrt.planning import Tree
from mtrrt.plotting import draw_map, draw_path, draw_query, draw_trees

from .stats import METRICS, Table

__all__ = ["figure2", "figure3"]

PLANNER_COLORS = ("#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860")


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _pretty(name: str) -> str:
    return name.upper()  # rrt -> RRT, mt-rrt -> MT-RRT: labels come from the registry's names


def figure3(
    table: Table,
    path: str | Path,
    *,
    planners: Sequence[str] | None = None,
    metrics: Sequence[tuple[str, str]] = METRICS,
    dpi: int = 150,
) -> Path:
    """Fig. 3 of the paper from a statistics table; returns the PNG path."""
    plt = _pyplot()
    planners = list(planners or table.planners)
    maps = list(table.maps)
    fig, axes = plt.subplots(2, len(maps), figsize=(4.2 * len(maps), 6.4), squeeze=False)
    letters = "abcdefghijklmnopqrstuvwxyz"
    width = 0.8 / max(1, len(planners))
    x = np.arange(len(metrics))
    for row, (attr, what) in enumerate((("mean_norm", "Mean"), ("var_norm", "Variance"))):
        for col, m in enumerate(maps):
            ax = axes[row][col]
            for k, p in enumerate(planners):
                vals = [getattr(table.cell(m, p, c), attr) for c, _ in metrics]
                heights = [v if math.isfinite(v) else 0.0 for v in vals]
                bars = ax.bar(
                    x + (k - (len(planners) - 1) / 2) * width,
                    heights,
                    width,
                    label=_pretty(p),
                    color=PLANNER_COLORS[k % len(PLANNER_COLORS)],
                )
                for bar, v in zip(bars, vals, strict=False):
                    if not math.isfinite(v):
                        ax.annotate(
                            "n/a",
                            (bar.get_x() + bar.get_width() / 2, 0),
                            ha="center",
                            va="bottom",
                            fontsize=6,
                            rotation=90,
                        )
            ax.axhline(1.0, color="0.3", lw=0.8, ls="--")
            ax.set_xticks(x)
            ax.set_xticklabels([label for _, label in metrics], fontsize=8)
            ax.set_title(f"({letters[row * len(maps) + col]}) {m.capitalize()}, {what}.", fontsize=10)
            if col == 0:
                ax.set_ylabel(f"{what} / {_pretty(table.reference)}")
            ax.grid(axis="y", alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=len(planners), frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


def figure2(
    problems: Mapping[str, Any],
    illustrations: Mapping[tuple[str, str], Mapping[str, Any]],
    path: str | Path,
    *,
    maps: Sequence[str] | None = None,
    planners: Sequence[str] | None = None,
    dpi: int = 150,
) -> Path:
    """Fig. 2 of the paper: rows planners, columns maps; returns the PNG path."""
    plt = _pyplot()
    maps = list(maps or problems)
    planners = list(planners or dict.fromkeys(p for _, p in illustrations))
    letters = "abcdefghijklmnopqrstuvwxyz"
    aspect = 1.0
    if maps:
        m0 = problems[maps[0]].map
        aspect = float(m0.height) / float(m0.width) if float(m0.width) else 1.0
    fig, axes = plt.subplots(
        len(planners), len(maps), squeeze=False, figsize=(3.6 * len(maps), 3.6 * aspect * len(planners) + 0.4)
    )
    for i, p in enumerate(planners):
        for j, m in enumerate(maps):
            ax = axes[i][j]
            prob = problems[m]
            draw_map(ax, prob.map)
            ill = illustrations.get((m, p))
            if ill is not None:
                trees = [Tree(str(t["kind"]), np.asarray(t["nodes"]), np.asarray(t["parents"])) for t in ill["trees"]]
                draw_trees(ax, trees, p)
                if ill.get("solved"):
                    draw_path(ax, ill["path"], ill.get("controls", np.zeros((0, 3))))
            draw_query(ax, prob)
            status = "" if ill is None or ill.get("solved") else " (not solved)"
            ax.set_title(f"({letters[i * len(maps) + j]}) {m.capitalize()}, {_pretty(p)}.{status}", fontsize=9)
    fig.tight_layout()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out

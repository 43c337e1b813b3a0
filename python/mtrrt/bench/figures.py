"""The bench's figures with matplotlib (Agg backend, PNG files).

* :func:`solved_fraction` — solved fraction against time, as in OMPL's Planner Arena:
  one panel per map, x the time (log), y the fraction of a planner's runs (unsolved and
  crashed ones included) solved by then.
* :func:`boxplots` — box plots of time, trajectory length and invalid connections over
  the solved runs: a row per metric, a column per map, a box per planner.
* :func:`figure3` — Fig. 3: a 2 x 3 grid (mean row, variance row; one column per map),
  bars per metric and planner, normalized to the reference planner (RRT = 1).
* :func:`figure2` — Fig. 2: a planner x map grid of the trees and the path of one run:
  map black on white, the tree rooted at the start orange, heuristic trees and the
  goal tree blue, the path red, the start a red dot, the goal a green dot (and its
  region a green circle).

Planner names and colours come from the data (the labels in the runs, in the suite's
order) through :func:`display_name` and :func:`planner_colors`, shared by every figure,
so any planner label, ours or OMPL's, new or old, gets a name and a colour.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mtrrt.planning import Tree
from mtrrt.plotting import draw_map, draw_path, draw_query, draw_trees

from .stats import METRICS, Table, solve_times

__all__ = ["boxplots", "display_name", "figure2", "figure3", "panel_label", "planner_colors", "solved_fraction"]

# matplotlib's tab10, then the light halves of tab20: 20 distinct colours, then repeats.
PALETTE = (
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#7f7f7f",
    "#bcbd22",
    "#17becf",
    "#aec7e8",
    "#ffbb78",
    "#98df8a",
    "#ff9896",
    "#c5b0d5",
    "#c49c94",
    "#f7b6d2",
    "#c7c7c7",
    "#dbdb8d",
    "#9edae5",
)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def display_name(label: str) -> str:
    """A planner label as figures print it: an all-lower-case label (our planners:
    ``rrt``, ``mt-rrt``, ``sst``) in capitals, any other (``control_KPIECE1``) as it is."""
    return label.upper() if label == label.lower() else label


def planner_colors(planners: Sequence[str]) -> dict[str, str]:
    """A colour for each planner label, by its place in ``planners`` (pass the suite's
    labels, ours then the peers, so that every figure of a bench colours a planner
    alike). Any number of labels; past 20 the palette repeats."""
    return {p: PALETTE[i % len(PALETTE)] for i, p in enumerate(dict.fromkeys(planners))}


def _colors(planners: Sequence[str], colors: Mapping[str, str] | None) -> dict[str, str]:
    base = planner_colors(planners)
    if colors:
        base.update({p: c for p, c in colors.items() if p in base})
    return base


def _labels(runs: Sequence[Mapping[str, Any]], key: str, given: Sequence[str] | None) -> list[str]:
    return list(given) if given is not None else list(dict.fromkeys(str(r[key]) for r in runs))


def _grid(n: int, per_row: int = 3) -> tuple[int, int]:
    cols = max(1, min(n, per_row))
    return (n + cols - 1) // cols, cols


def _save(fig: Any, path: str | Path, dpi: int, palette: bool = False) -> Path:
    plt = _pyplot()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    if palette and out.suffix.lower() == ".png":
        _palette(out)
    return out


def _palette(png: Path) -> None:
    """Rewrites a PNG with a 64-colour palette: the full-colour antialiasing of thousands
    of tree edges makes a figure of trees 3-4x larger for no visible gain."""
    from PIL import Image

    with Image.open(png) as im:
        flat = im.convert("RGB").quantize(colors=64, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    flat.save(png, optimize=True)


def solved_fraction(
    runs: Sequence[Mapping[str, Any]],
    path: str | Path,
    *,
    maps: Sequence[str] | None = None,
    planners: Sequence[str] | None = None,
    colors: Mapping[str, str] | None = None,
    dpi: int = 150,
) -> Path:
    """Fraction of runs solved by time t, per planner, one panel per map (Planner
    Arena's plot) from run rows (``map``, ``planner``, ``solved``, ``time``)."""
    plt = _pyplot()
    maps = _labels(runs, "map", maps)
    planners = _labels(runs, "planner", planners)
    palette = _colors(planners, colors)
    times = [float(r["time"]) for r in runs if r.get("time") is not None and float(r["time"]) > 0]
    lo = min(times) / 1.5 if times else 1e-3
    hi = max(times) * 1.5 if times else 1.0
    rows, cols = _grid(len(maps))
    height = 3.4 * rows + 0.8
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, height), squeeze=False)
    for k, m in enumerate(maps):
        ax = axes[k // cols][k % cols]
        for p in planners:
            ts, n = solve_times(runs, m, p)
            if n == 0:
                continue
            xs = [lo, *ts, hi]
            ys = [0.0, *(i / n for i in range(1, len(ts) + 1)), len(ts) / n]
            ax.step(
                xs,
                ys,
                where="post",
                color=palette[p],
                lw=1.6,
                label=display_name(p),
            )
        ax.set_xscale("log")
        ax.set_xlim(lo, hi)
        ax.set_ylim(-0.02, 1.04)
        ax.set_title(m.capitalize(), fontsize=10)
        ax.set_xlabel("time (s, log scale)")
        if k % cols == 0:
            ax.set_ylabel("fraction of runs solved")
        ax.grid(alpha=0.3)
        ax.grid(alpha=0.12, which="minor", axis="x")
    for k in range(len(maps), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    handles: dict[str, Any] = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(lab, h)
    labels = list(handles)
    fig.suptitle(
        "Fraction of runs solved by time t (unsolved and crashed runs count as not solved)",
        fontsize=10,
        y=1 - 0.08 / height,
        va="top",
    )
    fig.legend(
        [handles[lab] for lab in labels],
        labels,
        loc="upper center",
        bbox_to_anchor=(0.5, 1 - 0.32 / height),
        ncol=min(len(labels), 6),
        frameon=False,
        fontsize=9,
    )
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.55 / height))
    return _save(fig, path, dpi)


BOX_METRICS: tuple[tuple[str, str], ...] = (
    ("time", "time to first solution (s)"),
    ("solution_length", "trajectory length"),
    ("invalid_connections", "invalid connections"),
)


def boxplots(
    runs: Sequence[Mapping[str, Any]],
    path: str | Path,
    *,
    maps: Sequence[str] | None = None,
    planners: Sequence[str] | None = None,
    colors: Mapping[str, str] | None = None,
    metrics: Sequence[tuple[str, str]] = BOX_METRICS,
    dpi: int = 150,
) -> Path:
    """Box plots over the solved runs: a row per metric, a column per map, a box per
    planner with values (median line, quartile box, whiskers at 1.5 IQR, outliers).
    A panel whose values span more than a factor 30 is drawn on a log scale."""
    plt = _pyplot()
    maps = _labels(runs, "map", maps)
    planners = _labels(runs, "planner", planners)
    palette = _colors(planners, colors)
    fig, axes = plt.subplots(
        len(metrics),
        len(maps),
        figsize=(max(3.6, 0.55 * len(planners) + 1.6) * len(maps), 2.9 * len(metrics) + 0.4),
        squeeze=False,
    )
    for i, (col, label) in enumerate(metrics):
        values = {
            (m, p): [
                float(r[col])
                for r in runs
                if r.get("map") == m and r.get("planner") == p and r.get("solved") and r.get(col) is not None
            ]
            for m in maps
            for p in planners
        }
        for j, m in enumerate(maps):
            ax = axes[i][j]
            have = [p for p in planners if values[(m, p)]]
            flat = [v for p in have for v in values[(m, p)]]
            log = bool(flat) and min(flat) > 0 and max(flat) / min(flat) > 30.0
            if have:
                box = ax.boxplot(
                    [values[(m, p)] for p in have],
                    patch_artist=True,
                    widths=0.6,
                    flierprops={"marker": ".", "markersize": 3, "alpha": 0.6},
                    medianprops={"color": "black", "lw": 1.2},
                )
                for patch, p in zip(box["boxes"], have, strict=True):
                    patch.set_facecolor(palette[p])
                    patch.set_alpha(0.75)
                ax.set_xticks(range(1, len(have) + 1))
                ax.set_xticklabels(
                    [display_name(p) for p in have], fontsize=7, rotation=30 if len(have) > 3 else 0, ha="right"
                )
            else:
                ax.text(0.5, 0.5, "no solved runs", ha="center", va="center", transform=ax.transAxes, fontsize=8)
                ax.set_xticks([])
            if log:
                ax.set_yscale("log")
            ax.grid(axis="y", alpha=0.3, which="both")
            if i == 0:
                ax.set_title(m.capitalize(), fontsize=10)
            ax.set_ylabel(label + (" (log)" if log else ""), fontsize=8)
    fig.suptitle(
        "Over the solved runs: box = quartiles, line = median, whiskers = 1.5 IQR, dots = outliers", fontsize=10
    )
    fig.tight_layout()
    return _save(fig, path, dpi)


# Fig. 3's rows: the Table attribute each plots and the word its titles use.
FIG3_ROWS: tuple[tuple[str, str], ...] = (("mean_norm", "Mean"), ("var_norm", "Variance"))


def panel_label(k: int) -> str:
    """The letter of the ``k``-th panel (from 0), as a paper labels sub-figures: ``a`` to
    ``z``, then ``aa``, ``ab``, ... ``zz``, ``aaa`` (spreadsheet columns), so any number
    of panels gets a distinct, short label."""
    if k < 0:
        raise ValueError(f"panel index must be >= 0, got {k}")
    label = ""
    k += 1
    while k:
        k, rest = divmod(k - 1, 26)
        label = chr(ord("a") + rest) + label
    return label


def _fig3_scale(
    table: Table, maps: Sequence[str], planners: Sequence[str], metrics: Sequence[tuple[str, str]], log: bool | None
) -> tuple[bool, float]:
    """Fig. 3's scale: whether it is logarithmic (``log=None`` decides from the spread of
    the ratios) and the floor that a zero or negative ratio is drawn at on a log scale."""
    ratios = [
        getattr(table.cell(m, p, c), attr) for m in maps for p in planners for c, _ in metrics for attr, _ in FIG3_ROWS
    ]
    positive = [v for v in ratios if math.isfinite(v) and v > 0]
    if log is None:
        log = bool(positive) and max(positive) / min(positive) > 10.0
    floor = min(positive) / 2 if positive else 1.0
    return log, floor


def _fig3_bars(
    ax: Any,
    table: Table,
    map_: str,
    attr: str,
    planners: Sequence[str],
    metrics: Sequence[tuple[str, str]],
    palette: Mapping[str, str],
    scale: tuple[bool, float],
) -> None:
    """One Fig. 3 panel's bars: a group per metric, a bar per planner; on a log scale a
    bar starts at 1 (the reference) so that it points down where the planner beats it."""
    log, floor = scale
    width = 0.8 / max(1, len(planners))
    x = np.arange(len(metrics))
    for k, p in enumerate(planners):
        vals = [getattr(table.cell(map_, p, c), attr) for c, _ in metrics]
        if log:
            tops = [max(v, floor) if math.isfinite(v) else 1.0 for v in vals]
            heights, bottom = [t - 1.0 for t in tops], 1.0
        else:
            heights, bottom = [v if math.isfinite(v) else 0.0 for v in vals], 0.0
        bars = ax.bar(
            x + (k - (len(planners) - 1) / 2) * width,
            heights,
            width,
            bottom=bottom,
            label=display_name(p),
            color=palette[p],
        )
        _mark_missing(ax, bars, vals, bottom)


def _mark_missing(ax: Any, bars: Any, vals: Sequence[float], bottom: float) -> None:
    """Write "n/a" on the bars whose ratio is undefined, which would otherwise look like
    a ratio of 0 (or 1 on a log scale)."""
    for bar, v in zip(bars, vals, strict=False):
        if not math.isfinite(v):
            ax.annotate(
                "n/a",
                (bar.get_x() + bar.get_width() / 2, bottom),
                ha="center",
                va="bottom",
                fontsize=6,
                rotation=90,
            )


def _fig3_axes(ax: Any, metrics: Sequence[tuple[str, str]], title: str, ylabel: str | None, log: bool) -> None:
    """A Fig. 3 panel's reference line at 1, scale, metric ticks, title, y label (the first
    column only: ``ylabel=None`` elsewhere) and grid."""
    x = np.arange(len(metrics))
    ax.axhline(1.0, color="0.3", lw=0.8, ls="--")
    if log:
        ax.set_yscale("log")
    ax.set_xticks(x)
    ax.set_xticklabels([label for _, label in metrics], fontsize=8)
    ax.set_title(title, fontsize=10)
    if ylabel is not None:
        ax.set_ylabel(ylabel)
    ax.set_axisbelow(True)
    ax.grid(axis="y", alpha=0.3, which="both" if log else "major")


def figure3(
    table: Table,
    path: str | Path,
    *,
    planners: Sequence[str] | None = None,
    metrics: Sequence[tuple[str, str]] = METRICS,
    colors: Mapping[str, str] | None = None,
    dpi: int = 150,
    log: bool | None = None,
) -> Path:
    """Fig. 3 of the paper from a statistics table; returns the PNG path.

    ``log=None`` picks a log scale when the ratios span more than 10x (an anytime planner's
    invalid connections can reach hundreds of times RRT's and flatten every other bar); on a
    log scale the bars start at 1, so a bar pointing down beats the reference.
    """
    plt = _pyplot()
    planners = list(planners or table.planners)
    palette = _colors(planners, colors)
    maps = list(table.maps)
    scale = _fig3_scale(table, maps, planners, metrics, log)
    log = scale[0]
    fig, axes = plt.subplots(2, len(maps), figsize=(4.2 * len(maps), 6.4), squeeze=False)
    for row, (attr, what) in enumerate(FIG3_ROWS):
        ylabel = f"{what} / {display_name(table.reference)}" + (" (log)" if log else "")
        for col, m in enumerate(maps):
            ax = axes[row][col]
            _fig3_bars(ax, table, m, attr, planners, metrics, palette, scale)
            title = f"({panel_label(row * len(maps) + col)}) {m.capitalize()}, {what}."
            _fig3_axes(ax, metrics, title, ylabel if col == 0 else None, log)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=len(planners), frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return _save(fig, path, dpi)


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
            ax.set_title(f"({panel_label(i * len(maps) + j)}) {m.capitalize()}, {display_name(p)}.{status}", fontsize=9)
    fig.tight_layout()
    return _save(fig, path, dpi, palette=True)

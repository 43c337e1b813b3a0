"""The figures the field reads: solved fraction against time (Planner Arena) and box
plots, with planner names and colours taken from the data for any planner label."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mtrrt.bench.figures import PALETTE, boxplots, display_name, planner_colors, solved_fraction
from mtrrt.bench.stats import solve_times

PNG = b"\x89PNG\r\n\x1a\n"
# SST and KPIECE1 are not planners of ours yet: any label must get a name and a colour.
PLANNERS = ("rrt", "b2u-rrt", "mt-rrt", "sst", "control_KPIECE1")


def _runs() -> list[dict]:
    rng = np.random.default_rng(4)
    out = []
    for m in ("room", "maze"):
        for k, p in enumerate(PLANNERS):
            for i in range(12):
                solved = not (p == "sst" and i % 3 == 0)  # sst leaves a third unsolved
                out.append(
                    {
                        "map": m,
                        "planner": p,
                        "run_index": i,
                        "solved": int(solved),
                        "status": 6 if solved else 4,
                        "time": float(10 ** (-2 + k * 0.5) * rng.uniform(0.5, 2.0)),
                        "solution_length": float(1000 + 50 * k + rng.normal(0, 20)) if solved else None,
                        "invalid_connections": int(1000 * (k + 1) + rng.integers(0, 300)),
                    }
                )
    out.append({"map": "room", "planner": "mt-rrt", "run_index": 12, "solved": 0, "status": 7, "time": None})
    return out


def _image(path: Path) -> np.ndarray:
    import matplotlib.image as mpimg

    assert path.read_bytes()[:8] == PNG
    return mpimg.imread(path)[..., :3]


def _has_colour(img: np.ndarray, hex_colour: str, at_least: int) -> bool:
    rgb = np.array([int(hex_colour[i : i + 2], 16) / 255 for i in (1, 3, 5)])
    return int((np.abs(img - rgb).max(axis=-1) < 0.03).sum()) >= at_least


def test_solve_times_counts_unsolved_and_crashed_runs() -> None:
    runs = _runs()
    times, n = solve_times(runs, "room", "mt-rrt")
    assert n == 13 and len(times) == 12 and times == sorted(times)  # the crashed run counts, unsolved
    times, n = solve_times(runs, "maze", "sst")
    assert (len(times), n) == (8, 12)
    assert solve_times(runs, "maze", "nobody") == ([], 0)


def test_planner_names_and_colours_come_from_the_labels() -> None:
    assert [display_name(p) for p in PLANNERS] == ["RRT", "B2U-RRT", "MT-RRT", "SST", "control_KPIECE1"]
    labels = [f"planner{i}" for i in range(25)]
    colours = planner_colors(labels)
    assert list(colours) == labels
    assert len(set(colours[p] for p in labels[:20])) == 20  # distinct up to 20 planners
    assert colours["planner20"] == PALETTE[0]  # then the palette repeats
    # a planner's colour depends on its place in the suite, the same in every figure
    assert planner_colors(["rrt", "kpiece1"])["kpiece1"] == planner_colors(["rrt", "kpiece1", "sst"])["kpiece1"]


def test_solved_fraction_png_draws_every_planner(tmp_path: Path) -> None:
    runs = _runs()
    colours = planner_colors(PLANNERS)
    img = _image(solved_fraction(runs, tmp_path / "solved.png", colors=colours))
    assert img.shape[1] > 1.8 * img.shape[0]  # two maps side by side
    for p in PLANNERS:
        assert _has_colour(img, colours[p], 200), p


def test_solved_fraction_from_labels_alone_and_many_maps(tmp_path: Path) -> None:
    runs = [dict(r, map=f"{r['map']}{j}") for j in range(4) for r in _runs()]  # 8 maps: wraps into rows
    img = _image(solved_fraction(runs, tmp_path / "s.png"))
    assert img.shape[0] > 500
    assert _has_colour(img, PALETTE[3], 200)  # sst, the 4th label in the data


def test_boxplots_png(tmp_path: Path) -> None:
    runs = _runs()
    colours = planner_colors(PLANNERS)
    img = _image(boxplots(runs, tmp_path / "box.png", colors=colours))
    assert img.shape[0] > 800  # three rows of metrics
    for p in PLANNERS:
        assert _has_colour(img, colours[p], 100) or _has_colour(img, _lighter(colours[p]), 100), p


def test_boxplots_without_solved_runs(tmp_path: Path) -> None:
    runs = [dict(r, solved=0) for r in _runs() if r["map"] == "room"]
    img = _image(boxplots(runs, tmp_path / "box.png"))
    assert img.std() > 0.01


def _lighter(hex_colour: str, alpha: float = 0.75) -> str:
    """The colour of a patch drawn with ``alpha`` over white."""
    rgb = [int(hex_colour[i : i + 2], 16) for i in (1, 3, 5)]
    return "#" + "".join(f"{round(alpha * c + (1 - alpha) * 255):02x}" for c in rgb)


def test_any_label_is_drawn(tmp_path: Path) -> None:
    labels = ["SST", "kpiece1", "control_SST", "my-planner+v2"]
    runs = [dict(r, planner=lab) for lab in labels for r in _runs() if r["planner"] == "rrt" and r["map"] == "room"]
    colours = planner_colors(labels)
    for draw in (solved_fraction, boxplots):
        img = _image(draw(runs, tmp_path / f"{draw.__name__}.png"))
        assert all(_has_colour(img, colours[p], 50) or _has_colour(img, _lighter(colours[p]), 50) for p in labels)

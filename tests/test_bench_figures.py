"""Figures are written as real PNGs; `mtrrt bench` writes database, tables, logs and figures."""

from __future__ import annotations

import sqlite3
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from mtrrt.bench import cli, figures
from mtrrt.bench.figures import figure2, figure3, panel_label
from mtrrt.bench.runner import Backend
from mtrrt.bench.stats import compute_table

import bench_fake

PNG = b"\x89PNG\r\n\x1a\n"


def _png(path: Path, min_size: tuple[int, int]) -> np.ndarray:
    import matplotlib.image as mpimg

    assert path.read_bytes()[:8] == PNG
    img = mpimg.imread(path)
    assert img.shape[0] >= min_size[0] and img.shape[1] >= min_size[1]
    assert img[..., :3].std() > 0.01  # something was drawn
    return img


def _runs(maps: Sequence[str], planners: Sequence[str], invalid_per_planner: int = 0) -> list[dict[str, Any]]:
    """Three solved runs per map and planner, each planner slower than the one before."""
    return [
        {
            "map": m,
            "planner": p,
            "solved": 1,
            "time": t * (1 + i),
            "solution_length": 10.0 + i,
            "invalid_connections": invalid_per_planner * i + t,
        }
        for m in maps
        for i, p in enumerate(planners)
        for t in (1.0, 2.0, 4.0)
    ]


def test_figure3_png(tmp_path: Path) -> None:
    runs = _runs(("room", "clutter", "maze"), ("rrt", "b2u-rrt", "mt-rrt"), invalid_per_planner=3)
    table = compute_table(runs, reference="rrt")
    img = _png(figure3(table, tmp_path / "f3.png"), (600, 1200))
    assert img.shape[1] > img.shape[0]  # 2 rows x 3 columns: wider than tall


def test_figure3_turns_to_a_log_scale_when_one_ratio_dwarfs_the_rest(tmp_path: Path) -> None:
    runs = [
        {
            "map": "maze",
            "planner": p,
            "solved": 1,
            "time": t,
            "solution_length": 10.0,
            "invalid_connections": t * (300.0 if p == "sst" else 1.0 + i),
        }
        for i, p in enumerate(("rrt", "mt-rrt", "sst"))
        for t in (1.0, 2.0, 4.0)
    ]
    table = compute_table(runs, reference="rrt")
    auto = _png(figure3(table, tmp_path / "auto.png"), (300, 300))
    log = _png(figure3(table, tmp_path / "log.png", log=True), (300, 300))
    linear = _png(figure3(table, tmp_path / "linear.png", log=False), (300, 300))
    assert np.array_equal(auto, log)
    assert not np.array_equal(auto, linear)
    narrow = compute_table([r for r in runs if r["planner"] != "sst"], reference="rrt")
    auto = _png(figure3(narrow, tmp_path / "auto-narrow.png"), (300, 300))
    linear = _png(figure3(narrow, tmp_path / "linear-narrow.png", log=False), (300, 300))
    assert np.array_equal(auto, linear)


def test_figure2_png(tmp_path: Path) -> None:
    problem = bench_fake.load_problem(bench_fake.make_suite(tmp_path).parent.parent / "maps" / "wall.png")
    ills = {}
    for p in ("rrt", "mt-rrt"):
        res = bench_fake.plan(problem, p, seed=1)
        assert res.solved
        ills[("wall", p)] = {
            "solved": True,
            "path": res.path,
            "controls": res.controls,
            "trees": [{"kind": t.kind, "nodes": t.nodes, "parents": t.parents} for t in res.trees],
        }
    img = _png(figure2({"wall": problem}, ills, tmp_path / "f2.png"), (300, 300))
    # the path is drawn red
    rgb = img[..., :3]
    red = (rgb[..., 0] > 0.8) & (rgb[..., 1] < 0.2) & (rgb[..., 2] < 0.2)
    assert red.sum() > 50
    # written with a palette, which keeps a figure of dense trees small
    with Image.open(tmp_path / "f2.png") as im:
        assert im.mode == "P" and len(im.getcolors(256) or []) <= 64


def test_panel_labels_run_past_z_like_spreadsheet_columns() -> None:
    got = [panel_label(k) for k in (0, 1, 25, 26, 27, 51, 52, 701, 702)]
    assert got == ["a", "b", "z", "aa", "ab", "az", "ba", "zz", "aaa"]
    assert len({panel_label(k) for k in range(2000)}) == 2000
    with pytest.raises(ValueError):
        panel_label(-1)


def _titles(monkeypatch: pytest.MonkeyPatch) -> list[list[str]]:
    """The panel titles of every figure saved from now on, in the grid's row-major order."""
    seen: list[list[str]] = []
    save = figures._save

    def capture(fig: Any, path: Path, dpi: int, palette: bool = False) -> Path:
        seen.append([ax.get_title() for ax in fig.axes])
        return save(fig, path, dpi, palette)

    monkeypatch.setattr(figures, "_save", capture)
    return seen


def test_figure2_labels_more_than_26_panels(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    problem = bench_fake.load_problem(bench_fake.make_suite(tmp_path).parent.parent / "maps" / "wall.png")
    maps = [f"wall{j}" for j in range(7)]
    planners = ["rrt", "b2u-rrt", "mt-rrt", "sst"]  # 4 x 7 = 28 panels, no illustrations
    titles = _titles(monkeypatch)
    _png(figure2({m: problem for m in maps}, {}, tmp_path / "f2.png", maps=maps, planners=planners, dpi=20), (50, 50))
    (panels,) = titles
    assert len(panels) == 28
    assert panels[25] == "(z) Wall4, SST."
    assert panels[26] == "(aa) Wall5, SST."
    assert panels[27] == "(ab) Wall6, SST."


def test_figure3_labels_more_than_26_panels(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    maps = [f"m{j}" for j in range(14)]  # 2 rows x 14 maps = 28 panels
    runs = _runs(maps, ("rrt", "mt-rrt"))
    titles = _titles(monkeypatch)
    _png(figure3(compute_table(runs, reference="rrt"), tmp_path / "f3.png", dpi=20), (50, 50))
    (panels,) = titles
    assert len(panels) == 28
    assert panels[13] == "(n) M13, Mean."
    assert panels[26] == "(aa) M12, Variance."
    assert panels[27] == "(ab) M13, Variance."


def test_bench_cli_writes_database_tables_logs_and_figures(tmp_path: Path, capsys) -> None:
    suite = bench_fake.make_suite(tmp_path, runs=3)
    out = tmp_path / "out"
    rc = cli.main(
        [
            str(suite),
            "--backend",
            "bench_fake",
            "--out",
            str(out),
            "--workers",
            "2",
            "--log",
            str(out / "tiny.log"),
            "--no-peers",
            "--quiet",
        ]
    )
    assert rc == 0
    assert (out / "tiny.db").is_file()
    with sqlite3.connect(out / "tiny.db") as conn:
        assert conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2 * 3 * 3
    md = (out / "table.md").read_text()
    assert "normalized to rrt" in md and "| open | mt-rrt |" in md
    assert (out / "table.csv").read_text().startswith("map,planner,metric,")
    assert (out / "tiny.open.log").read_text().startswith("mtrrt version")
    _png(out / "fig3.png", (300, 600))
    _png(out / "fig2.png", (300, 300))
    _png(out / "solved.png", (300, 600))  # solved fraction against time, a panel per map
    _png(out / "boxplots.png", (600, 600))  # time, length, invalid connections per map
    assert "Mean and variance normalized" in capsys.readouterr().out
    # resuming a finished bench runs nothing and says so
    rc = cli.main(
        [
            str(suite),
            "--backend",
            "bench_fake",
            "--out",
            str(out),
            "--resume",
            "--no-figures",
            "--no-peers",
            "--quiet",
        ]
    )
    assert rc == 0
    assert "0 runs now, 18 already done" in capsys.readouterr().err


def test_bench_cli_rejects_a_bad_suite(tmp_path: Path, capsys) -> None:
    assert cli.main([str(tmp_path / "missing.yaml")]) == 2
    assert "not found" in capsys.readouterr().err


def test_add_parser_registers_bench() -> None:
    import argparse

    parser = argparse.ArgumentParser(prog="mtrrt")
    sub = parser.add_subparsers(dest="command")
    cli.add_parser(sub)
    args = parser.parse_args(["bench", "paper", "--runs", "5", "--workers", "2", "--resume", "--db", "x.db"])
    assert (args.suite, args.runs, args.workers, args.resume, args.db) == ("paper", 5, 2, True, Path("x.db"))
    assert args.func is cli.run
    assert Backend().plan == "mtrrt:plan"


def test_bench_cli_refuses_a_directory_as_database(tmp_path: Path, capsys) -> None:
    suite = bench_fake.make_suite(tmp_path, runs=1)
    args = [str(suite), "--backend", "bench_fake", "--out", str(tmp_path / "o"), "--no-figures", "--quiet"]
    assert cli.main([*args, "--db", str(tmp_path)]) == 2
    assert f"{tmp_path} is a directory" in capsys.readouterr().err


def test_bench_cli_refuses_to_resume_another_seed(tmp_path: Path, capsys) -> None:
    suite = bench_fake.make_suite(tmp_path, runs=1)
    args = [str(suite), "--backend", "bench_fake", "--out", str(tmp_path / "o"), "--no-figures", "--quiet"]
    assert cli.main([*args, "--no-peers"]) == 0
    suite.write_text(suite.read_text().replace("seed: 3", "seed: 5"))
    capsys.readouterr()
    assert cli.main([*args, "--no-peers", "--resume"]) == 2
    assert "seed: the database has 3, the suite has 5" in capsys.readouterr().err
    with sqlite3.connect(tmp_path / "o" / "tiny.db") as conn:
        assert {row[0] for row in conn.execute("SELECT seed FROM experiments")} == {"3"}


def test_bench_cli_checks_its_output_directories_before_the_runs(tmp_path: Path, capsys) -> None:
    suite = bench_fake.make_suite(tmp_path, runs=1)
    (tmp_path / "file").write_text("")
    args = [str(suite), "--backend", "bench_fake", "--out", str(tmp_path / "o"), "--quiet", "--no-peers"]
    assert cli.main([*args, "--figures", str(tmp_path / "file" / "figs")]) == 2
    assert f"--figures {tmp_path / 'file' / 'figs'}: cannot be made a directory" in capsys.readouterr().err
    assert cli.main([*args, "--log", str(tmp_path / "none" / "b.log")]) == 2
    assert "--log" in capsys.readouterr().err
    assert not (tmp_path / "o" / "tiny.db").exists() or _run_count(tmp_path / "o" / "tiny.db") == 0


def _run_count(db: Path) -> int:
    with sqlite3.connect(db) as conn:
        return int(conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0])

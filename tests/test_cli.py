"""The CLI: `mtrrt plan ... --json` carries everything needed to re-check the path."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import mtrrt
from mtrrt.maps import load_map
from mtrrt.problem import Footprint, Goal, Robot

import conftest
from checker import check_path
from conftest import MAPS

CLI = [sys.executable, "-m", "mtrrt"]


def test_plan_json_rechecks_without_the_planner(tmp_path: Path) -> None:
    plot = tmp_path / "maze.png"
    out = subprocess.run(
        [*CLI, "plan", str(MAPS / "maze.png"), "--planner", "rrt", "--json", "--plot", str(plot)],
        capture_output=True,
        text=True,
        check=True,
    )
    doc = json.loads(out.stdout)
    for key in (
        "solved",
        "planner",
        "seed",
        "map",
        "robot",
        "start",
        "goal",
        "preset",
        "path",
        "controls",
        "stats",
    ):
        assert key in doc
    assert doc["solved"] and doc["planner"] == "rrt"
    for key in ("time_s", "trajectory_length", "invalid_connections", "iterations", "nodes", "collision_checks"):
        assert key in doc["stats"]
    assert {"source", "width", "height", "resolution", "origin", "rule"} <= set(doc["map"])
    fp = doc["robot"]["footprint"]
    assert fp == {"type": "disk", "radius": 4.0}
    robot = Robot(Footprint.disk(fp["radius"]), **{k: v for k, v in doc["robot"].items() if k != "footprint"})

    bad = check_path(
        load_map(doc["map"]["source"]),
        robot,
        np.array(doc["path"]),
        np.array(doc["controls"]),
        doc["start"],
        Goal(**doc["goal"]),
    )
    assert not bad, bad[:3]
    assert plot.stat().st_size > 10_000


def test_overrides_and_errors(tmp_path: Path) -> None:
    out = subprocess.run(
        [
            *CLI,
            "plan",
            str(MAPS / "room.png"),
            "--start",
            "30",
            "30",
            "0",
            "--goal",
            "60",
            "30",
            "--goal-radius",
            "5",
            "--radius",
            "3",
            "--v-max",
            "10",
            "--seed",
            "4",
            "--json",
            "--param",
            "connect_radius=15",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    doc = json.loads(out.stdout)
    assert doc["start"] == [30.0, 30.0, 0.0] and (doc["goal"]["x"], doc["goal"]["y"]) == (60.0, 30.0)
    assert doc["goal"]["radius"] == 5.0
    assert doc["robot"]["footprint"]["radius"] == 3.0 and doc["robot"]["v_max"] == 10.0
    assert doc["params"]["connect_radius"] == 15
    assert max(abs(row[3]) for row in doc["path"]) <= 10.0
    bad = subprocess.run([*CLI, "plan", str(tmp_path / "none.png")], capture_output=True, text=True)
    assert bad.returncode == 2 and "none.png" in bad.stderr and "Traceback" not in bad.stderr
    bad = subprocess.run([*CLI, "plan", str(MAPS / "room.png"), "--time-limit", "-3"], capture_output=True, text=True)
    assert bad.returncode == 2 and "time_limit" in bad.stderr and "-3" in bad.stderr


def test_improve_keeps_improving_and_the_path_checks_out() -> None:
    problem = MAPS / "dynamics" / "kinked.problem.yaml"
    out = subprocess.run(
        [*CLI, "plan", str(problem), "--planner", "rrt", "--improve", "1.5", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    doc = json.loads(out.stdout)
    assert doc["solved"] and doc["params"]["anytime"] == "on" and doc["params"]["time_limit"] == 1.5
    history = doc["cost_history"]
    assert len(history) > 1 and all(b[1] < a[1] for a, b in zip(history, history[1:], strict=False))
    assert doc["stats"]["duration_s"] == history[-1][1]
    p = mtrrt.load_problem(problem)
    bad = check_path(p.map, p.robot, np.array(doc["path"]), np.array(doc["controls"]), p.start, p.goal)
    assert not bad, bad[:3]
    text = subprocess.run(
        [*CLI, "plan", str(problem), "--planner", "sst", "--improve", "0.5"], capture_output=True, text=True
    )
    assert text.returncode == 0 and "improved" in text.stdout


def test_ctrl_c_stops_a_long_plan() -> None:
    # An unreachable goal radius would be rejected, so use a budget that would take minutes.
    # The CLI's main() runs after "ready", so the signal lands in it, not in the imports
    # (which on a loaded machine can take longer than any fixed wait).
    argv = ["plan", str(MAPS / "maze.png"), "--planner", "rrt", "--goal-radius", "0.01"]
    # Without the goal approach a 0.01 px goal takes minutes (with it, about a second).
    argv += ["--param", "approach_bias=0", "--param", "brake_to_goal=off"]
    argv += ["--max-iterations", "1000000000000", "--time-limit", "600"]
    run_main = (
        f"{conftest.DEFAULT_SIGINT}; import sys, mtrrt.cli; print('ready', flush=True); "
        f"sys.exit(mtrrt.cli.main({argv!r}))"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", run_main],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(1.0)  # into loading the map or planning; either must stop
    _, err = conftest.interrupt(proc, timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err


# The `mtrrt` command as its console script starts it: mtrrt/__main__.py, run with the
# handler a terminal gives (conftest.DEFAULT_SIGINT); `-c SCRIPT ARGS` makes ARGS sys.argv[1:].
AS_THE_COMMAND = "import runpy; runpy.run_module('mtrrt', run_name='__main__')"


def test_ctrl_c_during_the_imports_exits_130_quietly() -> None:
    # Ctrl-C while numpy is being imported (the ~0.2 s before main() used to be called).
    interrupt_numpy = (
        "import sys\n"
        "class Interrupt:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name == 'numpy':\n"
        "            raise KeyboardInterrupt\n"
        "sys.meta_path.insert(0, Interrupt())\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", interrupt_numpy + AS_THE_COMMAND, "params"], capture_output=True, text=True
    )
    assert out.returncode == 130, out.stderr
    assert out.stderr == "mtrrt: interrupted\n"


def test_ctrl_c_at_any_moment_of_start_up_prints_no_traceback() -> None:
    # From the moment the entry module is loaded (what the console script imports first).
    start = "import sys, mtrrt.entry; print('ready', flush=True); sys.exit(mtrrt.entry.main(['params']))"
    for delay in (0.0, 0.03, 0.08, 0.15):
        proc = subprocess.Popen(
            [sys.executable, "-c", f"{conftest.DEFAULT_SIGINT}; {start}"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(delay)
        _, err = conftest.interrupt(proc, timeout=60)
        # 130 from the handler; a signal that lands as the interpreter exits ends it by
        # SIGINT itself, which a shell reports as 130 too.
        assert proc.returncode in (0, 130, -signal.SIGINT), err
        assert "Traceback" not in err and len(err.splitlines()) <= 1, err


def test_a_closed_stdout_is_quiet_for_every_command() -> None:
    for argv in (["params"], ["--help"], ["params", "rrt"], ["--version"]):
        proc = subprocess.Popen([*CLI, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        assert proc.stdout is not None and proc.stderr is not None
        proc.stdout.close()  # before anything is read: every write fails
        err = proc.stderr.read().decode()
        assert proc.wait(timeout=60) == 0, err
        assert err == "", argv


def test_a_bug_is_one_line_with_status_3(monkeypatch, capsys) -> None:
    from mtrrt import cli

    def broken(args: object) -> int:
        raise TypeError("simulated bug")

    monkeypatch.setattr(cli, "_run_params", broken)
    monkeypatch.delenv("MTRRT_DEBUG", raising=False)
    assert cli.main(["params"]) == 3
    err = capsys.readouterr().err
    assert "internal error" in err and "TypeError: simulated bug" in err and "MTRRT_DEBUG=1" in err
    assert "Traceback" not in err and len(err.splitlines()) == 1
    monkeypatch.setenv("MTRRT_DEBUG", "1")
    assert cli.main(["params"]) == 3
    assert "Traceback" in capsys.readouterr().err


def test_the_bench_module_has_the_same_statuses(tmp_path: Path) -> None:
    suite = tmp_path / "s.yaml"
    suite.write_text(f"maps: [{MAPS / 'maze.png'}]\nplanners: [rrt]\nruns: 1\n")
    (tmp_path / "file").write_text("")
    out = subprocess.run(
        [sys.executable, "-m", "mtrrt.bench", str(suite), "--out", str(tmp_path / "file"), "--no-figures", "--quiet"],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr and str(tmp_path / "file") in out.stderr


def _refused(capsys, argv: list[str]) -> str:
    """The one line `mtrrt ARGV` answers with status 2 (the search must not start)."""
    from mtrrt import cli

    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    return err


def test_params_that_are_no_planner_parameters_or_come_twice_are_refused(monkeypatch, capsys) -> None:
    from mtrrt import cli

    monkeypatch.setattr(cli, "plan", lambda *a, **k: pytest.fail("planned"))
    assert "seed is not a planner parameter" in _refused(capsys, ["plan", "maze", "--param", "seed=5"])
    assert "give it with --seed" in _refused(capsys, ["plan", "maze", "--param", "seed=5"])
    err = _refused(capsys, ["plan", "maze", "--param", "time_limit=abc", "--time-limit", "5"])
    assert "time_limit is given twice" in err and "abc" in err
    err = _refused(capsys, ["plan", "maze", "--improve", "2", "--time-limit", "5"])
    assert "--improve 2.0 sets time_limit" in err and "5.0" in err
    assert "sets anytime" in _refused(capsys, ["plan", "maze", "--improve", "2", "--param", "anytime=off"])
    assert "connect_radius is given twice" in _refused(
        capsys, ["plan", "maze", "--param", "connect_radius=1", "--param", "connect_radius=2"]
    )


def test_output_paths_are_checked_before_the_search(monkeypatch, capsys, tmp_path: Path) -> None:
    from mtrrt import cli

    monkeypatch.setattr(cli, "plan", lambda *a, **k: pytest.fail("planned"))
    missing = tmp_path / "none"
    for flag, name in (("--trajectory", "t.csv"), ("--plot", "p.png"), ("--animate", "a.gif")):
        err = _refused(capsys, ["plan", "maze", flag, str(missing / name)])
        assert f"{flag} {missing / name}: the directory {missing} does not exist" in err
    assert "is a directory" in _refused(capsys, ["plan", "maze", "--plot", str(tmp_path)])
    assert "--plot must end in one of" in _refused(capsys, ["plan", "maze", "--plot", str(tmp_path / "p.nope")])
    assert "--trajectory must end in" in _refused(capsys, ["plan", "maze", "--trajectory", str(tmp_path / "t.txt")])


def test_negative_numbers_are_values_of_numeric_options() -> None:
    from mtrrt import cli

    args = cli.build_parser().parse_args(["plan", "maze", "--v-min", "-1e1", "--start", "-2.5E-1", "-1", "-.5"])
    assert args.v_min == -10.0 and args.start == [-0.25, -1.0, -0.5]
    bench = cli.build_parser().parse_args(["bench", "--time-limit", "-1e0"])
    assert bench.time_limit == -1.0


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["plan", "maze", "--preset", "bogus"], "invalid choice: 'bogus'"),
        (["plan", "maze", "--seed", "-1"], "seed must be a whole number"),
        (["plan", "maze", "--dt", "0"], "dt"),
        (["params", "nope"], "invalid choice: 'nope'"),
        (["plan-many", "maze", "--queries", "none.csv"], "none.csv"),
        (["plan-many", "maze", "--queries", "q.scen", "--workers", "0"], "q.scen"),
        (["bench", "none.yaml"], "none.yaml"),
        (["bench", "--runs", "0"], "runs must be >= 1, got 0"),
        ([], "the following arguments are required: command"),
    ],
)
def test_bad_input_to_every_command_is_status_2_in_one_line(tmp_path: Path, argv: list[str], needle: str) -> None:
    out = subprocess.run([*CLI, *argv], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 2, out.stderr
    assert needle in out.stderr and len(out.stderr.splitlines()) == 1, out.stderr

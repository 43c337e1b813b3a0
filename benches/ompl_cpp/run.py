"""Run the C++ OMPL driver on every problem of a suite and write a Markdown table.

    python benches/ompl_cpp/run.py benches/hard.yaml [--variant disk] [--runs 20]
        [--time-limit S] [--planners KPIECE1 RRT SST] [--objective length|duration]
        [--out FILE] [--work DIR]

For each problem of the suite: export it (export.py), run `driver` once per planner and
seed (seeds 1..runs, one process each, so every run is seeded by itself), keep the raw
lines in FILE.csv and write FILE (default out/ompl-cpp/<suite>[-<variant>].md): per
problem and planner the success rate, the median time to the first solution (solved runs;
and over all runs, counting a failure as the budget), the median path length (sum |v| dt),
and for SST the median final length and cost (under `--objective`: length, or duration in
seconds) at the budget. `--variant disk` runs NAME-disk.problem.yaml
in place of each NAME.problem.yaml (the dynamics suite's OMPL variants). The car suite
(benches/car.yaml, `model: bicycle`) runs as it is: the driver checks the car's own footprint.
The budget is the suite's `peers.params.time_limit`, else its `params.time_limit` (car: 5 s).
"""

from __future__ import annotations

import argparse
import csv
import datetime
import platform
import shlex
import statistics
import subprocess
import sys
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))

from export import export  # noqa: E402  (a sibling script, not a package)

PLANNERS = ("KPIECE1", "RRT", "SST")
# The car's geometric reference (RRT* on Reeds–Shepp curves): on request, not by default.
CHOICES = (*PLANNERS, "RS-RRTstar")
FIELDS = (
    "problem",
    "planner",
    "seed",
    "solved",
    "approximate",
    "time_s",
    "wall_s",
    "clock",
    "length",
    "cost",
    "final_length",
    "final_cost",
    "checked",
    "states",
)


def suite_problems(suite: Path, variant: str | None) -> tuple[str, list[Path], float | None]:
    """The suite's name, its problem (or map) paths, resolved like mtrrt's suites, and its time limit."""
    doc = yaml.safe_load(suite.read_text(encoding="utf-8"))
    paths = []
    for entry in doc["maps"]:
        key = entry["path"] if isinstance(entry, dict) else entry
        p = Path(key)
        if not p.is_absolute():
            p = next((r / p for r in (suite.parent, suite.parent.parent) if (r / p).exists()), suite.parent / p)
        if variant:
            p = p.with_name(p.name.replace(".problem.yaml", f"-{variant}.problem.yaml"))
        paths.append(p.resolve())
    limit = (doc.get("peers") or {}).get("params", {}).get("time_limit") or (doc.get("params") or {}).get("time_limit")
    return str(doc.get("name", suite.stem)), paths, limit


def parse_line(line: str) -> dict[str, str]:
    return dict(item.split("=", 1) for item in line.split())


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def _fmt(x: float | None, digits: int = 3) -> str:
    return "–" if x is None else f"{x:.{digits}g}" if abs(x) >= 1 else f"{x:.{digits}f}"


def table(rows: list[dict[str, str]], budget: float) -> list[str]:
    out = [
        "| problem | planner | solved | median time (solved) s | median time (all) s | median length | "
        "final length (SST, RS-RRTstar) | final cost (SST) | KPIECE1 cell |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    problems = list(dict.fromkeys(r["problem"] for r in rows))
    for prob in problems:
        for planner in CHOICES:
            runs = [r for r in rows if r["problem"] == prob and r["planner"] == planner]
            if not runs:
                continue
            solved = [r for r in runs if r["solved"] == "1"]
            t_solved = _median([float(r["time_s"]) for r in solved])
            t_all = _median([float(r["time_s"]) if r["solved"] == "1" else budget for r in runs])
            length = _median([float(r["length"]) for r in solved])
            final = _median([float(r["final_length"]) for r in solved]) if planner in ("SST", "RS-RRTstar") else None
            cost = _median([float(r["final_cost"]) for r in solved]) if planner == "SST" else None
            cell = runs[0].get("cell", "nan")
            out.append(
                f"| {prob} | {planner} | {len(solved)}/{len(runs)} | {_fmt(t_solved)} | {_fmt(t_all)} | "
                f"{_fmt(length, 4)} | {_fmt(final, 4) if final is not None else ''} | "
                f"{_fmt(cost, 4) if cost is not None else ''} | "
                f"{cell if planner == 'KPIECE1' else ''} |"
            )
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("suite", type=Path)
    parser.add_argument("--variant", help="run NAME-VARIANT.problem.yaml instead (e.g. disk)")
    parser.add_argument("--runs", type=int, default=20, help="seeds 1..RUNS per planner (default 20)")
    parser.add_argument("--time-limit", type=float, help="seconds per run (default: the suite's peers time_limit)")
    parser.add_argument("--planners", nargs="+", default=list(PLANNERS), choices=CHOICES)
    parser.add_argument("--driver", type=Path, default=HERE / "driver")
    parser.add_argument("--work", type=Path, default=Path("/tmp/mtrrt-ompl-cpp"), help="where exports go")
    parser.add_argument("--out", type=Path, help="the Markdown file (default out/ompl-cpp/<suite>.md)")
    parser.add_argument(
        "--objective", choices=("length", "duration"), default="length", help="SST's cost (default length)"
    )
    parser.add_argument("--driver-args", default="", help="extra driver options, e.g. '--cell 20'")
    parser.add_argument("--table-only", action="store_true", help="rewrite the table from the CSV of an earlier run")
    args = parser.parse_args(argv)

    if not args.driver.exists() and not args.table_only:
        raise SystemExit(f"{args.driver} not built: run `make -C {HERE}`")
    name, problems, suite_limit = suite_problems(args.suite, args.variant)
    budget = args.time_limit or float(suite_limit or 10.0)
    label = f"{name}-{args.variant}" if args.variant else name
    out = args.out or ROOT / "out" / "ompl-cpp" / f"{label}.md"
    extra = shlex.split(args.driver_args)
    rows: list[dict[str, str]] = []
    if args.table_only:
        with out.with_suffix(".csv").open(encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
        problems = []
    for path in problems:
        header = export(path, args.work / label / path.name.removesuffix(".problem.yaml"))
        for planner in args.planners:
            for seed in range(1, args.runs + 1):
                cmd = [str(args.driver), str(header), "--planner", planner, "--seed", str(seed)]
                cmd += ["--time-limit", str(budget), "--objective", args.objective, *extra]
                line = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip()
                row = parse_line(line)
                if row["solved"] == "1" and row["checked"] != "1":
                    raise SystemExit(f"{' '.join(cmd)}: the returned path failed the re-propagation check")
                rows.append(row)
                print(f"{row['problem']} {planner} seed {seed}: solved={row['solved']} {row['time_s']} s", flush=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    if not args.table_only:
        with out.with_suffix(".csv").open("w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, fieldnames=[*FIELDS, "cell", "selection", "pruning"], extrasaction="ignore")
            writer.writeheader()
            writer.writerows(rows)
    given = [a for a in (argv if argv is not None else sys.argv[1:]) if a != "--table-only"]
    cmdline = " ".join(["python", "benches/ompl_cpp/run.py", *given])
    lines = [
        f"# OMPL control planners in C++ on the `{label}` suite",
        "",
        f"`{cmdline}` on {datetime.date.today().isoformat()} ({platform.machine()}, OMPL "
        f"{_ompl_version()}, `benches/ompl_cpp/driver.cpp`), {args.runs} seeds per planner, a budget of "
        f"{budget:g} s of CPU time per run. Time = the solving thread's CPU time to the first exact solution "
        "(the machine is shared, so wall time would measure the neighbours; the CSV has both); a failed "
        "run counts as the "
        "budget in the 'all' median. Length = sum of |v| dt along the returned path (re-propagated). "
        f"SST keeps optimising its {args.objective} until the budget: its final length and cost are its best "
        "path's by then. RS-RRTstar "
        "(geometric RRT* on Reeds–Shepp curves, the car's reference: no speed or steering-rate limits) "
        "reports its first and its best length at the budget. "
        "KPIECE1 projects on (x, y) with square cells of the size shown (map units). Raw runs: "
        f"`{out.with_suffix('.csv').name}`.",
        "",
        *table(rows, budget),
        "",
    ]
    out.write_text("\n".join(lines), encoding="utf-8")
    print(out)
    return 0


def _ompl_version() -> str:
    try:
        return subprocess.run(["pkg-config", "--modversion", "ompl"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "?"


if __name__ == "__main__":
    sys.exit(main())

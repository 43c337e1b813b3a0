"""The README's results table and everything in docs/results/: every shipped suite run by
`mtrrt bench` at its own runs and budgets (without the OMPL peers, whose fair comparison is
in C++: benches/ompl_cpp/), its database, tables and figures in docs/results/SUITE/, and one
summary of them (median time to first solution and solved runs per planner and problem) in
docs/results/summary.md and in README.md between the `results` markers.

    python benches/scripts/results.py                 # all three suites, ~30 min on 2 cores
    python benches/scripts/results.py --summary-only  # re-make the summary from the databases
"""

from __future__ import annotations

import argparse
import csv
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
OUT = ROOT / "docs" / "results"
SUITES = ("paper", "hard", "dynamics")
BEGIN, END = "<!-- results: benches/scripts/results.py -->", "<!-- /results -->"


def run_suite(name: str, workers: int) -> None:
    out = OUT / name
    shutil.rmtree(out, ignore_errors=True)
    cmd = [sys.executable, "-m", "mtrrt", "bench", name, "--no-peers", "--quiet", "--workers", str(workers)]
    subprocess.run([*cmd, "--out", str(out)], check=True, cwd=ROOT)


def medians(name: str) -> tuple[list[str], list[str], dict[tuple[str, str], tuple[float, int, int]]]:
    """(maps, planners, (map, planner) -> (median time in ms, solved, runs)) from a suite's table.csv."""
    maps: list[str] = []
    planners: list[str] = []
    cells: dict[tuple[str, str], tuple[float, int, int]] = {}
    with (OUT / name / "table.csv").open(encoding="utf-8") as f:
        for row in csv.DictReader(f):
            if row["metric"] != "time":
                continue
            m, p = row["map"], row["planner"]
            maps += [m] if m not in maps else []
            planners += [p] if p not in planners else []
            median = float(row["median"]) * 1e3 if row["median"] not in ("", "nan") else float("nan")
            cells[(m, p)] = (median, int(row["solved"]), int(row["runs"]))
    return maps, planners, cells


def _cell(value: tuple[float, int, int] | None) -> str:
    if value is None:
        return "—"
    median, solved, runs = value
    text = "—" if median != median else (f"{median:.1f}" if median < 100 else f"{median:.0f}")
    return text if solved == runs else f"{text} ({solved}/{runs})"


def summary() -> str:
    """One Markdown table over the suites: a row per problem, a column per planner label."""
    tables = {name: medians(name) for name in SUITES if (OUT / name / "table.csv").exists()}
    labels: list[str] = []
    for _, planners, _ in tables.values():
        labels += [p for p in planners if p not in labels]
    lines = [
        "| suite | problem | " + " | ".join(labels) + " |",
        "|:--|:--|" + "--:|" * len(labels),
    ]
    for name, (maps, _, cells) in tables.items():
        for m in maps:
            lines.append(f"| {name} | {m} | " + " | ".join(_cell(cells.get((m, p))) for p in labels) + " |")
    return "\n".join(lines) + "\n"


def write_summary() -> None:
    table = summary()
    (OUT / "summary.md").write_text(
        "Median time to first solution (ms) over each suite's runs; (solved/runs) where some"
        " runs did not solve within the budget. Made by `python benches/scripts/results.py`.\n\n" + table,
        encoding="utf-8",
    )
    readme = ROOT / "README.md"
    text = readme.read_text(encoding="utf-8")
    head, _, rest = text.partition(BEGIN)
    _, _, tail = rest.partition(END)
    if not rest:
        raise SystemExit(f"README.md has no {BEGIN!r} marker")
    readme.write_text(f"{head}{BEGIN}\n{table}{END}{tail}", encoding="utf-8")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--suites", nargs="+", default=list(SUITES), choices=SUITES)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--summary-only", action="store_true")
    args = ap.parse_args()
    if not args.summary_only:
        for name in args.suites:
            run_suite(name, args.workers)
    write_summary()


if __name__ == "__main__":
    main()

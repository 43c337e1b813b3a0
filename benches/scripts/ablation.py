"""Ablation of the departures from the paper: each one turned off alone (set to its value in
the `paper` preset), against the defaults, on every shipped suite.

    python benches/scripts/ablation.py run --out ablation.jsonl --seeds 40 --paper-seeds 100
    python benches/scripts/ablation.py table ablation.jsonl

`run` plans every seed with the defaults and with each variant back to back (in an order
shuffled anew for each seed), so a slow phase of a shared machine hits them alike. Each
suite keeps its own budgets. Rows go to a JSON-lines file as they finish; a second `run`
with the same file skips the rows it holds. `table` prints, per planner, variant and suite,
the geometric mean over runs of CPU time / the default's on the same seed (an unsolved run
counts what it spent of its budget) and the solved share, as the markdown of docs/PLANNERS.md.
"""

from __future__ import annotations

import argparse
import json
import math
import random
import sys
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

import mtrrt
from mtrrt.bench.suite import load_suite
from mtrrt.planning import native_world

SUITES = ("paper", "hard", "dynamics")
Params = dict[str, Any]


def variants(planner: str) -> dict[str, Params]:
    """Every departure of `planner` from its paper, alone: each parameter whose `paper`
    preset value differs from its default, set to the paper's value."""
    default = mtrrt.default_parameters(planner)
    paper = mtrrt.default_parameters(planner, preset="paper")
    return {name: {name: paper[name]} for name in default if paper[name] != default[name]}


def _done(out: Path) -> set[tuple[str, ...]]:
    if not out.exists():
        return set()
    keys = set()
    for line in out.read_text().splitlines():
        row = json.loads(line)
        keys.add((row["planner"], row["variant"], row["suite"], row["problem"], str(row["seed"])))
    return keys


def _run_one(problem: mtrrt.Problem, planner: str, seed: int, budget: Params, params: Params) -> dict[str, Any]:
    # CPU time of the planning thread: on a shared machine a run's wall time also counts
    # the time it waited for a core.
    before = time.thread_time()
    r = mtrrt.plan(problem, planner, seed=seed, keep_trees=False, **budget, **params)
    cpu = time.thread_time() - before
    s = r.stats
    return {
        "solved": r.solved,
        "time_s": r.time_s,
        "cpu_s": cpu,
        "extend_calls": s.extend_calls,
        "collision_checks": s.collision_checks,
        "nodes": s.nodes,
    }


def run(args: argparse.Namespace) -> None:
    out = Path(args.out)
    done = _done(out)
    variants_of = {planner: variants(planner) for planner in args.planners}
    with out.open("a") as sink:
        for suite_name in args.suites:
            suite = load_suite(suite_name)
            seeds = args.paper_seeds if suite_name == "paper" else args.seeds
            for planner in args.planners:
                spec_params = next(p.params for p in suite.ours if p.label == planner)
                budget = {k: v for k, v in spec_params.items() if k in ("time_limit", "max_iterations")}
                configs = {"default": {}, **variants_of[planner]}
                if args.only:
                    configs = {k: v for k, v in configs.items() if k == "default" or k in args.only}
                names = list(configs)
                for spec in suite.maps:
                    problem = mtrrt.load_problem(spec.path)
                    native_world(problem.map)  # built once, before any run is timed
                    for seed in range(seeds):
                        # A fresh order each seed: a run's predecessor (its caches, the
                        # allocator's state) is no one variant's alone.
                        order = random.Random(seed).sample(names, len(names))
                        for name in order:
                            key = (planner, name, suite_name, spec.name, str(seed))
                            if key in done:
                                continue
                            row = _run_one(problem, planner, seed, budget, configs[name])
                            row.update(zip(("planner", "variant", "suite", "problem", "seed"), key, strict=True))
                            row["seed"] = seed
                            sink.write(json.dumps(row) + "\n")
                            sink.flush()
                    print(f"{suite_name} {planner} {spec.name} done", file=sys.stderr, flush=True)


NAMES = {"mt-rrt": "MT-RRT", "rrt": "RRT", "b2u-rrt": "B2U-RRT"}


def table(args: argparse.Namespace) -> None:
    """The Markdown of docs/PLANNERS.md: a table per planner, a row per variant (the
    defaults first), a cell per suite."""
    rows = [json.loads(line) for line in Path(args.file).read_text().splitlines()]
    rows = [r for r in rows if r["seed"] >= args.skip_seeds]
    base = {(r["planner"], r["suite"], r["problem"], r["seed"]): r for r in rows if r["variant"] == "default"}
    logs: dict[tuple[str, str, str], list[float]] = defaultdict(list)
    solved: dict[tuple[str, str, str], list[bool]] = defaultdict(list)
    for r in rows:
        b = base.get((r["planner"], r["suite"], r["problem"], r["seed"]))
        if b is None:
            continue
        key = (r["planner"], r["variant"], r["suite"])
        logs[key].append(math.log(max(r["cpu_s"], 1e-6) / max(b["cpu_s"], 1e-6)))
        solved[key].append(bool(r["solved"]))
    suites = [s for s in SUITES if any(k[2] == s for k in logs)]
    for planner in dict.fromkeys(k[0] for k in logs):
        print(f"\n{NAMES.get(planner, planner)}:\n")
        print("| off | " + " | ".join(suites) + " |")
        print("|:--|" + "--:|" * len(suites))
        variants = sorted(dict.fromkeys(k[1] for k in logs if k[0] == planner), key=lambda v: v != "default")
        for variant in variants:
            cells = [_cell(logs.get((planner, variant, s)), solved.get((planner, variant, s))) for s in suites]
            label = "*(the defaults)*" if variant == "default" else variant
            print(f"| {label} | " + " | ".join(cells) + " |")


def _cell(logs: list[float] | None, solved: list[bool] | None) -> str:
    if not logs or not solved:
        return "—"
    return f"{math.exp(sum(logs) / len(logs)):.2f} ({sum(solved) / len(solved):.0%})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("--out", required=True)
    r.add_argument("--suites", nargs="+", default=list(SUITES))
    r.add_argument("--planners", nargs="+", default=["mt-rrt", "rrt", "b2u-rrt"])
    r.add_argument("--only", nargs="+", help="variants to run (with the defaults)")
    r.add_argument("--seeds", type=int, default=40)
    r.add_argument("--paper-seeds", type=int, default=100)
    t = sub.add_parser("table")
    t.add_argument("file")
    t.add_argument("--skip-seeds", type=int, default=0, help="leave out seeds below this")
    args = ap.parse_args()
    run(args) if args.command == "run" else table(args)


if __name__ == "__main__":
    main()

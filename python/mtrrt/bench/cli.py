"""``mtrrt bench``: run a benchmark suite (by default the paper's experiment)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .executors import Executor
    from .runner import Backend, BenchOutcome
    from .stats import Table
    from .suite import Suite

__all__ = ["add_parser", "main", "run"]

DESCRIPTION = """\
Run a benchmark suite: maps x planners x runs, in parallel, into an SQLite database in
OMPL's benchmark schema (Planner Arena reads it), then write the statistics table
(Markdown and CSV) and the paper's figures. With no SUITE it runs the paper's
experiment (benches/paper.yaml). A SUITE is a YAML file or the name of one under
benches/. Every run is committed as it finishes; --resume completes an interrupted
bench without repeating or doubling a run, whichever executor ran the rest.

Executors: `local` (default) runs --workers processes here; `dask` runs on Dask
distributed (pip install "mtrrt[dask]"): a LocalCluster of --workers single-threaded
processes, or with --scheduler tcp://HOST:8786 an existing cluster. Only this process
writes the database and logs. A run whose worker process dies is retried (Dask's
allowed-failures, 3 by default) and recorded as crashed once its workers died more
often than that."""


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``bench`` subcommand to an ``argparse`` subparsers object."""
    p = subparsers.add_parser(
        "bench",
        help="run a benchmark suite (default: the paper's experiment)",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _arguments(p)
    p.set_defaults(func=run)
    return p


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "suite",
        nargs="?",
        default=None,
        metavar="SUITE",
        help="suite file or name under benches/ (default: paper)",
    )
    p.add_argument("--runs", type=int, metavar="N", help="runs per map and planner (default: the suite's)")
    p.add_argument(
        "--executor",
        choices=("local", "dask"),
        default=None,
        help="where the runs execute: local processes (default) or Dask distributed",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="with --executor dask: join the cluster of this scheduler (e.g. tcp://10.0.0.5:8786) "
        "instead of starting a LocalCluster",
    )
    p.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="worker processes, local or in the Dask LocalCluster (default: all cores)",
    )
    p.add_argument("--db", type=Path, metavar="FILE", help="SQLite database (default: OUT/SUITE.db)")
    p.add_argument(
        "--log",
        type=Path,
        metavar="FILE",
        help="also write OMPL benchmark log(s); several maps give FILE-stem.MAP.log",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="keep the runs already in the database and run only the missing ones",
    )
    p.add_argument(
        "--figures",
        type=Path,
        metavar="DIR",
        help="where to write solved.png, boxplots.png, fig2.png and fig3.png (default: OUT)",
    )
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.add_argument(
        "--out",
        type=Path,
        metavar="DIR",
        help="output directory for database, tables and figures (default: out/bench/SUITE)",
    )
    p.add_argument("--time-limit", type=float, metavar="S", help="override every planner's time limit (s)")
    p.add_argument("--max-iterations", type=int, metavar="N", help="override our planners' iteration budget")
    p.add_argument("--no-peers", action="store_true", help="skip the OMPL peers even when ompl is installed")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.add_argument("--backend", default=None, help=argparse.SUPPRESS)  # module standing in for mtrrt (tests)


def run(args: argparse.Namespace) -> int:
    from .executors import ExecutorError, make_executor
    from .runner import Backend, validate_suite
    from .suite import SuiteError, load_suite

    err = sys.stderr
    try:
        suite = load_suite(args.suite)
        if args.runs is not None:
            suite = suite.with_runs(args.runs)
        if args.time_limit is not None:
            suite = suite.with_params(time_limit=args.time_limit)
        if args.max_iterations is not None:
            from dataclasses import replace

            suite = replace(
                suite,
                planners=tuple(
                    p if p.peer else replace(p, params={**p.params, "max_iterations": args.max_iterations})
                    for p in suite.planners
                ),
            )
        if args.no_peers:
            suite = suite.without_peers()
        backend = Backend.from_module(args.backend) if args.backend else Backend()
        # The whole suite is checked before the first run: a bad entry is bad input (exit 2).
        validate_suite(suite, backend)
    except SuiteError as exc:
        print(f"mtrrt bench: {exc}", file=err)
        return 2
    from .database import check_database

    try:  # before any executor starts
        _check_outputs(args, suite)
        check_database(_db_path(args, suite), suite, resume=args.resume)
    except ValueError as exc:  # BenchDatabaseError, or an output directory that cannot be written
        print(f"mtrrt bench: {exc}", file=err)
        return 2
    if args.workers is not None and args.workers < 1:
        print(f"mtrrt bench: --workers must be >= 1, got {args.workers}", file=err)
        return 2
    kind = args.executor or ("dask" if args.scheduler else "local")
    try:
        executor = make_executor(kind, args.workers, args.scheduler)
    except ExecutorError as exc:
        print(f"mtrrt bench: {exc}", file=err)
        return 2
    with executor:
        return _bench(args, suite, executor, backend)


def _bench(args: argparse.Namespace, suite: Suite, executor: Executor, backend: Backend) -> int:
    """Run ``suite`` on ``executor``, then write the tables, logs and figures; the exit code."""
    err = sys.stderr
    for warning in getattr(executor, "warnings", ()):
        print(f"mtrrt bench: warning: {warning}", file=err)

    out = _out(args, suite)
    db_path = _db_path(args, suite)
    outcome = _run_jobs(args, suite, executor, backend, db_path)
    if isinstance(outcome, int):
        return outcome
    suite = _report_outcome(suite, outcome)
    runs, table, written = _write_tables(args, suite, outcome, db_path, out)
    if not args.no_figures:
        failed = _draw_figures(args.figures or out, suite, runs, table, executor, backend, written)
        if failed is not None:
            return failed
    for w in written:
        print(f"wrote {w}", file=err)
    return 1 if outcome.errors else 0


def _check_outputs(args: argparse.Namespace, suite: Suite) -> None:
    """Where the tables, figures and logs go can be written: checked before the runs."""
    from mtrrt.outputs import directory, writable

    out = directory(_out(args, suite), "--out")
    if not args.no_figures:
        directory(Path(args.figures or out), "--figures")
    if args.log is not None:
        writable(Path(args.log), "--log")


def _out(args: argparse.Namespace, suite: Suite) -> Path:
    return Path(args.out or Path("out") / "bench" / suite.name)


def _db_path(args: argparse.Namespace, suite: Suite) -> Path:
    return Path(args.db or _out(args, suite) / f"{suite.name}.db")


def _run_jobs(
    args: argparse.Namespace, suite: Suite, executor: Executor, backend: Backend, db_path: Path
) -> BenchOutcome | int:
    """Announce and run the suite's jobs: the outcome, or the exit code when the bench
    stopped early (every finished run is already committed, so --resume picks it up)."""
    from .database import BenchDatabaseError
    from .executors import ExecutorError
    from .runner import run_suite

    err = sys.stderr
    peers_note = f" + {len(suite.peers)} OMPL peers x {max(p.runs for p in suite.peers)} runs" if suite.peers else ""
    print(
        f"bench {suite.name}: {len(suite.maps)} maps x {len(suite.ours)} planners x "
        f"{suite.runs} runs{peers_note} -> {db_path} ({executor.describe()})",
        file=err,
    )
    try:
        return run_suite(
            suite, db_path, executor=executor, resume=args.resume, backend=backend, progress=not args.quiet
        )
    except KeyboardInterrupt:
        print(
            f"\nmtrrt bench: interrupted; every finished run is in {db_path}. Run again with --resume to complete it.",
            file=err,
        )
        return 130
    except ExecutorError as exc:
        print(
            f"mtrrt bench: {exc}; every finished run is in {db_path}. Run again with --resume to complete it.",
            file=err,
        )
        return 1
    except BenchDatabaseError as exc:
        print(f"mtrrt bench: {exc}", file=err)
        return 2


def _report_outcome(suite: Suite, outcome: BenchOutcome) -> Suite:
    """Print what the runs came to (and the first errors); the suite the tables and
    figures cover, without the peers when they could not run."""
    err = sys.stderr
    if outcome.peers_skipped:
        print(outcome.peers_skipped, file=err)
        suite = suite.without_peers()
    print(
        f"bench {suite.name}: {outcome.done} runs now, {outcome.skipped} already done, "
        f"{len(outcome.errors)} errors, {outcome.elapsed:.1f} s",
        file=err,
    )
    for e in outcome.errors[:10]:
        print(f"  error: {e}", file=err)
    return suite


def _write_tables(
    args: argparse.Namespace, suite: Suite, outcome: BenchOutcome, db_path: Path, out: Path
) -> tuple[list[dict[str, Any]], Table, list[Path]]:
    """Write table.md, table.csv (ours, normalized to the reference; the peers in a table
    of their own) and the OMPL logs, and print the Markdown: the suite's runs, the table
    of ours and the files written so far."""
    from .database import BenchDatabase, read_runs
    from .ompl_log import write_logs
    from .stats import compute_table, peers_markdown, to_csv, to_markdown

    ours, peers, maps = _labels(suite)
    with BenchDatabase(db_path) as db:
        runs = read_runs(db.conn, outcome.ids)
        table = compute_table(runs, reference=suite.reference, maps=maps, planners=ours)
        out.mkdir(parents=True, exist_ok=True)
        md = to_markdown(table)
        if peers:
            md += "\n" + peers_markdown(
                compute_table(runs, reference=suite.reference, maps=maps, planners=ours + peers), ours, peers
            )
        elif outcome.peers_skipped:
            md += f"\n{outcome.peers_skipped}.\n"
        (out / "table.md").write_text(md, encoding="utf-8")
        to_csv(table, out / "table.csv")
        written = [db_path, out / "table.md", out / "table.csv"]
        if args.log is not None:
            written += write_logs(
                db.conn,
                {m: outcome.ids.experiments[m] for m in maps},
                args.log,
                [outcome.ids.planners[p] for p in ours + peers],
            )
    print(md)
    return runs, table, written


def _draw_figures(
    figures_dir: Path,
    suite: Suite,
    runs: list[dict[str, Any]],
    table: Table,
    executor: Executor,
    backend: Backend,
    written: list[Path],
) -> int | None:
    """Draw the figures into ``figures_dir``, adding each to ``written``; None, or the exit
    code when Fig. 2 (which re-runs one job per map and planner) could not be drawn."""
    from .executors import ExecutorError
    from .figures import boxplots, figure2, figure3, planner_colors, solved_fraction
    from .runner import illustrate, load_problems

    ours, peers, maps = _labels(suite)
    colors = planner_colors(ours + peers)
    everyone = ours + peers
    written.append(solved_fraction(runs, figures_dir / "solved.png", maps=maps, planners=everyone, colors=colors))
    written.append(boxplots(runs, figures_dir / "boxplots.png", maps=maps, planners=everyone, colors=colors))
    written.append(figure3(table, figures_dir / "fig3.png", planners=ours, colors=colors))
    try:
        problems = load_problems(suite, backend)
        ills = illustrate(suite.without_peers(), backend=backend, executor=executor)
        written.append(figure2(problems, ills, figures_dir / "fig2.png", maps=maps, planners=ours))
    except KeyboardInterrupt:
        print("mtrrt bench: Fig. 2 interrupted", file=sys.stderr)
        return 130
    except ExecutorError as exc:
        print(f"mtrrt bench: Fig. 2 not drawn: {exc}", file=sys.stderr)
        return 1
    return None


def _labels(suite: Suite) -> tuple[list[str], list[str], list[str]]:
    """The suite's planner labels (ours, then the peers) and map names, in its order."""
    return [p.label for p in suite.ours], [p.label for p in suite.peers], [m.name for m in suite.maps]


def main(argv: list[str] | None = None) -> int:
    """``python -m mtrrt.bench``: the bench subcommand on its own."""
    from mtrrt.cli import Parser

    p = Parser(prog="mtrrt bench", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    _arguments(p)
    from mtrrt.entry import guarded

    return guarded(lambda: run(p.parse_args(argv)), "mtrrt bench")

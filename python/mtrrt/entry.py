"""The `mtrrt` command's entry and its exit statuses (docs/RELIABILITY.md).

Whatever a command meets, and wherever (its imports included), it ends with one of the
statuses below and at most one line on stderr: never a traceback, unless MTRRT_DEBUG=1
asks for one of a bug. This module imports nothing heavy, so Ctrl-C during the ~0.2 s
of importing numpy and the core is answered like any other.
"""

from __future__ import annotations

import os
import signal
import sys

TYPE_CHECKING = False  # as in mtrrt/__init__.py: no import that Ctrl-C could land in
if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from types import FrameType
    from typing import Any

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "EXIT_NOT_SOLVED",
    "EXIT_SOLVED",
    "guarded",
    "main",
    "quiet_stdout",
]

EXIT_SOLVED = 0  # solved (plan), done (every other command)
EXIT_NOT_SOLVED = 1  # ran, but not solved (plan, plan-many) or some runs failed (bench)
EXIT_BAD_INPUT = 2  # a map, problem, suite, parameter, file or command line refused (argparse too)
EXIT_INTERNAL = 3  # a bug: a Rust panic (InternalError) or any other unexpected exception
EXIT_INTERRUPTED = 130  # Ctrl-C


def main(argv: Sequence[str] | None = None) -> int:
    """`mtrrt ...`: the CLI, with every exit status its own."""

    def run() -> int:
        from mtrrt import cli

        return cli.run(argv)

    return guarded(run)


def guarded(run: Callable[[], int], prog: str = "mtrrt") -> int:
    """`run()`'s status, or the status of what stopped it. argparse's own exits (2 for a
    bad command line, 0 for --help) pass through."""
    watch = _InterruptWatch()
    try:
        watch.start()
        status = run()
        sys.stdout.flush()  # a broken pipe shows here, not at exit
        return status
    except BrokenPipeError:
        # The reader of stdout went away (`mtrrt params | head -1`): not an error.
        quiet_stdout()
        return EXIT_SOLVED
    except KeyboardInterrupt:
        _say(f"{prog}: interrupted")
        return EXIT_INTERRUPTED
    except Exception as exc:  # noqa: BLE001  (every other ending gets its status here)
        if watch.interrupted:  # Ctrl-C, turned into another error by what it interrupted
            _say(f"{prog}: interrupted")
            return EXIT_INTERRUPTED
        return _failed(prog, exc)
    finally:
        watch.close()


class _InterruptWatch:
    """Notes each Ctrl-C while a command runs: one that lands in numpy's import comes out
    as an ImportError. Python's own handler still raises KeyboardInterrupt; an ignored
    SIGINT (a background job) stays ignored, and a thread other than the main one (where
    handlers cannot be set) watches nothing."""

    def __init__(self) -> None:
        self.interrupted = False
        self._previous: Any = None

    def start(self) -> None:
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            try:
                self._previous = signal.signal(signal.SIGINT, self._note)
            except ValueError:
                pass

    def _note(self, signum: int, frame: FrameType | None) -> None:
        self.interrupted = True
        signal.default_int_handler(signum, frame)

    def close(self) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


def _failed(prog: str, exc: Exception) -> int:
    core = sys.modules.get("mtrrt._core")
    if core is not None and isinstance(exc, core.InternalError):  # a Rust panic, caught at the binding
        _say(f"{prog}: {_one_line(exc)}")
        return EXIT_INTERNAL
    if isinstance(exc, (ValueError, OSError)):  # MapError, ProblemError, SuiteError, a file unreadable
        _say(f"{prog}: error: {_one_line(exc)}")
        return EXIT_BAD_INPUT
    import traceback

    frame = traceback.extract_tb(exc.__traceback__)[-1:] or None
    at = f" at {os.path.basename(frame[0].filename)}:{frame[0].lineno}" if frame else ""
    _say(
        f"{prog}: internal error (a bug in mtrrt, please report it): "
        f"{type(exc).__name__}: {_one_line(exc)}{at}; MTRRT_DEBUG=1 shows the traceback"
    )
    if os.environ.get("MTRRT_DEBUG") == "1":
        traceback.print_exception(exc)
    return EXIT_INTERNAL


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def _say(line: str) -> None:
    """Print to stderr; a closed stderr (`2>&-`) leaves nobody to tell."""
    try:
        print(line, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def quiet_stdout() -> None:
    """After a broken pipe: point stdout at devnull, so the interpreter's final flush does
    not fail again (the standard Python idiom)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass

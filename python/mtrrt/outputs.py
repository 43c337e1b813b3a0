"""The output files of `mtrrt plan`, checked before the search: a file that cannot be
written fails at once, not after a search of minutes."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

__all__ = ["check_plan_outputs", "directory", "writable"]


def check_plan_outputs(args: argparse.Namespace) -> None:
    """Each of --trajectory, --plot and --animate given: its format, and that it can be written."""
    if args.trajectory:
        from mtrrt.trajectory import check_file

        writable(check_file(args.trajectory), "--trajectory")
    if args.plot:
        from mtrrt.plotting import check_file as check_figure

        writable(check_figure(args.plot), "--plot")
    if args.animate:
        from mtrrt.animation import check_file as check_animation

        writable(check_animation(args.animate), "--animate")


def writable(path: Path, flag: str) -> Path:
    """`path` when a file can be written there: not a directory, in a directory that
    exists and may be written to; else a ValueError naming the flag and the path."""
    try:
        if path.is_dir():
            raise ValueError(f"{flag} {path} is a directory; name a file")
        parent = path.parent
        if not parent.is_dir():
            raise ValueError(f"{flag} {path}: the directory {parent} does not exist")
        if not os.access(parent, os.W_OK | os.X_OK) or (path.exists() and not os.access(path, os.W_OK)):
            raise ValueError(f"{flag} {path}: not writable")
    except OSError as exc:  # a name the OS cannot look up (too long)
        raise ValueError(f"{flag} {path}: {exc.strerror or exc}") from None
    return path


def directory(path: Path, flag: str) -> Path:
    """`path` as a directory files can be written to, made if need be; else a ValueError
    naming the flag and the path."""
    try:
        path.mkdir(parents=True, exist_ok=True)
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or exc
        raise ValueError(f"{flag} {path}: cannot be made a directory ({reason})") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise ValueError(f"{flag} {path}: not writable")
    return path

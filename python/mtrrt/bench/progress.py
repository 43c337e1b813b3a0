"""A plain progress display on stderr: a bar when it is a terminal, else a line now and then."""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

__all__ = ["Progress"]


def _clock(seconds: float) -> str:
    seconds = int(max(0, seconds))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    def __init__(
        self, total: int, *, stream: TextIO | None = None, enabled: bool | None = None, width: int = 30
    ) -> None:
        self.total = total
        self.stream: Any = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = (total > 0) if enabled is None else (enabled and total > 0)
        self.every = max(1, total // 20)
        self.width = width
        self.done = 0
        self.solved = 0
        self.t0 = time.perf_counter()
        self._dirty = False

    def _line(self, label: str) -> str:
        elapsed = time.perf_counter() - self.t0
        eta = elapsed / self.done * (self.total - self.done) if self.done else 0.0
        pct = 100.0 * self.done / self.total if self.total else 100.0
        return (
            f"{self.done}/{self.total} runs {pct:3.0f}%  solved {self.solved}  "
            f"elapsed {_clock(elapsed)}  eta {_clock(eta)}  {label}"
        )

    def update(self, planner: str, map_: str, solved: bool) -> None:
        self.done += 1
        self.solved += int(solved)
        if not self.enabled:
            return
        label = f"{planner} on {map_}"
        if self.tty:
            filled = int(self.width * self.done / self.total)
            bar = "#" * filled + "." * (self.width - filled)
            self.stream.write(f"\r[{bar}] {self._line(label)}\x1b[K")
            self.stream.flush()
            self._dirty = True
        elif self.done % self.every == 0 or self.done == self.total:
            self.stream.write("bench: " + self._line(label) + "\n")
            self.stream.flush()

    def note(self, text: str) -> None:
        if not self.enabled:
            return
        if self._dirty:
            self.stream.write("\n")
            self._dirty = False
        self.stream.write(f"bench: {text}\n")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled and self._dirty:
            self.stream.write("\n")
            self.stream.flush()
            self._dirty = False

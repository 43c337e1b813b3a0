"""The library's errors. Bad input is a `ValueError` whose message names the field and the
value: `MapError`, `ProblemError`, `SuiteError`, and `ParameterError` for a planner
parameter. A bug in the native core is `InternalError`, a `RuntimeError`."""

from __future__ import annotations

import reprlib

__all__ = ["SHOWN_CHARS", "ParameterError", "shown"]


class ParameterError(ValueError):
    """A planner parameter (or the preset) that the planner does not read, or a value out
    of its range. Raised by the native core."""

    def __init__(self, message: str, field: str, value: str, planner: str) -> None:
        super().__init__(message)
        self.field = field
        self.value = value
        self.planner = planner


# How much of a value an error message shows: enough to recognise it, never a whole file.
SHOWN_CHARS = 200


def shown(value: object, limit: int = SHOWN_CHARS) -> str:
    """`repr(value)` for an error message, cut to `limit` characters."""
    try:
        text = repr(value)
    except RecursionError:
        text = reprlib.repr(value)
    return text if len(text) <= limit else f"{text[: limit - 4]} ..."

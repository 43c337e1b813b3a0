"""The library's errors. Bad input is a `ValueError` whose message names the field and the
value: `MapError`, `ProblemError`, `SuiteError`, and `ParameterError` for a planner
parameter. A bug in the native core is `InternalError`, a `RuntimeError`."""

from __future__ import annotations

__all__ = ["ParameterError"]


class ParameterError(ValueError):
    """A planner parameter (or the preset) that the planner does not read, or a value out
    of its range. Raised by the native core."""

    def __init__(self, message: str, field: str, value: str, planner: str) -> None:
        super().__init__(message)
        self.field = field
        self.value = value
        self.planner = planner

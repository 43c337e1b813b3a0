"""mtrrt: fast kinodynamic motion planning (RRT, B2U-RRT, MT-RRT, SST, KPIECE1) with a Rust core.

>>> import mtrrt
>>> problem = mtrrt.load_problem("maps/maze.png")
>>> result = mtrrt.plan(problem, planner="mt-rrt", seed=1)

Bad input raises ValueError (MapError, ProblemError, ParameterError, SuiteError); a bug in
the native core (a Rust panic) raises InternalError, a RuntimeError, never a ValueError.

The names below are imported on first use, so that `import mtrrt.entry` (the `mtrrt`
command) costs nothing before it can answer Ctrl-C.
"""

from __future__ import annotations

import importlib

TYPE_CHECKING = False  # not typing's: importing typing costs 10 ms before Ctrl-C is answered
if TYPE_CHECKING:
    from typing import Any

    from mtrrt._core import InternalError
    from mtrrt.errors import ParameterError
    from mtrrt.maps import MapData, MapError, load_map, load_scen
    from mtrrt.planner import Planner
    from mtrrt.planning import PLANNERS, PRESETS, Result, Stats, Tree, default_parameters, plan, planner_info
    from mtrrt.problem import Footprint, Goal, Problem, ProblemError, Robot, Trailer, load_problem
    from mtrrt.provenance import COMMIT as __commit__
    from mtrrt.provenance import VERSION as __version__
    from mtrrt.smoothing import smooth

__all__ = [
    "__commit__",
    "__version__",
    "PLANNERS",
    "PRESETS",
    "Footprint",
    "Goal",
    "InternalError",
    "MapData",
    "MapError",
    "ParameterError",
    "Planner",
    "Problem",
    "ProblemError",
    "Trailer",
    "Result",
    "Robot",
    "Stats",
    "Tree",
    "default_parameters",
    "planner_info",
    "load_map",
    "load_problem",
    "load_scen",
    "plan",
    "smooth",
]

# Each public name: (the module defining it, its name there).
_SOURCES: dict[str, tuple[str, str]] = {
    "__commit__": ("mtrrt.provenance", "COMMIT"),
    "__version__": ("mtrrt.provenance", "VERSION"),
    "InternalError": ("mtrrt._core", "InternalError"),
    "ParameterError": ("mtrrt.errors", "ParameterError"),
    **{name: ("mtrrt.maps", name) for name in ("MapData", "MapError", "load_map", "load_scen")},
    "Planner": ("mtrrt.planner", "Planner"),
    **{
        name: ("mtrrt.planning", name)
        for name in ("PLANNERS", "PRESETS", "Result", "Stats", "Tree", "default_parameters", "plan", "planner_info")
    },
    **{
        name: ("mtrrt.problem", name)
        for name in ("Footprint", "Goal", "Problem", "ProblemError", "Robot", "Trailer", "load_problem")
    },
    "smooth": ("mtrrt.smoothing", "smooth"),
}


def __getattr__(name: str) -> Any:
    source = _SOURCES.get(name)
    if source is None:
        raise AttributeError(f"module 'mtrrt' has no attribute {name!r}")
    value = getattr(importlib.import_module(source[0]), source[1])
    globals()[name] = value  # once imported, a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})

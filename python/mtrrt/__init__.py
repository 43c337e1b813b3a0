"""mtrrt: fast kinodynamic motion planning (RRT, B2U-RRT, MT-RRT, SST, KPIECE1) with a Rust core.

>>> import mtrrt
>>> problem = mtrrt.load_problem("maps/maze.png")
>>> result = mtrrt.plan(problem, planner="mt-rrt", seed=1)

Bad input raises ValueError (MapError, ProblemError, ParameterError, SuiteError); a bug in
the native core (a Rust panic) raises InternalError, a RuntimeError, never a ValueError.
"""

from mtrrt._core import InternalError
from mtrrt.errors import ParameterError
from mtrrt.maps import MapData, MapError, load_map, load_scen
from mtrrt.planner import Planner
from mtrrt.planning import PLANNERS, PRESETS, Result, Stats, Tree, default_parameters, plan, planner_info
from mtrrt.problem import Footprint, Goal, Problem, ProblemError, Robot, load_problem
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

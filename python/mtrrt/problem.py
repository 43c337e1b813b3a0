"""Planning problems: robot footprint and limits, start and goal on a map.

Python checks types and finiteness (and that start and goal lie inside the map); the
goal's fields, the ranges of the robot limits and the planner parameters are checked in
Rust, so both sides give the same answer.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from mtrrt import _core
from mtrrt.errors import shown
from mtrrt.maps import MapData, _convex_ccw, _exists, _is_number, _read_mapping, file_path, load_map

__all__ = [
    "DEFAULT_GOAL_RADIUS",
    "DEFAULT_ROBOT",
    "Footprint",
    "Goal",
    "Problem",
    "ProblemError",
    "Robot",
    "load_problem",
]

PROBLEM_SUFFIXES = (".problem.yaml", ".problem.yml", ".problem.json")
PROBLEM_KEYS = frozenset(
    {
        "map",
        "start",
        "goal",
        "goal_radius",
        "goal_heading",
        "goal_heading_tolerance",
        "goal_speed_tolerance",
        "goal_turn_rate_tolerance",
        "goal_trailer_heading",
        "goal_trailer_heading_tolerance",
        "robot",
        "planner",
        "preset",
    }
)
GOAL_KEYS = (
    "goal_radius",
    "goal_heading",
    "goal_heading_tolerance",
    "goal_speed_tolerance",
    "goal_turn_rate_tolerance",
    "goal_trailer_heading",
    "goal_trailer_heading_tolerance",
)
ROBOT_LIMITS = ("v_min", "v_max", "omega_max", "a_v", "a_omega", "dt")
STEERING = ("wheelbase", "steer_max", "steer_rate")
BICYCLE_KEYS = ("v_min", "v_max", "a_v", "dt", *STEERING)
ROBOT_MODELS = ("unicycle", "bicycle")
RobotModel = Literal["unicycle", "bicycle"]

FootprintKind = Literal["disk", "rectangle", "polygon"]


class ProblemError(ValueError):
    """A problem file or value is malformed (the message names the field, the value and the file)."""


def _finite(value: object, field: str, *, positive: bool = False) -> float:
    if _is_number(value) and math.isfinite(float(value)) and (not positive or float(value) > 0):
        return float(value)
    raise ProblemError(f"{field} must be a finite number{' > 0' if positive else ''}, got {shown(value)}")


def _vector(value: object, names: str, field: str) -> tuple[float, ...]:
    n = len(names.split(", "))
    if (
        isinstance(value, (list, tuple, np.ndarray))
        and len(value) == n
        and all(_is_number(v) and math.isfinite(float(v)) for v in value)
    ):
        return tuple(float(v) for v in value)
    given = list(value) if isinstance(value, (tuple, np.ndarray)) else value
    raise ProblemError(f"{field} must be [{names}] of finite numbers, got {shown(given)}")


@dataclass(frozen=True)
class Footprint:
    """Robot shape in the body frame: x forward, centred on the reference point (x, y).

    A rectangle spans x in [-length/2, length/2], y in [-width/2, width/2]; polygon
    vertices must be convex and are stored counter-clockwise.
    """

    kind: FootprintKind
    radius: float | None = None
    length: float | None = None
    width: float | None = None
    vertices: tuple[tuple[float, float], ...] | None = None

    def __post_init__(self) -> None:
        given = {k for k in ("radius", "length", "width", "vertices") if getattr(self, k) is not None}
        needs = {"disk": {"radius"}, "rectangle": {"length", "width"}, "polygon": {"vertices"}}.get(self.kind)
        if needs is None:
            raise ProblemError(f"footprint type must be disk, rectangle or polygon, got {shown(self.kind)}")
        if given != needs:
            raise ProblemError(f"footprint {self.kind} needs exactly {sorted(needs)}, got {sorted(given)}")
        for key in ("radius", "length", "width"):
            if key in needs:
                object.__setattr__(self, key, _finite(getattr(self, key), f"footprint {key}", positive=True))
        if self.vertices is not None:
            poly = _convex_ccw(self.vertices, "footprint polygon", error=ProblemError)
            object.__setattr__(self, "vertices", tuple((float(x), float(y)) for x, y in poly))

    @classmethod
    def disk(cls, radius: float) -> Footprint:
        return cls("disk", radius=radius)

    @classmethod
    def rectangle(cls, length: float, width: float, rear: float | None = None) -> Footprint:
        """A rectangle centred on the reference point; with `rear`, one whose back edge
        lies `rear` behind it (a car's body about its rear axle), as a polygon."""
        if rear is None:
            return cls("rectangle", length=length, width=width)
        length, width = (_finite(v, f"footprint {k}", positive=True) for v, k in ((length, "length"), (width, "width")))
        back, half = -_finite(rear, "footprint rear"), 0.5 * width
        return cls.polygon([(back, -half), (back + length, -half), (back + length, half), (back, half)])

    @classmethod
    def polygon(cls, vertices: object) -> Footprint:
        return cls("polygon", vertices=vertices)  # type: ignore[arg-type]  # validated and converted

    @classmethod
    def from_dict(cls, data: object) -> Footprint:
        """Parse `{type: disk, radius: r}` / `{type: rectangle, length, width}` / `{type: polygon, vertices}`."""
        if not isinstance(data, Mapping) or "type" not in data:
            raise ProblemError(f"footprint must be a mapping with a 'type', got {shown(data)}")
        fields = {k: v for k, v in data.items() if k != "type"}
        unknown = sorted(set(fields) - {"radius", "length", "width", "vertices", "rear"}, key=str)
        if unknown:
            raise ProblemError(f"unknown footprint key {shown(unknown[0])}")
        if "rear" in fields:
            if data["type"] != "rectangle" or set(fields) != {"length", "width", "rear"}:
                raise ProblemError(f"footprint rear goes with a rectangle's length and width, got {shown(dict(data))}")
            return cls.rectangle(fields["length"], fields["width"], rear=fields["rear"])
        return cls(data["type"], **fields)

    def to_dict(self) -> dict[str, Any]:
        """The form the native module takes (and the problem file uses)."""
        if self.kind == "disk":
            return {"type": "disk", "radius": self.radius}
        if self.kind == "rectangle":
            return {"type": "rectangle", "length": self.length, "width": self.width}
        return {"type": "polygon", "vertices": [list(v) for v in self.vertices or ()]}


TRAILER_KEYS = ("hitch", "footprint", "jackknife")


@dataclass(frozen=True)
class Trailer:
    """A trailer a car tows, hitched at the car's rear axle: its axle trails the hitch by
    `hitch`; `footprint` is its body about that axle, x pointing to the hitch; beyond a
    hitch angle (car heading minus trailer heading) of `jackknife` radians the two
    jack-knife. Collisions between car and trailer are the jack-knife limit's to prevent."""

    hitch: float
    footprint: Footprint
    jackknife: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.footprint, Footprint):
            raise ProblemError(f"robot trailer footprint must be a Footprint, got {shown(self.footprint)}")
        for key in ("hitch", "jackknife"):
            object.__setattr__(self, key, _finite(getattr(self, key), f"robot trailer {key}"))

    def native(self) -> tuple[float, float, dict[str, Any]]:
        return (self.hitch, self.jackknife, self.footprint.to_dict())

    @classmethod
    def from_dict(cls, data: object) -> Trailer:
        """Parse a `trailer: {hitch, footprint, jackknife}` mapping."""
        if not isinstance(data, Mapping):
            raise ProblemError(f"robot trailer must be a mapping, got {shown(data)}")
        unknown = sorted(set(data) - set(TRAILER_KEYS), key=str)
        if unknown:
            raise ProblemError(f"unknown robot trailer key {shown(unknown[0])}; allowed: {', '.join(TRAILER_KEYS)}")
        for key in ("hitch", "footprint"):
            if key not in data:
                raise ProblemError(f"robot trailer {key} is missing: a trailer needs hitch and footprint")
        return cls(data["hitch"], Footprint.from_dict(data["footprint"]), data.get("jackknife", 1.0))

    def to_dict(self) -> dict[str, Any]:
        return {"hitch": self.hitch, "footprint": self.footprint.to_dict(), "jackknife": self.jackknife}


@dataclass(frozen=True)
class Robot:
    """A robot: its footprint, limits and time step, and the model it moves by.

    The unicycle (the paper's robot): v in [v_min, v_max], |omega| <= omega_max, v and
    omega change by at most a_v·dt and a_omega·dt a step.

    The bicycle (a car; build one with :meth:`Robot.bicycle`): the reference point is
    the rear axle, the footprint sits relative to it, and the controls are v and the
    steering angle phi, |phi| <= steer_max, turning at omega = v·tan(phi)/wheelbase.
    v changes by at most a_v·dt and phi by at most steer_rate·dt a step; v_min < 0
    lets it reverse. Its omega_max (full speed at full lock) and a_omega (0, unused)
    are derived from the rest.
    """

    footprint: Footprint
    v_min: float
    v_max: float
    omega_max: float
    a_v: float
    a_omega: float
    dt: float
    model: RobotModel = "unicycle"
    wheelbase: float | None = None
    steer_max: float | None = None
    steer_rate: float | None = None
    trailer: Trailer | None = None  # a car's only

    def __post_init__(self) -> None:
        if not isinstance(self.footprint, Footprint):
            raise ProblemError(f"robot footprint must be a Footprint, got {shown(self.footprint)}")
        if self.model not in ROBOT_MODELS:
            raise ProblemError(f"robot model must be one of {', '.join(ROBOT_MODELS)}, got {shown(self.model)}")
        own = {key for key in STEERING if getattr(self, key) is not None}
        if self.model == "unicycle" and own:
            raise ProblemError(f"robot {sorted(own)[0]} is a bicycle's; the unicycle has none")
        if self.trailer is not None and not isinstance(self.trailer, Trailer):
            raise ProblemError(f"robot trailer must be a mtrrt.Trailer, got {shown(self.trailer)}")
        if self.trailer is not None and self.model != "bicycle":
            raise ProblemError("robot trailer needs a car to tow it (model bicycle); the unicycle tows none")
        for key in ROBOT_LIMITS:
            object.__setattr__(self, key, _finite(getattr(self, key), f"robot {key}"))
        if self.model == "bicycle":
            self._derive_bicycle_limits()
        try:  # the limits' ranges and relations are the core's to check, once, here
            self.native()
        except ValueError as exc:
            raise ProblemError(str(exc)) from None

    def _derive_bicycle_limits(self) -> None:
        for key in ("wheelbase", "steer_max"):
            if getattr(self, key) is None:
                raise ProblemError(f"robot {key} is missing: a bicycle needs wheelbase and steer_max")
        for key in STEERING:
            if getattr(self, key) is not None:
                object.__setattr__(self, key, _finite(getattr(self, key), f"robot {key}"))
        assert self.wheelbase is not None and self.steer_max is not None
        if self.steer_rate is None and self.dt > 0:
            object.__setattr__(self, "steer_rate", 2 * abs(self.steer_max) / self.dt)
        speed = max(abs(self.v_min), abs(self.v_max))
        if self.wheelbase > 0 and 0 < self.steer_max < 1.5:
            object.__setattr__(self, "omega_max", speed * math.tan(self.steer_max) / self.wheelbase)
        object.__setattr__(self, "a_omega", 0.0)

    @classmethod
    def bicycle(
        cls,
        footprint: Footprint,
        *,
        wheelbase: float,
        steer_max: float,
        v_min: float,
        v_max: float,
        dt: float,
        a_v: float | None = None,
        steer_rate: float | None = None,
        trailer: Trailer | None = None,
    ) -> Robot:
        """A car, towing `trailer` if given. Leave out `a_v` and `steer_rate` and it is
        first order: any speed and any steering angle next step (a_v = (v_max - v_min)/dt,
        steer_rate = 2·steer_max/dt)."""
        a_v = _finite(a_v, "robot a_v") if a_v is not None else _first_order_accel(v_min, v_max, dt)
        return cls(footprint, v_min, v_max, 0.0, a_v, 0.0, dt, "bicycle", wheelbase, steer_max, steer_rate, trailer)

    def native(self) -> _core.Robot:
        """The robot as the native core holds it (checked there)."""
        steering = None
        if self.model == "bicycle":
            steering = (self.wheelbase, self.steer_max, self.steer_rate)
        return _core.Robot(
            self.footprint.to_dict(),
            self.v_min,
            self.v_max,
            self.omega_max,
            self.a_v,
            self.a_omega,
            self.dt,
            model=self.model,
            steering=steering,
            trailer=None if self.trailer is None else self.trailer.native(),
        )

    @classmethod
    def from_dict(cls, data: object, base: Robot | None = None) -> Robot:
        """Parse a `robot:` mapping; keys it omits come from `base` (default DEFAULT_ROBOT).
        A bicycle (`model: bicycle`) takes its steering keys and no omega_max or a_omega;
        its limits are its own, not the base's, but for the footprint."""
        base = base or DEFAULT_ROBOT
        if not isinstance(data, Mapping):
            raise ProblemError(f"robot must be a mapping, got {shown(data)}")
        model = data.get("model", "unicycle")
        if model not in ROBOT_MODELS:
            raise ProblemError(f"robot model must be one of {', '.join(ROBOT_MODELS)}, got {shown(model)}")
        allowed = ("footprint", "model", *((*BICYCLE_KEYS, "trailer") if model == "bicycle" else ROBOT_LIMITS))
        unknown = sorted(set(data) - set(allowed), key=str)
        if unknown:
            kind = "" if model == "unicycle" else f"{model} "
            raise ProblemError(f"unknown {kind}robot key {shown(unknown[0])}; allowed: {', '.join(allowed)}")
        footprint = Footprint.from_dict(data["footprint"]) if "footprint" in data else base.footprint
        if model == "bicycle":
            missing = [key for key in ("v_min", "v_max", "dt", "wheelbase", "steer_max") if key not in data]
            if missing:
                raise ProblemError(
                    f"robot {missing[0]} is missing: a bicycle needs v_min, v_max, dt, wheelbase, steer_max"
                )
            trailer = Trailer.from_dict(data["trailer"]) if "trailer" in data else None
            return cls.bicycle(footprint, trailer=trailer, **{key: data[key] for key in BICYCLE_KEYS if key in data})
        limits = {key: data.get(key, getattr(base, key)) for key in ROBOT_LIMITS}
        return cls(footprint, **limits)

    def to_dict(self) -> dict[str, Any]:
        if self.model == "bicycle":
            keys: tuple[str, ...] = BICYCLE_KEYS
            car = {"model": "bicycle", "footprint": self.footprint.to_dict(), **{k: getattr(self, k) for k in keys}}
            return car if self.trailer is None else {**car, "trailer": self.trailer.to_dict()}
        return {"footprint": self.footprint.to_dict(), **{key: getattr(self, key) for key in ROBOT_LIMITS}}


def _first_order_accel(v_min: float, v_max: float, dt: float) -> float:
    """The acceleration that reaches any speed in one step."""
    lo, hi, step = (_finite(v, f"robot {k}") for v, k in ((v_min, "v_min"), (v_max, "v_max"), (dt, "dt")))
    return (hi - lo) / step if step > 0 and hi > lo else 1.0


# The bundled maps and their problem files, as shipped inside the package.
BUNDLED_MAPS = Path(__file__).resolve().parent / "data" / "maps"

# The robot of the paper's experiments, used when a map comes without a problem file.
DEFAULT_ROBOT = Robot(Footprint.disk(4.0), v_min=0.0, v_max=20.0, omega_max=1.5, a_v=20.0, a_omega=3.0, dt=0.5)
DEFAULT_GOAL_RADIUS = 10.0


def _optional_number(value: object, field: str) -> float | None:
    if value is None:
        return None
    if _is_number(value):
        return float(value)  # type: ignore[arg-type]
    raise ProblemError(f"{field} must be a number or None, got {shown(value)}")


@dataclass(frozen=True)
class Goal:
    """The goal region: within `radius` of (x, y); optionally a heading within
    `heading_tolerance` (radians; the two come together), and |v| and |omega| within
    `speed_tolerance` and `turn_rate_tolerance` on arrival. The native core checks the
    fields (`mtrrt._core.Goal`), so a goal accepted here is one the planners accept."""

    x: float
    y: float
    radius: float = DEFAULT_GOAL_RADIUS
    heading: float | None = None
    heading_tolerance: float | None = None
    speed_tolerance: float | None = None  # arrive with |v| <= this
    turn_rate_tolerance: float | None = None  # arrive with |omega| <= this
    trailer_heading: float | None = None  # a towed trailer's, within its tolerance
    trailer_heading_tolerance: float | None = None

    def __post_init__(self) -> None:
        for name in ("x", "y", "radius"):
            value = getattr(self, name)
            if not _is_number(value):
                raise ProblemError(f"{_FIELD[name]} must be a number, got {shown(value)}")
            object.__setattr__(self, name, float(value))
        for name in _GOAL_ATTRS[1:]:
            object.__setattr__(self, name, _optional_number(getattr(self, name), _FIELD[name]))
        given = [name for name in ("trailer_heading", "trailer_heading_tolerance") if getattr(self, name) is not None]
        if len(given) == 1:
            other = "trailer_heading_tolerance" if given[0] == "trailer_heading" else "trailer_heading"
            raise ProblemError(f"{_FIELD[other]} must be given with {_FIELD[given[0]]} ({getattr(self, given[0])})")
        self.native()

    def native(self) -> _core.Goal:
        """The goal as the native core holds it (checked there: a ProblemError names the field)."""
        try:
            return _core.Goal(
                self.x,
                self.y,
                self.radius,
                heading=self.heading,
                heading_tolerance=self.heading_tolerance,
                speed_tolerance=self.speed_tolerance,
                turn_rate_tolerance=self.turn_rate_tolerance,
                trailer_heading=None
                if self.trailer_heading is None
                else (self.trailer_heading, self.trailer_heading_tolerance),
            )
        except ValueError as exc:
            raise ProblemError(str(exc)) from None

    def replace(self, **changes: Any) -> Goal:
        """A copy with some fields changed (checked again)."""
        return dataclasses.replace(self, **changes)

    @property
    def centre(self) -> tuple[float, float]:
        return (self.x, self.y)

    def contains(self, state: Sequence[float]) -> bool:
        """True when the state lies in the region: (x, y, theta, v, omega), or a path row
        of a car (phi sixth) or of a car towing a trailer (its heading seventh; needed
        when the goal bounds the trailer's heading)."""
        values = [float(c) for c in state]
        if len(values) not in (5, 6, 7):
            raise ProblemError(f"state must have 5 to 7 numbers (a path row), got {shown(state)}")
        if self.trailer_heading is not None and len(values) < 7:
            raise ProblemError("this goal bounds the trailer's heading: the state needs it seventh (a path row)")
        x, y, theta, v, omega = values[:5]
        trailer = values[6] if len(values) == 7 else 0.0
        return bool(self.native().contains(x, y, theta, v, omega, trailer=trailer))

    @classmethod
    def from_fields(cls, centre: object, fields: Mapping[str, Any]) -> Goal:
        """A goal from a problem file's `goal: [x, y]` and its `goal_*` entries."""
        x, y = _vector(centre, "x, y", "goal")
        return cls(x, y, **{key.removeprefix("goal_"): value for key, value in fields.items()})

    def to_fields(self) -> dict[str, Any]:
        """The problem file's form: `goal` and the `goal_*` entries."""
        return {"goal": [self.x, self.y], **{f"goal_{k}": getattr(self, k) for k in _GOAL_ATTRS}}


# The problem file's name of each Goal field (what errors name).
_GOAL_ATTRS = (
    "radius",
    "heading",
    "heading_tolerance",
    "speed_tolerance",
    "turn_rate_tolerance",
    "trailer_heading",
    "trailer_heading_tolerance",
)
_FIELD = {"x": "goal", "y": "goal", **{k: f"goal_{k}" for k in _GOAL_ATTRS}}


@dataclass(frozen=True)
class Problem:
    """A map, a robot and a query. start/goal may be None until the caller supplies them.
    `params` are the problem file's `planner:` entries, on top of `preset`."""

    map: MapData
    # (x, y, theta) or the full state (x, y, theta, v, omega); without v and omega the
    # robot starts at rest (or at its slowest speed when v_min > 0).
    start: tuple[float, ...] | None
    goal: Goal | None
    robot: Robot = DEFAULT_ROBOT
    params: dict[str, float | int | str] = dataclasses.field(default_factory=dict)
    preset: str = "default"
    source: str = ""  # the problem file, "" when there is none

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if not isinstance(self.map, MapData):
            raise ProblemError(f"map must be a MapData, got {shown(self.map)}")
        if not isinstance(self.robot, Robot):
            raise ProblemError(f"robot must be a Robot, got {shown(self.robot)}")
        if self.start is not None:
            size = len(self.start) if isinstance(self.start, (list, tuple, np.ndarray)) else 0
            towed = size == 6 and self.robot.trailer is not None
            names = {5: "x, y, theta, v, omega", 6: "x, y, theta, v, phi, trailer heading"}
            set_(self, "start", _vector(self.start, names[size] if size == 5 or towed else "x, y, theta", "start"))
        if self.goal is not None and not isinstance(self.goal, Goal):
            raise ProblemError(f"goal must be a mtrrt.Goal (e.g. Goal(x, y, radius=10)), got {shown(self.goal)}")
        if self.preset not in _core.PRESETS:
            raise ProblemError(f"preset must be one of {', '.join(_core.PRESETS)}, got {shown(self.preset)}")
        if not isinstance(self.params, Mapping) or not all(isinstance(k, str) for k in self.params):
            raise ProblemError(f"planner must be a mapping of parameter names to values, got {shown(self.params)}")
        set_(self, "params", dict(self.params))
        xmin, ymin, xmax, ymax = self.map.bounds
        goal = self.goal.centre if self.goal is not None else None
        for name, point in (("start", self.start), ("goal", goal)):
            if point is not None and not (xmin <= point[0] <= xmax and ymin <= point[1] <= ymax):
                raise ProblemError(
                    f"{name} ({point[0]:g}, {point[1]:g}) is outside the map bounds "
                    f"[{xmin:g}, {xmax:g}] x [{ymin:g}, {ymax:g}]"
                )

    def replace(self, **changes: Any) -> Problem:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)


def _is_problem_file(path: Path) -> bool:
    name = path.name.lower()
    if name.endswith(PROBLEM_SUFFIXES):
        return True
    if path.suffix.lower() in (".yaml", ".yml", ".json") and _exists(path):
        data = _read_mapping(path, ProblemError)
        return "map" in data and "image" not in data and "shapes" not in data
    return False


def _parse_problem(path: Path, map_data: MapData | None) -> Problem:
    """Parse a problem file; `map_data` (when given) replaces the map the file names."""
    data = _read_mapping(path, ProblemError)
    try:
        unknown = sorted(set(data) - PROBLEM_KEYS)
        if unknown:
            raise ProblemError(f"unknown key {shown(unknown[0])}; allowed: {', '.join(sorted(PROBLEM_KEYS))}")
        if map_data is None:
            if not isinstance(data.get("map"), str):
                raise ProblemError(f"map must be a map file name, got {shown(data.get('map'))}")
            map_path = Path(data["map"])
            map_data = load_map(map_path if map_path.is_absolute() else path.parent / map_path)
        robot = Robot.from_dict(data["robot"]) if "robot" in data else DEFAULT_ROBOT
        params = data.get("planner") or {}
        return Problem(
            map=map_data,
            start=data.get("start"),
            goal=_goal(data),
            robot=robot,
            params=params,
            preset=data.get("preset", "default"),
            source=str(path),
        )
    except ProblemError as exc:
        raise ProblemError(f"{exc} in {path}") from None


def _goal(data: Mapping[str, Any]) -> Goal | None:
    """The goal of a problem file: `goal: [x, y]` with its `goal_*` entries (None ones left out)."""
    fields = {k: data[k] for k in GOAL_KEYS if data.get(k) is not None}
    if data.get("goal") is None:
        if fields:
            raise ProblemError(f"{next(iter(fields))} is given without a goal")
        return None
    return Goal.from_fields(data["goal"], fields)


def load_problem(path: str | os.PathLike[str]) -> Problem:
    """Load a problem file, or a map (then STEM.problem.yaml beside it, if any, supplies the rest).

    A map without a problem file gets DEFAULT_ROBOT and start = goal = None.
    A bare name of a bundled map (`room`, `clutter`, `maze`) that is not a file here loads the
    copy shipped inside the package, so an installed wheel needs no checkout.
    """
    p = file_path(path, "path", ProblemError)
    if not _exists(p) and not p.suffix and p.parent == Path(".") and (BUNDLED_MAPS / f"{p.name}.png").exists():
        p = BUNDLED_MAPS / f"{p.name}.png"  # a bare bundled name: room, clutter, maze
    if _is_problem_file(p):
        return _parse_problem(p, None)
    map_data = load_map(p)
    beside = p.with_name(p.name[: len(p.name) - len(p.suffix)] + ".problem.yaml")
    if _exists(beside):
        return _parse_problem(beside, map_data)
    return Problem(map=map_data, start=None, goal=None)

"""Map loading: raster images, ROS map_server YAML, MovingAI .map/.scen and vector scenes.

Every loader returns a `MapData` in map units with the ROS map_server convention
(docs/INTERFACES.md): the origin is the world position of the bottom-left corner,
y points up, and occupancy row 0 is the TOP line of the image.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from numbers import Real
from pathlib import Path
from typing import Any, SupportsFloat, TypeGuard

import numpy as np
from PIL import Image

from mtrrt import _core
from mtrrt.documents import DocumentError, parse_json, parse_yaml
from mtrrt.errors import shown

__all__ = [
    "MapData",
    "MapError",
    "Scenario",
    "load_map",
    "load_scen",
    "scenario_to_world",
]

IMAGE_SUFFIXES = (".png", ".pgm", ".ppm", ".pbm", ".pnm", ".bmp", ".jpg", ".jpeg")

# ROS map_server defaults, used for an image without a YAML file.
ROS_OCCUPIED_THRESH = 0.65
ROS_FREE_THRESH = 0.196

MOVINGAI_FREE = frozenset(".GS")
# W (water) is only passable for water-going agents in MovingAI; a ground robot treats it
# as an obstacle, like T (trees), @ and O (out of bounds).
MOVINGAI_BLOCKED = frozenset("@OTW")

ROS_KEYS = frozenset({"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode", "unknown"})
VECTOR_KEYS = frozenset({"bounds", "shapes"})

PathLike = str | os.PathLike[str]


class MapError(ValueError):
    """A map or scenario file is missing, malformed or has a bad value (the message names both)."""


def file_path(path: object, argument: str, error: type[ValueError]) -> Path:
    """`path` as a Path when it names a file (a str or a str os.PathLike), else `error`."""
    if isinstance(path, str) or (isinstance(path, os.PathLike) and isinstance(os.fspath(path), str)):
        return Path(path)
    raise error(f"{argument} must be a file name (a str or os.PathLike), got {shown(path)}")


def _exists(path: Path) -> bool:
    """Path.exists() that answers False for a name the OS cannot even look up (too long, NUL)."""
    try:
        return path.exists()
    except (OSError, ValueError):
        return False


def _read_mapping(path: Path, error: type[ValueError]) -> dict[str, Any]:
    """Parse a YAML or JSON file whose top level must be a mapping (shared with mtrrt.problem)."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"file not found: {path}") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:  # ValueError: a NUL in the name
        raise error(f"cannot read {path}: {exc}") from None
    try:
        data = parse_json(text) if path.suffix.lower() == ".json" else parse_yaml(text)
    except DocumentError as exc:
        raise error(f"invalid {path.suffix[1:].upper()} in {path}: {exc}") from None
    if not isinstance(data, dict):
        raise error(f"top level must be a mapping, got {type(data).__name__} in {path}")
    return data


def _is_number(value: object) -> TypeGuard[SupportsFloat]:
    """A real number that is not a bool (YAML `true` must not pass as 1) and that a float
    can hold (a 400-digit YAML integer is not one: float() would raise OverflowError)."""
    if not isinstance(value, Real) or isinstance(value, bool):
        return False
    try:
        float(value)
    except OverflowError:
        return False
    return True


def _finite_number(value: object, field: str, where: str, *, positive: bool = False) -> float:
    if _is_number(value) and math.isfinite(float(value)) and (not positive or float(value) > 0):
        return float(value)
    need = "a finite number > 0" if positive else "a finite number"
    raise MapError(f"{field} must be {need}, got {shown(value)}{where}")


def _finite_vector(value: object, n: int, field: str, where: str) -> tuple[float, ...]:
    if (
        isinstance(value, (list, tuple))
        and len(value) == n
        and all(_is_number(v) and math.isfinite(float(v)) for v in value)
    ):
        return tuple(float(v) for v in value)
    raise MapError(f"{field} must be a list of {n} finite numbers, got {shown(value)}{where}")


def _convex_ccw(vertices: object, field: str, where: str = "", error: type[ValueError] = MapError) -> np.ndarray:
    """Validate a convex, non-degenerate polygon (a footprint) and return it counter-clockwise as (K, 2).

    The geometric criterion (strictly convex, simple, every vertex turning by at least
    2e-4 rad, coordinates of magnitude at most 1e12) lives in the Rust core, the one place
    footprints and obstacles are checked, so Python and Rust never disagree.
    """
    return _native_polygon(vertices, field, where, error, _core.convex_polygon)


def _simple_ccw(vertices: object, field: str, where: str = "") -> np.ndarray:
    """Validate an obstacle polygon: simple (convex or not; the core keeps a non-convex one
    as its outline), checked in Rust like footprints; counter-clockwise as (K, 2)."""
    return _native_polygon(vertices, field, where, MapError, _core.simple_polygon)


def _native_polygon(
    vertices: object, field: str, where: str, error: type[ValueError], check: Callable[..., list[list[float]]]
) -> np.ndarray:
    try:
        poly = np.array(vertices, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        poly = np.empty((0,))
    if poly.ndim != 2 or poly.shape[1] != 2 or poly.shape[0] < 3 or not np.isfinite(poly).all():
        raise error(f"{field} vertices must be a list of >= 3 [x, y] finite numbers, got {shown(vertices)}{where}")
    try:
        ccw = check(poly.tolist(), field)
    except ValueError as exc:
        raise error(f"{exc}{where}") from None
    return np.array(ccw, dtype=np.float64)


def _frozen_array(value: object, dtype: type, shape_tail: tuple[int, ...], field: str) -> np.ndarray:
    arr: np.ndarray = np.array(value, dtype=dtype)
    if arr.size == 0 and shape_tail:
        arr = arr.reshape((0, *shape_tail))
    if arr.shape[1:] != shape_tail:
        raise MapError(f"{field} must have shape (N, {', '.join(map(str, shape_tail))}), got {arr.shape}")
    arr.setflags(write=False)
    return arr


_SHAPE_NAME = re.compile(r"\b(?:rectangles|circles|polygons)\[\d+\]")


@dataclass(frozen=True, eq=False)
class MapData:
    """A map in world units (see module docstring). Arrays are read-only; equality is identity."""

    source: str
    resolution: float
    origin: tuple[float, float]
    width: float
    height: float
    occupancy: np.ndarray | None
    rectangles: np.ndarray
    circles: np.ndarray
    polygons: tuple[np.ndarray, ...]
    rule: str
    # The file's name of each shape the core names by kind ("circles[0]" -> "shapes[3]").
    shape_fields: Mapping[str, str] = dataclass_field(default_factory=dict)

    def __post_init__(self) -> None:
        where = f" in {self.source}" if self.source else ""
        set_ = object.__setattr__  # frozen: normalise the fields once, here
        set_(self, "resolution", _finite_number(self.resolution, "resolution", where, positive=True))
        set_(self, "origin", _finite_vector(self.origin, 2, "origin", where))
        set_(self, "width", _finite_number(self.width, "width", where, positive=True))
        set_(self, "height", _finite_number(self.height, "height", where, positive=True))
        if self.occupancy is not None:
            occ = np.array(self.occupancy, dtype=bool)
            if occ.ndim != 2 or occ.size == 0:
                raise MapError(f"occupancy must be a non-empty 2-D array, got shape {occ.shape}{where}")
            rows, cols = occ.shape
            if not (
                math.isclose(self.width, cols * self.resolution) and math.isclose(self.height, rows * self.resolution)
            ):
                raise MapError(
                    f"width x height must be cols x rows times the resolution, {cols * self.resolution:g} x "
                    f"{rows * self.resolution:g}, got {self.width:g} x {self.height:g}{where}"
                )
            occ.setflags(write=False)
            set_(self, "occupancy", occ)
        rects = _frozen_array(self.rectangles, np.float64, (4,), "rectangles")
        if not np.isfinite(rects).all() or np.any(rects[:, 2:] <= rects[:, :2]):
            raise MapError(f"rectangles must be finite with xmax > xmin and ymax > ymin{where}")
        circles = _frozen_array(self.circles, np.float64, (3,), "circles")
        if not np.isfinite(circles).all() or np.any(circles[:, 2] <= 0):
            raise MapError(f"circles must be finite with radius > 0{where}")
        polys = tuple(_simple_ccw(p, f"polygons[{i}]", where) for i, p in enumerate(self.polygons))
        for p in polys:
            p.setflags(write=False)
        set_(self, "rectangles", rects)
        set_(self, "circles", circles)
        set_(self, "polygons", polys)
        set_(self, "shape_fields", dict(self.shape_fields))

    def as_written(self, message: str) -> str:
        """`message` (the core's) with its shape names replaced by the file's."""
        if not self.shape_fields:
            return message
        return _SHAPE_NAME.sub(lambda m: self.shape_fields.get(m.group(0), m.group(0)), message)

    @classmethod
    def from_occupancy(
        cls,
        occupancy: np.ndarray,
        resolution: float = 1.0,
        origin: tuple[float, float] = (0.0, 0.0),
        source: str = "",
        rule: str = "boolean grid, True = obstacle",
    ) -> MapData:
        """A raster map; `occupancy` is bool (rows, cols) with row 0 the top line."""
        shape = np.shape(occupancy)
        if len(shape) != 2 or 0 in shape:
            raise MapError(f"empty map: occupancy must be a non-empty 2-D array, got shape {shape}")
        rows, cols = shape
        return cls(
            source,
            resolution,
            origin,
            cols * resolution,
            rows * resolution,
            occupancy,
            np.empty((0, 4)),
            np.empty((0, 3)),
            (),
            rule,
        )

    @classmethod
    def from_shapes(
        cls,
        bounds: tuple[float, float, float, float],
        rectangles: object = (),
        circles: object = (),
        polygons: tuple[object, ...] = (),
        source: str = "",
        shape_fields: Mapping[str, str] | None = None,
    ) -> MapData:
        """A vector scene inside `bounds` = (xmin, ymin, xmax, ymax); `shape_fields` names
        the shapes as the file does (see `as_written`)."""
        xmin, ymin, xmax, ymax = bounds
        return cls(
            source,
            1.0,
            (xmin, ymin),
            xmax - xmin,
            ymax - ymin,
            None,
            np.asarray(rectangles, dtype=np.float64),
            np.asarray(circles, dtype=np.float64),
            tuple(np.asarray(p, dtype=np.float64) for p in polygons),
            "vector shapes (rectangles, circles, simple polygons) are obstacles",
            shape_fields or {},
        )

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) in world units; everything outside is an obstacle."""
        ox, oy = self.origin
        return (ox, oy, ox + self.width, oy + self.height)

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "width": self.width,
            "height": self.height,
            "resolution": self.resolution,
            "origin": list(self.origin),
            "rule": self.rule,
        }


@dataclass(frozen=True)
class Scenario:
    """One MovingAI .scen line; coordinates are (column, row) with row 0 at the top."""

    bucket: int
    map: str
    width: int
    height: int
    start_x: int
    start_y: int
    goal_x: int
    goal_y: int
    optimal_length: float


def load_map(path: PathLike) -> MapData:
    """Load a map by its extension (.png .pgm .ppm .bmp .jpg, ROS/vector .yaml, .json, .map)."""
    p = file_path(path, "path", MapError)
    suffix = p.suffix.lower()
    if suffix in IMAGE_SUFFIXES:
        return _load_image_map(
            p,
            str(p),
            negate=False,
            occupied_thresh=ROS_OCCUPIED_THRESH,
            free_thresh=ROS_FREE_THRESH,
            mode="trinary",
            unknown_free=False,
            resolution=1.0,
            origin=(0.0, 0.0),
        )
    if suffix == ".map":
        return _load_movingai(p)
    if suffix in (".yaml", ".yml", ".json"):
        data = _read_mapping(p, MapError)
        if "shapes" in data:
            return _load_vector(p, data)
        if "image" in data:
            return _load_ros_yaml(p, data)
        if "map" in data:
            raise MapError(f"{p} is a problem file (it has 'map:'); load it with mtrrt.problem.load_problem")
        raise MapError(f"{p} is neither a ROS map YAML (needs 'image:') nor a vector scene (needs 'shapes:')")
    if not _exists(p):
        raise MapError(f"file not found: {p}")
    raise MapError(
        f"unknown map extension {shown(p.suffix)} of {p}; expected one of "
        f"{', '.join(IMAGE_SUFFIXES)}, .yaml, .yml, .json, .map"
    )


def _load_ros_yaml(path: Path, data: dict[str, Any]) -> MapData:
    where = f" in {path}"
    unknown_keys = sorted(set(data) - ROS_KEYS, key=str)
    if unknown_keys:
        raise MapError(f"unknown key {shown(unknown_keys[0])}{where}; allowed: {', '.join(sorted(ROS_KEYS))}")
    for key in ("image", "resolution", "origin"):
        if key not in data:
            raise MapError(f"missing required key {shown(key)}{where}")
    image = data["image"]
    if not isinstance(image, str) or not image:
        raise MapError(f"image must be a file name, got {shown(image)}{where}")
    resolution = _finite_number(data["resolution"], "resolution", where, positive=True)
    origin = data["origin"]
    if not isinstance(origin, (list, tuple)) or len(origin) not in (2, 3):
        raise MapError(f"origin must be [x, y, yaw] of finite numbers, got {shown(origin)}{where}")
    ox, oy, *yaw = _finite_vector(origin, len(origin), "origin", where)
    if yaw and yaw[0] != 0.0:
        raise MapError(f"origin yaw must be 0 (rotated map origins are unsupported), got {shown(yaw[0])}{where}")
    negate = data.get("negate", 0)
    if negate not in (0, 1) or not isinstance(negate, (int, bool)):
        raise MapError(f"negate must be 0 or 1, got {shown(negate)}{where}")
    occ_th = data.get("occupied_thresh", ROS_OCCUPIED_THRESH)
    free_th = data.get("free_thresh", ROS_FREE_THRESH)
    for key, value in (("occupied_thresh", occ_th), ("free_thresh", free_th)):
        if not (_is_number(value) and 0.0 <= float(value) <= 1.0):
            raise MapError(f"{key} must be a number in [0, 1], got {shown(value)}{where}")
    if float(free_th) > float(occ_th):
        raise MapError(f"free_thresh must be <= occupied_thresh, got {shown(free_th)} > {shown(occ_th)}{where}")
    mode = data.get("mode", "trinary")
    if mode not in ("trinary", "scale", "raw"):
        raise MapError(f"mode must be trinary, scale or raw, got {shown(mode)}{where}")
    unknown = data.get("unknown", "obstacle")
    if unknown not in ("obstacle", "free"):
        raise MapError(f"unknown must be obstacle or free, got {shown(unknown)}{where}")
    image_path = Path(image) if Path(image).is_absolute() else path.parent / image
    return _load_image_map(
        image_path,
        str(path),
        negate=bool(negate),
        occupied_thresh=float(occ_th),
        free_thresh=float(free_th),
        mode=mode,
        unknown_free=unknown == "free",
        resolution=resolution,
        origin=(ox, oy),
    )


def _read_gray(path: Path, source: str) -> tuple[np.ndarray, float]:
    """Grayscale values as float and their full-scale value (255, or 65535 for 16-bit images).

    Colour is reduced to luminance (Pillow's ITU-R 601-2 "L"), not ROS's channel mean; an
    alpha channel is ignored, so a transparent pixel counts by its colour alone.
    """
    of = f" (the image of {source})" if source != str(path) else ""
    if not _exists(path):
        raise MapError(f"image file not found: {path}{of}")
    try:
        # verify() checks the file's own integrity (PNG: every chunk's CRC, the zlib
        # stream's end) without decoding; the image must then be reopened to decode.
        with Image.open(path) as img:
            img.verify()
        with Image.open(path) as img:
            img.load()
            if img.mode in ("I", "I;16", "I;16B", "I;16L", "I;16N"):
                values, full = np.asarray(img, dtype=np.float64), 65535.0
            elif img.mode == "F":
                raise MapError(f"floating-point images are unsupported: {path}{of}")
            else:
                values, full = np.asarray(img.convert("L"), dtype=np.float64), 255.0
    except MapError:
        raise
    except Exception as exc:  # noqa: BLE001  (a decoder fed a damaged file may raise anything)
        raise MapError(f"cannot read image {path}{of}: {exc}") from None
    if values.size == 0:
        raise MapError(f"empty map: image {path} has no pixels{of}")
    return values, full


def _load_image_map(
    image_path: Path,
    source: str,
    *,
    negate: bool,
    occupied_thresh: float,
    free_thresh: float,
    mode: str,
    unknown_free: bool,
    resolution: float,
    origin: tuple[float, float],
) -> MapData:
    values, full = _read_gray(image_path, source)
    unknown_as = "free" if unknown_free else "obstacle"
    if mode == "raw":
        # ROS raw: the (negated) pixel value is the OccupancyGrid value, 0..100 percent and
        # 255 = -1 unknown; we threshold value/100 like trinary (values 101..254 count as 100).
        if full != 255.0:
            raise MapError(f"mode raw needs an 8-bit image, got a 16-bit one: {image_path} (the image of {source})")
        grid = 255.0 - values if negate else values
        p = np.minimum(grid, 100.0) / 100.0
        occupied = (p > occupied_thresh) & (grid != 255.0)
        free = (p < free_thresh) & (grid != 255.0)
        formula = "v' = 255 - v, " if negate else "v' = v, "
        formula += "p = min(v', 100)/100, v' = 255 unknown"
    else:
        p = values / full if negate else (full - values) / full
        occupied, free = p > occupied_thresh, p < free_thresh
        top = int(full)
        formula = f"p = v/{top}" if negate else f"p = ({top} - v)/{top}"
    # scale mode's in-between probabilities cannot live in a boolean grid: they are
    # treated as unknown, exactly like trinary.
    unknown = ~(occupied | free)
    occupancy = occupied | (unknown & (not unknown_free))
    rule = (
        f"ROS {mode}: {formula}; occupied if p > {occupied_thresh:g}, free if p < {free_thresh:g}, "
        f"unknown -> {unknown_as}"
    )
    return MapData.from_occupancy(occupancy, resolution, origin, source, rule)


def _read_lines(path: Path, encoding: str) -> list[str]:
    try:
        return path.read_text(encoding=encoding).splitlines()
    except FileNotFoundError:
        raise MapError(f"file not found: {path}") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise MapError(f"cannot read {path}: {exc}") from None


def _load_movingai(path: Path) -> MapData:
    where = f" in {path}"
    lines = _read_lines(path, "ascii")
    header: dict[str, str] = {}
    for number, expected in enumerate(("type", "height|width", "height|width", "map"), start=1):
        line = lines[number - 1].strip() if number <= len(lines) else ""
        key, _, value = line.partition(" ")
        if key not in expected.split("|") or key in header:
            raise MapError(f"MovingAI header line {number} must start with {shown(expected)}, got {shown(line)}{where}")
        header[key] = value.strip()
    if header["type"] != "octile":
        raise MapError(f"MovingAI type must be 'octile', got {shown(header['type'])}{where}")
    size = {}
    for key in ("height", "width"):
        if not re.fullmatch(r"\d+", header[key]):
            raise MapError(f"MovingAI {key} must be a non-negative integer, got {shown(header[key])}{where}")
        size[key] = int(header[key])
    rows, cols = size["height"], size["width"]
    if rows == 0 or cols == 0:
        raise MapError(f"empty map: height {rows}, width {cols}{where}")
    body = [line.rstrip("\r\n") for line in lines[4:]]
    while body and not body[-1].strip():
        body.pop()  # trailing blank lines are harmless
    if len(body) != rows:
        raise MapError(f"MovingAI map has {len(body)} rows, header says height {rows}{where}")
    grid = np.zeros((rows, cols), dtype=bool)
    for r, line in enumerate(body):
        if len(line) != cols:
            raise MapError(f"MovingAI row {r} has length {len(line)}, header says width {cols}{where}")
        bad = set(line) - MOVINGAI_FREE - MOVINGAI_BLOCKED
        if bad:
            c = min(line.index(ch) for ch in bad)
            raise MapError(f"unknown MovingAI character {shown(line[c])} at row {r}, column {c}{where}")
        grid[r] = [ch in MOVINGAI_BLOCKED for ch in line]
    rule = "MovingAI: '.', 'G', 'S' free; '@', 'O', 'T', 'W' (water) obstacle"
    return MapData.from_occupancy(grid, 1.0, (0.0, 0.0), str(path), rule)


def _load_vector(path: Path, data: dict[str, Any]) -> MapData:
    where = f" in {path}"
    unknown_keys = sorted(set(data) - VECTOR_KEYS, key=str)
    if unknown_keys:
        raise MapError(f"unknown key {shown(unknown_keys[0])}{where}; allowed: bounds, shapes")
    if "bounds" not in data:
        raise MapError(f"missing required key 'bounds'{where}")
    xmin, ymin, xmax, ymax = _finite_vector(data["bounds"], 4, "bounds", where)
    if xmax <= xmin or ymax <= ymin:
        raise MapError(f"empty map: bounds must have xmax > xmin and ymax > ymin, got {shown(data['bounds'])}{where}")
    shapes = data["shapes"]
    if not isinstance(shapes, list):
        raise MapError(f"shapes must be a list, got {shown(shapes)}{where}")
    rects: list[tuple[float, ...]] = []
    circles: list[tuple[float, ...]] = []
    polys: list[np.ndarray] = []
    fields: dict[str, str] = {}
    for i, shape in enumerate(shapes):
        field = f"shapes[{i}]"
        if not isinstance(shape, dict) or "type" not in shape:
            raise MapError(f"{field} must be a mapping with a 'type', got {shown(shape)}{where}")
        kind = shape["type"]
        keys = {"rectangle": {"min", "max"}, "circle": {"center", "radius"}, "polygon": {"vertices"}}.get(kind)
        if keys is None:
            raise MapError(f"{field}.type must be rectangle, circle or polygon, got {shown(kind)}{where}")
        if set(shape) - {"type"} != keys:
            given = sorted(map(str, shape))  # YAML keys may be numbers or booleans
            raise MapError(f"{field} ({kind}) needs exactly the keys {sorted(keys)}, got {given}{where}")
        if kind == "rectangle":
            lo = _finite_vector(shape["min"], 2, f"{field}.min", where)
            hi = _finite_vector(shape["max"], 2, f"{field}.max", where)
            if hi[0] <= lo[0] or hi[1] <= lo[1]:
                raise MapError(f"{field} (rectangle) needs max > min on both axes, got {lo} and {hi}{where}")
            fields[f"rectangles[{len(rects)}]"] = field
            rects.append(lo + hi)
        elif kind == "circle":
            centre = _finite_vector(shape["center"], 2, f"{field}.center", where)
            fields[f"circles[{len(circles)}]"] = field
            circles.append(centre + (_finite_number(shape["radius"], f"{field}.radius", where, positive=True),))
        else:
            fields[f"polygons[{len(polys)}]"] = field
            polys.append(_simple_ccw(shape["vertices"], f"{field} (polygon)", where))
    bounds = (xmin, ymin, xmax, ymax)
    return MapData.from_shapes(
        bounds, np.reshape(rects, (-1, 4)), np.reshape(circles, (-1, 3)), tuple(polys), str(path), fields
    )


def load_scen(path: PathLike) -> list[Scenario]:
    """Read a MovingAI .scen file (`version 1` header, nine tab-separated fields a line)."""
    p = file_path(path, "path", MapError)
    where = f" in {p}"
    lines = _read_lines(p, "utf-8")
    if not lines or not re.fullmatch(r"version\s+1(\.0)?", lines[0].strip()):
        raise MapError(f"first line must be 'version 1', got {shown(lines[0] if lines else '')}{where}")
    scenarios = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        fields = line.rstrip("\r\n").split("\t")
        if len(fields) != 9:
            fields = line.split()  # some generators separate with spaces
        if len(fields) != 9:
            raise MapError(f"line {number} must have 9 fields, got {len(fields)}: {shown(line)}{where}")
        try:
            bucket, width, height, sx, sy, gx, gy = (int(fields[i]) for i in (0, 2, 3, 4, 5, 6, 7))
            optimal = float(fields[8])
        except ValueError:
            raise MapError(f"line {number} has a non-numeric field: {shown(line)}{where}") from None
        if not math.isfinite(optimal) or optimal < 0:
            raise MapError(
                f"optimal length must be a finite number >= 0, got {shown(fields[8])} on line {number}{where}"
            )
        for name, value, limit in (
            ("start x", sx, width),
            ("start y", sy, height),
            ("goal x", gx, width),
            ("goal y", gy, height),
        ):
            if not 0 <= value < limit:
                raise MapError(f"{name} must be in [0, {limit}), got {value} on line {number}{where}")
        scenarios.append(Scenario(bucket, fields[1], width, height, sx, sy, gx, gy, optimal))
    return scenarios


def scenario_to_world(s: Scenario, map: MapData) -> tuple[tuple[float, float], tuple[float, float]]:
    """Start and goal cell centres in world coordinates (y up) for a MovingAI scenario."""
    if map.occupancy is None:
        raise MapError(f"scenario needs a raster map, {map.source or 'the map'} is a vector scene")
    rows, cols = map.occupancy.shape
    if (s.width, s.height) != (cols, rows):
        raise MapError(
            f"scenario map size {s.width}x{s.height} does not match {map.source or 'the map'} ({cols}x{rows})"
        )
    ox, oy = map.origin
    res = map.resolution

    def centre(col: int, row: int) -> tuple[float, float]:
        return (ox + (col + 0.5) * res, oy + (rows - row - 0.5) * res)

    return centre(s.start_x, s.start_y), centre(s.goal_x, s.goal_y)

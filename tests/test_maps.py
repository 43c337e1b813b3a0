"""mtrrt.maps: every format against a small file written here, the pixel convention, and errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from mtrrt.maps import MapData, MapError, Scenario, load_map, load_scen, scenario_to_world
from mtrrt.problem import Footprint, Robot

from checker import collision_mask

# A robot that is (almost) a point: the footprint test then reads the map cell by cell.
POINT = Robot(Footprint.disk(1e-6), 0.0, 1.0, 1.0, 1.0, 1.0, 0.5)


def gray_png(path: Path, pixels: list[list[int]]) -> Path:
    Image.fromarray(np.array(pixels, dtype=np.uint8)).save(path)
    return path


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def occupied_at(m: MapData, x: float, y: float) -> bool:
    hit, out = collision_mask(m, POINT, np.array([[x, y, 0.0]]))
    assert not out[0], "the probe point must lie inside the map"
    return bool(hit[0])


# ---------------------------------------------------------------- images


def test_png_defaults_and_ros_thresholds(tmp_path: Path) -> None:
    # p = (255 - v)/255: 0 -> 1 occupied, 255 -> 0 free, 128 -> 0.498 unknown, 200 -> 0.216 unknown,
    # 210 -> 0.176 free, 80 -> 0.686 occupied.
    m = load_map(gray_png(tmp_path / "a.png", [[0, 255, 128], [200, 210, 80]]))
    assert m.occupancy.tolist() == [[True, False, True], [True, False, True]]
    assert (m.width, m.height, m.resolution, m.origin) == (3.0, 2.0, 1.0, (0.0, 0.0))
    assert m.rectangles.shape == (0, 4) and m.circles.shape == (0, 3) and m.polygons == ()
    assert "0.65" in m.rule and "0.196" in m.rule and "obstacle" in m.rule
    assert m.source == str(tmp_path / "a.png")


@pytest.mark.parametrize("magic", ["P2", "P5"])
def test_pgm_plain_and_binary(tmp_path: Path, magic: str) -> None:
    values = [0, 255, 128, 210]
    body = " ".join(map(str, values)).encode() + b"\n" if magic == "P2" else bytes(values)
    path = tmp_path / f"{magic}.pgm"
    path.write_bytes(f"{magic}\n2 2\n255\n".encode() + body)
    m = load_map(path)
    assert m.occupancy.tolist() == [[True, False], [True, False]]


def test_colour_uses_luminance_and_ignores_alpha(tmp_path: Path) -> None:
    rgba = np.zeros((1, 4, 4), dtype=np.uint8)
    rgba[0, 0] = (255, 0, 0, 255)  # red: luminance 76, p = 0.70 -> occupied
    rgba[0, 1] = (0, 255, 0, 255)  # green: luminance 150, p = 0.41 -> unknown -> obstacle
    rgba[0, 2] = (255, 255, 0, 255)  # yellow: luminance 226 -> free (the RGB mean 170 would be unknown)
    rgba[0, 3] = (255, 255, 255, 0)  # fully transparent white: alpha ignored -> free
    Image.fromarray(rgba).save(tmp_path / "c.png")
    assert load_map(tmp_path / "c.png").occupancy.tolist() == [[True, True, False, False]]
    Image.fromarray(np.full((1, 2, 3), 255, dtype=np.uint8)).save(tmp_path / "c.bmp")
    assert load_map(tmp_path / "c.bmp").occupancy.tolist() == [[False, False]]


def test_sixteen_bit_png_scales_by_65535(tmp_path: Path) -> None:
    Image.fromarray(np.array([[0, 65535, 30000]], dtype=np.uint16)).save(tmp_path / "d.png")
    assert load_map(tmp_path / "d.png").occupancy.tolist() == [[True, False, True]]


def test_pixel_convention_plain_image(tmp_path: Path) -> None:
    h, w, r, c = 5, 7, 1, 4
    pixels = np.full((h, w), 255, dtype=np.uint8)
    pixels[r, c] = 0
    m = load_map(gray_png(tmp_path / "one.png", pixels.tolist()))
    assert np.argwhere(m.occupancy).tolist() == [[r, c]]
    # covers exactly x in [c, c+1), y in [H-1-r, H-r)
    y0 = h - 1 - r
    assert occupied_at(m, c + 0.5, y0 + 0.5)
    assert occupied_at(m, c + 0.01, y0 + 0.99)
    for x, y in ((c - 0.01, y0 + 0.5), (c + 1.01, y0 + 0.5), (c + 0.5, y0 - 0.01), (c + 0.5, y0 + 1.01)):
        assert not occupied_at(m, x, y), (x, y)


# ---------------------------------------------------------------- ROS YAML


def ros_yaml(tmp_path: Path, pixels: list[list[int]], **keys: object) -> Path:
    gray_png(tmp_path / "img.png", pixels)
    fields = {"image": "img.png", "resolution": 0.5, "origin": [-2.0, 3.0, 0.0], **keys}
    return write(tmp_path / "map.yaml", "\n".join(f"{k}: {json.dumps(v)}" for k, v in fields.items()))


def test_ros_yaml_origin_resolution_and_pixel_convention(tmp_path: Path) -> None:
    pixels = np.full((4, 6), 255, dtype=np.uint8)
    pixels[0, 5] = 0  # top-right pixel
    m = load_map(ros_yaml(tmp_path, pixels.tolist()))
    assert (m.width, m.height, m.resolution, m.origin) == (3.0, 2.0, 0.5, (-2.0, 3.0))
    assert m.bounds == (-2.0, 3.0, 1.0, 5.0)
    assert m.source == str(tmp_path / "map.yaml")
    # column 5, row 0 of a 4-row image: x in [-2 + 2.5, -2 + 3), y in [3 + 1.5, 3 + 2)
    assert occupied_at(m, 0.75, 4.75)
    for x, y in ((0.49, 4.75), (0.75, 4.49), (0.49, 4.51)):
        assert not occupied_at(m, x, y), (x, y)


def test_ros_yaml_thresholds_negate_and_unknown(tmp_path: Path) -> None:
    # p = (255 - v)/255 -> 0: 1.0, 100: 0.61, 180: 0.29, 255: 0
    row = [[0, 100, 180, 255]]
    m = load_map(ros_yaml(tmp_path, row, occupied_thresh=0.5, free_thresh=0.3))
    assert m.occupancy.tolist() == [[True, True, False, False]]
    m = load_map(ros_yaml(tmp_path, row, occupied_thresh=0.65, free_thresh=0.25))
    assert m.occupancy.tolist() == [[True, True, True, False]]  # 100 and 180 unknown -> obstacle
    m = load_map(ros_yaml(tmp_path, row, occupied_thresh=0.65, free_thresh=0.25, unknown="free"))
    assert m.occupancy.tolist() == [[True, False, False, False]]
    assert "unknown -> free" in m.rule
    # negate: p = v/255 -> 0: 0, 100: 0.39, 180: 0.71, 255: 1
    m = load_map(ros_yaml(tmp_path, row, negate=1, occupied_thresh=0.65, free_thresh=0.25, unknown="free"))
    assert m.occupancy.tolist() == [[False, False, True, True]]
    m = load_map(ros_yaml(tmp_path, row, negate=1, mode="scale", occupied_thresh=0.65, free_thresh=0.25))
    assert m.occupancy.tolist() == [[False, True, True, True]]


def test_ros_yaml_raw_mode(tmp_path: Path) -> None:
    # raw: value is the occupancy percent (255 = unknown); p = value/100
    m = load_map(ros_yaml(tmp_path, [[0, 10, 50, 100, 255]], mode="raw", occupied_thresh=0.65, free_thresh=0.2))
    assert m.occupancy.tolist() == [[False, False, True, True, True]]


def test_ros_yaml_defaults_and_yaml12_floats(tmp_path: Path) -> None:
    gray_png(tmp_path / "img.png", [[0, 255]])
    m = load_map(write(tmp_path / "m.yaml", "image: img.png\nresolution: 5e-2\norigin: [1, 2]\n"))
    assert m.resolution == 0.05 and m.origin == (1.0, 2.0)
    assert m.occupancy.tolist() == [[True, False]]


# ---------------------------------------------------------------- MovingAI


MOVINGAI = "type octile\nheight 3\nwidth 4\nmap\n@.GS\n.TWO\n....\n"


def test_movingai_map(tmp_path: Path) -> None:
    m = load_map(write(tmp_path / "x.map", MOVINGAI))
    assert m.occupancy.tolist() == [
        [True, False, False, False],
        [False, True, True, True],
        [False, False, False, False],
    ]
    assert (m.width, m.height, m.resolution, m.origin) == (4.0, 3.0, 1.0, (0.0, 0.0))
    # file row 0 is the top line: '@' at column 0 covers y in [2, 3)
    assert occupied_at(m, 0.5, 2.5) and not occupied_at(m, 0.5, 1.5)


def test_movingai_scen_and_world_coordinates(tmp_path: Path) -> None:
    m = load_map(write(tmp_path / "x.map", MOVINGAI))
    scen = write(
        tmp_path / "x.map.scen",
        "version 1\n0\tx.map\t4\t3\t1\t2\t3\t0\t3.82842712\n\n1\tx.map\t4\t3\t0\t2\t2\t0\t2.5\n",
    )
    scenarios = load_scen(scen)
    assert scenarios[0] == Scenario(0, "x.map", 4, 3, 1, 2, 3, 0, 3.82842712)
    assert len(scenarios) == 2
    start, goal = scenario_to_world(scenarios[0], m)
    assert start == (1.5, 0.5)  # column 1, bottom row
    assert goal == (3.5, 2.5)  # column 3, top row
    assert not occupied_at(m, *start) and not occupied_at(m, *goal)


def test_scenario_size_must_match_map(tmp_path: Path) -> None:
    m = load_map(write(tmp_path / "x.map", MOVINGAI))
    with pytest.raises(MapError, match="does not match"):
        scenario_to_world(Scenario(0, "x.map", 5, 3, 0, 0, 1, 1, 1.0), m)


# ---------------------------------------------------------------- vector scenes

VECTOR = {
    "bounds": [-10, -5, 30, 25],
    "shapes": [
        {"type": "rectangle", "min": [0, 0], "max": [2, 3]},
        {"type": "circle", "center": [10, 10], "radius": 2.5},
        {"type": "polygon", "vertices": [[20, 0], [20, 4], [24, 0]]},  # clockwise on purpose
    ],
}


def check_vector(m: MapData) -> None:
    assert m.occupancy is None
    assert (m.origin, m.width, m.height, m.resolution) == ((-10.0, -5.0), 40.0, 30.0, 1.0)
    assert m.rectangles.tolist() == [[0.0, 0.0, 2.0, 3.0]]
    assert m.circles.tolist() == [[10.0, 10.0, 2.5]]
    (poly,) = m.polygons
    area2 = np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    assert area2 > 0, "polygons are stored counter-clockwise"
    assert sorted(map(tuple, poly.tolist())) == [(20.0, 0.0), (20.0, 4.0), (24.0, 0.0)]
    assert occupied_at(m, 1, 1) and occupied_at(m, 11, 11) and occupied_at(m, 21, 1)
    assert not occupied_at(m, 3, 1) and not occupied_at(m, 12, 12) and not occupied_at(m, 22.5, 2.5)


def test_vector_yaml(tmp_path: Path) -> None:
    import yaml

    check_vector(load_map(write(tmp_path / "scene.yaml", yaml.safe_dump(VECTOR))))


def test_vector_json(tmp_path: Path) -> None:
    check_vector(load_map(write(tmp_path / "scene.json", json.dumps(VECTOR))))


def test_to_json_dict_and_read_only(tmp_path: Path) -> None:
    m = load_map(write(tmp_path / "x.map", MOVINGAI))
    d = m.to_json_dict()
    assert set(d) == {"source", "width", "height", "resolution", "origin", "rule"}
    assert d["origin"] == [0.0, 0.0] and d["width"] == 4.0 and "MovingAI" in d["rule"]
    json.dumps(d)
    with pytest.raises(ValueError):
        m.occupancy[0, 0] = False


# ---------------------------------------------------------------- errors


def _ros(tmp_path: Path, text: str) -> Path:
    gray_png(tmp_path / "img.png", [[0, 255]])
    return write(tmp_path / "bad.yaml", text)


ROS_BASE = "image: img.png\nresolution: 1.0\norigin: [0, 0, 0]\n"

ERROR_CASES = {
    "resolution": (
        "bad.yaml",
        "image: img.png\nresolution: -1\norigin: [0, 0, 0]\n",
        "resolution must be a finite number > 0, got -1 in ",
    ),
    "resolution_nan": ("bad.yaml", "image: img.png\nresolution: .nan\norigin: [0, 0, 0]\n", "resolution"),
    "origin_inf": ("bad.yaml", "image: img.png\nresolution: 1\norigin: [0, .inf, 0]\n", "origin"),
    "origin_yaw": ("bad.yaml", "image: img.png\nresolution: 1\norigin: [0, 0, 0.5]\n", "rotated"),
    "origin_shape": ("bad.yaml", "image: img.png\nresolution: 1\norigin: 3\n", "origin"),
    "negate": ("bad.yaml", ROS_BASE + "negate: 2\n", "negate must be 0 or 1, got 2"),
    "occupied_thresh": ("bad.yaml", ROS_BASE + "occupied_thresh: 1.5\n", "occupied_thresh"),
    "free_thresh": ("bad.yaml", ROS_BASE + "free_thresh: 0.9\noccupied_thresh: 0.5\n", "free_thresh"),
    "mode": ("bad.yaml", ROS_BASE + "mode: fancy\n", "mode must be trinary, scale or raw, got 'fancy'"),
    "unknown_option": ("bad.yaml", ROS_BASE + "unknown: maybe\n", "unknown must be obstacle or free"),
    "unknown_key": ("bad.yaml", ROS_BASE + "resolutoin: 1\n", "unknown key 'resolutoin'"),
    "missing_key": ("bad.yaml", "image: img.png\norigin: [0, 0, 0]\n", "missing required key 'resolution'"),
    "missing_image": ("bad.yaml", "image: nope.png\nresolution: 1\norigin: [0, 0, 0]\n", "nope.png"),
    "yaml_syntax": ("bad.yaml", "image: [unclosed\n", "invalid YAML"),
    "neither": ("bad.yaml", "foo: 1\n", "needs 'image:'"),
    "problem_file": ("bad.yaml", "map: x.png\nstart: [0, 0, 0]\n", "load_problem"),
    "extension": ("bad.tiff", "", "unknown map extension '.tiff'"),
    "corrupt_png": ("bad.png", "not a png", "cannot read image"),
    "mai_type": ("bad.map", "type hex\nheight 1\nwidth 1\nmap\n.\n", "type must be 'octile', got 'hex'"),
    "mai_header": ("bad.map", "type octile\nwidth 1\nmap\n.\n", "header line 3"),
    "mai_height": ("bad.map", "type octile\nheight x\nwidth 1\nmap\n.\n", "height must be a non-negative integer"),
    "mai_rows": ("bad.map", "type octile\nheight 2\nwidth 1\nmap\n.\n", "has 1 rows, header says height 2"),
    "mai_row_length": ("bad.map", "type octile\nheight 2\nwidth 2\nmap\n..\n...\n", "row 1 has length 3"),
    "mai_char": (
        "bad.map",
        "type octile\nheight 1\nwidth 3\nmap\n.x.\n",
        "unknown MovingAI character 'x' at row 0, column 1",
    ),
    "mai_empty": ("bad.map", "type octile\nheight 0\nwidth 3\nmap\n", "empty map"),
    "vec_bounds": ("bad.yaml", "bounds: [0, 0, 0, 5]\nshapes: []\n", "empty map"),
    "vec_bounds_nan": ("bad.json", '{"bounds": [0, 0, NaN, 5], "shapes": []}', "bounds must be a list of 4 finite"),
    "vec_type": ("bad.yaml", "bounds: [0, 0, 5, 5]\nshapes: [{type: star}]\n", "shapes[0].type"),
    "vec_rect": (
        "bad.yaml",
        "bounds: [0, 0, 5, 5]\nshapes: [{type: rectangle, min: [2, 2], max: [1, 3]}]\n",
        "shapes[0] (rectangle) needs max > min",
    ),
    "vec_circle": (
        "bad.yaml",
        "bounds: [0, 0, 5, 5]\nshapes: [{type: circle, center: [1, 1], radius: 0}]\n",
        "shapes[0].radius must be a finite number > 0, got 0",
    ),
    "vec_keys": (
        "bad.yaml",
        "bounds: [0, 0, 5, 5]\nshapes: [{type: circle, center: [1, 1]}]\n",
        "needs exactly the keys",
    ),
    "vec_self_intersecting": (
        "bad.yaml",
        (
            "bounds: [0, 0, 5, 5]\nshapes:\n- {type: circle, center: [1, 1], radius: 1}\n"
            "- {type: polygon, vertices: [[0, 0], [4, 4], [4, 0], [0, 4]]}\n"
        ),
        "shapes[1] (polygon) is not a simple polygon (self-intersecting",
    ),
    "vec_degenerate": (
        "bad.yaml",
        "bounds: [0, 0, 5, 5]\nshapes: [{type: polygon, vertices: [[0, 0], [1, 1], [2, 2]]}]\n",
        "shapes[0] (polygon) is degenerate",
    ),
    "vec_pentagram": (
        "bad.yaml",
        (
            "bounds: [-5, -5, 5, 5]\nshapes: [{type: polygon, vertices: "
            "[[0, 1], [0.588, -0.809], [-0.951, 0.309], [0.951, 0.309], [-0.588, -0.809]]}]\n"
        ),
        "self-intersecting",
    ),
    "vec_few": (
        "bad.yaml",
        "bounds: [0, 0, 5, 5]\nshapes: [{type: polygon, vertices: [[0, 0], [1, 1]]}]\n",
        "vertices must be a list of >= 3",
    ),
}


@pytest.mark.parametrize("case", sorted(ERROR_CASES))
def test_map_errors_name_the_file_and_field(tmp_path: Path, case: str) -> None:
    name, text, expected = ERROR_CASES[case]
    path = _ros(tmp_path, text) if name == "bad.yaml" else write(tmp_path / name, text)
    with pytest.raises(MapError) as info:
        load_map(path)
    assert expected in str(info.value)
    assert str(path) in str(info.value)
    assert isinstance(info.value, ValueError)


def test_missing_file(tmp_path: Path) -> None:
    for name in ("none.png", "none.yaml", "none.map", "none.json"):
        with pytest.raises(MapError, match="not found"):
            load_map(tmp_path / name)


def test_truncated_pgm(tmp_path: Path) -> None:
    path = tmp_path / "t.pgm"
    path.write_bytes(b"P5\n30 30\n255\n" + bytes(10))
    with pytest.raises(MapError, match="cannot read image"):
        load_map(path)


SCEN_ERRORS = {
    "header": ("version 2\n", "first line must be 'version 1'"),
    "fields": ("version 1\n0\tx.map\t4\t3\t1\t2\n", "line 2 must have 9 fields, got 6"),
    "number": ("version 1\n0\tx.map\t4\t3\ta\t2\t3\t0\t1.0\n", "line 2 has a non-numeric field"),
    "range": ("version 1\n0\tx.map\t4\t3\t4\t2\t3\t0\t1.0\n", "start x must be in [0, 4), got 4 on line 2"),
    "optimal": ("version 1\n0\tx.map\t4\t3\t1\t2\t3\t0\tnan\n", "optimal length"),
}


@pytest.mark.parametrize("case", sorted(SCEN_ERRORS))
def test_scen_errors(tmp_path: Path, case: str) -> None:
    text, expected = SCEN_ERRORS[case]
    path = write(tmp_path / "x.scen", text)
    with pytest.raises(MapError) as info:
        load_scen(path)
    assert expected in str(info.value) and str(path) in str(info.value)


def test_mapdata_validates_in_memory() -> None:
    with pytest.raises(MapError, match="polygons\\[0\\] is not a simple polygon"):
        MapData.from_shapes((0, 0, 5, 5), polygons=([[0, 0], [4, 4], [4, 0], [0, 4]],))
    # A non-convex simple polygon is kept as it is (the core keeps its outline), never hulled.
    arrow = MapData.from_shapes((0, 0, 5, 5), polygons=([[0, 0], [4, 0], [1, 1], [0, 4]],))
    assert arrow.polygons[0].tolist() == [[0, 0], [4, 0], [1, 1], [0, 4]]
    with pytest.raises(MapError, match="circles"):
        MapData.from_shapes((0, 0, 5, 5), circles=[[1, 1, -1]])
    with pytest.raises(MapError, match="empty map"):
        MapData.from_occupancy(np.zeros((0, 3), dtype=bool))
    with pytest.raises(MapError, match="width x height must be cols x rows"):
        MapData("", 1.0, (0, 0), 4.0, 2.0, np.zeros((2, 3), dtype=bool), np.empty((0, 4)), np.empty((0, 3)), (), "")
    m = MapData.from_occupancy(np.zeros((2, 3), dtype=bool), resolution=0.5, origin=(1, 1))
    assert (m.width, m.height, m.bounds) == (1.5, 1.0, (1.0, 1.0, 2.5, 2.0))


@pytest.mark.parametrize("name", ["deep.yaml", "deep.json"])
def test_deeply_nested_maps_are_map_errors(tmp_path: Path, name: str) -> None:
    path = write(tmp_path / name, '{"bounds": ' + "[" * 100_000 + "]" * 100_000 + ', "shapes": []}')
    with pytest.raises(MapError, match="nested deeper than 100 levels") as info:
        load_map(path)
    assert str(path) in str(info.value)


def test_a_map_may_nest_as_deep_as_its_polygons_need(tmp_path: Path) -> None:
    scene = {"bounds": [0, 0, 5, 5], "shapes": [{"type": "polygon", "vertices": [[0, 0], [1, 0], [0, 1]]}]}
    assert len(load_map(write(tmp_path / "ok.json", json.dumps(scene))).polygons) == 1


def test_a_shape_the_core_refuses_is_named_as_the_file_names_it(tmp_path: Path) -> None:
    from mtrrt.planning import native_world

    scene = {
        "bounds": [0, 0, 100, 100],
        "shapes": [
            {"type": "rectangle", "min": [1, 1], "max": [2, 2]},
            {"type": "circle", "center": [50, 50], "radius": 1e200},
        ],
    }
    path = write(tmp_path / "scene.json", json.dumps(scene))
    with pytest.raises(MapError, match=r"^shapes\[1\] must be \[cx, cy, r\]") as info:
        native_world(load_map(path))
    assert "circles[" not in str(info.value) and str(path) in str(info.value)


@pytest.mark.parametrize(
    "text",
    [
        "bounds: [0, 0, 1, 1]\nshapes:\n  - {type: circle, no}",  # a YAML key that is a boolean
        "bounds: [0, 0, 1, 1]\n1: x",  # a top-level key that is a number
    ],
)
def test_keys_that_are_not_strings_are_named_in_a_map_error(tmp_path: Path, text: str) -> None:
    path = tmp_path / "odd.yaml"
    path.write_text(text)
    with pytest.raises(MapError, match="False|'1'|1"):
        load_map(path)

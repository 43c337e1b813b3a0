"""Suite files: parsing, path resolution, seeds and the job order."""

from __future__ import annotations

from pathlib import Path

import pytest

import mtrrt
from mtrrt.bench.runner import derive_seed, jobs
from mtrrt.bench.suite import SuiteError, load_suite, parse_suite

import bench_fake

REPO = Path(__file__).resolve().parents[1]


def test_suite_resolves_maps_against_the_repository(tmp_path: Path) -> None:
    path = bench_fake.make_suite(tmp_path, runs=3)
    suite = load_suite(path)
    assert suite.name == "tiny"
    assert [m.name for m in suite.maps] == ["open", "wall"]
    # "maps/open.png" is relative to the parent of benches/
    assert suite.maps[0].path == (tmp_path / "maps" / "open.png").resolve()
    assert [p.label for p in suite.planners] == ["rrt", "b2u-rrt", "mt-rrt"]
    assert suite.planners[0].params == {"time_limit": 1.0, "max_iterations": 1500}
    assert suite.reference == "rrt"


def test_paper_suite_is_the_papers_experiment() -> None:
    suite = parse_suite(
        (REPO / "benches" / "paper.yaml").read_text(), REPO / "benches" / "paper.yaml", check_maps=False
    )
    assert suite.name == "paper" and suite.runs == 50
    assert [m.name for m in suite.maps] == ["room", "clutter", "maze"]
    labels = [p.label for p in suite.ours]
    assert labels[:3] == ["rrt", "b2u-rrt", "mt-rrt"]
    # ... and the paper-literal readings beside the tuned ones, so Fig. 3 shows both.
    assert {"rrt-paper", "b2u-rrt-paper", "mt-rrt-paper"} <= set(labels)
    # Each paper reading is the planner's paper preset, every departure at the paper's value.
    for reading in (p for p in suite.ours if p.label.endswith("-paper")):
        assert reading.preset == "paper" and reading.planner == reading.label.removesuffix("-paper")
        values = mtrrt.default_parameters(reading.planner, preset="paper")
        assert values["extend_steps"] == 1 and values["sight_filter"] == "off", reading.label
    paper = mtrrt.default_parameters("mt-rrt", preset="paper")
    assert (paper["guidance"], paper["contact"], paper["goal_tree"]) == ("gmm", "distance", "off")
    assert {p.label for p in suite.peers} >= {"control_RRT", "control_KPIECE1"}
    assert all("max_iterations" not in p.params for p in suite.peers)
    assert suite.maps[2].path == (REPO / "maps" / "maze.png").resolve()


def test_per_planner_params_and_labels(tmp_path: Path) -> None:
    bench_fake.make_suite(tmp_path)
    text = """
maps: [maps/open.png]
planners: [rrt, {planner: mt-rrt, label: mt-fast, params: {max_iterations: 10}}]
params: {time_limit: 2.0, max_iterations: 100}
planner_params: {rrt: {max_iterations: 50}}
"""
    suite = parse_suite(text, tmp_path / "benches" / "x.yaml")
    assert suite.planners[0].params == {"time_limit": 2.0, "max_iterations": 50}
    assert suite.planners[1].label == "mt-fast" and suite.planners[1].planner == "mt-rrt"
    assert suite.planners[1].params == {"time_limit": 2.0, "max_iterations": 10}


@pytest.mark.parametrize(
    "text, field",
    [
        ("maps: []", "maps"),
        ("maps: [nowhere.png]", "maps[0]"),
        ("maps: [maps/open.png]\nruns: 0", "runs"),
        ("maps: [maps/open.png]\nbogus: 1", "bogus"),
        ("maps: [maps/open.png]\nreference: nope", "reference"),
        ("maps: [maps/open.png]\npeers: {planners: [control_SST]}", "peers.planners[0]"),
        ("maps: [maps/open.png]\nplanners: [{planner: rrt, label: 'a b'}]", "label"),
        ("maps: [maps/open.png]\nparams: &p {time_limit: 1}\nplanner_params: {rrt: *p}", "alias"),
        ("maps: [maps/open.png]\nplanner_params: {prm: {time_limit: 1}}", "planner_params.prm: 'prm' is not one"),
        ("maps: [maps/open.png]\ndescription: " + "[" * 20_000 + "]" * 20_000, "nested deeper"),
    ],
)
def test_bad_suites_name_the_field(tmp_path: Path, text: str, field: str) -> None:
    bench_fake.make_suite(tmp_path)
    with pytest.raises(SuiteError, match=field.replace("[", r"\[").replace("]", r"\]")):
        parse_suite(text, tmp_path / "benches" / "x.yaml")


def test_seeds_depend_on_the_run_identity_only(tmp_path: Path) -> None:
    suite = load_suite(bench_fake.make_suite(tmp_path, runs=3))
    js = jobs(suite)
    assert len(js) == 2 * 3 * 3
    assert len({j.seed for j in js}) == len(js)  # all different
    # the order: run index, then map, then planner
    assert [(j.run, j.map, j.planner) for j in js[:4]] == [
        (0, "open", "rrt"),
        (0, "open", "b2u-rrt"),
        (0, "open", "mt-rrt"),
        (0, "wall", "rrt"),
    ]
    # more runs append jobs without changing the seeds of the others
    more = {j.key: j.seed for j in jobs(suite.with_runs(5))}
    assert all(more[j.key] == j.seed for j in js)
    assert derive_seed("tiny", 3, "maps/open.png", "rrt", 0) == js[0].seed
    assert derive_seed("tiny", 4, "maps/open.png", "rrt", 0) != js[0].seed

"""Benchmark suites: which maps, planners, runs and budgets a bench covers.

A suite is a YAML file, usually under ``benches/`` (``benches/paper.yaml`` is the
paper's experiment, Section V)::

    name: paper                 # optional, default: the file's stem
    description: free text
    seed: 0                     # base seed, mixed into every run's seed
    runs: 50                    # runs per map and planner
    reference: rrt              # the planner the statistics are normalized to
    maps: [maps/room.png, maps/clutter.png, maps/maze.png]
    planners: [rrt, b2u-rrt, mt-rrt]
    params: {time_limit: 30.0, max_iterations: 200000}   # every planner
    planner_params: {mt-rrt: {...}}                       # per planner, optional
    peers:                      # optional, needs the `peers` extra (OMPL)
      planners: [control_RRT, control_KPIECE1]
      runs: 10
      params: {time_limit: 60.0}

A map entry is a path (or ``{path: ..., name: ...}``); a planner entry is a name
(or ``{planner: mt-rrt, label: mt-rrt-k8, params: {...}}`` to bench one planner
under several settings). Relative map paths resolve against the suite file's
directory, else against its parent (the repository root for suites in
``benches/``).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mtrrt import _core
from mtrrt.documents import DocumentError, parse_yaml
from mtrrt.errors import shown

__all__ = [
    "DEFAULT_SUITE",
    "MapSpec",
    "PlannerSpec",
    "Suite",
    "SuiteError",
    "find_suite",
    "load_suite",
    "parse_suite",
]

DEFAULT_SUITE = "paper"
# The paper's three, the default planner list of a suite; any registered planner may be named.
PAPER_PLANNERS = ("rrt", "b2u-rrt", "mt-rrt")
_NAME_RE = re.compile(r"^[A-Za-z0-9_.+-]+$")


class SuiteError(ValueError):
    """A suite file is missing or malformed; the message names the field."""


@dataclass(frozen=True)
class MapSpec:
    """One map (one OMPL *experiment*) of a suite."""

    name: str  # short name, e.g. "room"
    key: str  # the entry as written in the suite (stable across machines)
    path: Path  # resolved absolute path handed to ``load_problem``


@dataclass(frozen=True)
class PlannerSpec:
    """One planner configuration of a suite (one OMPL *planner config*)."""

    label: str  # name in the database and tables, e.g. "mt-rrt"
    planner: str  # planner passed to ``mtrrt.plan`` (or the OMPL peer name)
    params: Mapping[str, Any] = field(default_factory=dict)
    peer: bool = False  # an OMPL peer rather than one of ours
    runs: int = 50
    preset: str = "default"  # the planner's starting values (ours only): default or paper


@dataclass(frozen=True)
class Suite:
    name: str
    description: str
    source: Path | None
    seed: int
    runs: int
    reference: str
    maps: tuple[MapSpec, ...]
    planners: tuple[PlannerSpec, ...]  # ours, then the peers
    text: str  # the YAML as read, stored in the database's `setup`

    @property
    def ours(self) -> tuple[PlannerSpec, ...]:
        return tuple(p for p in self.planners if not p.peer)

    @property
    def peers(self) -> tuple[PlannerSpec, ...]:
        return tuple(p for p in self.planners if p.peer)

    def with_runs(self, runs: int) -> Suite:
        """The suite with ``runs`` runs for ours; peers keep min(their runs, ``runs``)."""
        if runs < 1:
            raise SuiteError(f"runs must be >= 1, got {runs}")
        planners = tuple(_replace(p, runs=min(p.runs, runs) if p.peer else runs) for p in self.planners)
        return _replace(self, runs=runs, planners=planners)

    def with_params(self, **params: Any) -> Suite:
        """The suite with ``params`` (e.g. time_limit) overriding every planner's."""
        params = {k: v for k, v in params.items() if v is not None}
        if not params:
            return self
        planners = tuple(_replace(p, params={**p.params, **params}) for p in self.planners)
        return _replace(self, planners=planners)

    def without_peers(self) -> Suite:
        return _replace(self, planners=self.ours)


def _replace(obj: Any, **changes: Any) -> Any:
    import dataclasses

    return dataclasses.replace(obj, **changes)


def _package_data_dirs() -> list[Path]:
    """Where suites can live besides the working directory: the repository (for a
    source checkout or editable install) and data shipped inside the package."""
    here = Path(__file__).resolve()
    dirs = [here.parents[3] / "benches"]  # <repo>/python/mtrrt/bench/suite.py
    dirs.append(here.parents[1] / "data" / "benches")  # mtrrt/data/benches in a wheel
    return dirs


def find_suite(spec: str | Path | None) -> Path:
    """Resolve a suite argument: a YAML path, or a name looked up as
    ``./NAME.yaml``, ``./benches/NAME.yaml``, the repository's ``benches/``, then
    ``mtrrt/data/benches/`` inside the installed package."""
    spec = DEFAULT_SUITE if spec is None else spec
    path = Path(spec)
    if path.suffix in (".yaml", ".yml") and _exists(path) and path.is_file():
        return path.resolve()
    name = path.name if path.suffix not in (".yaml", ".yml") else path.stem
    candidates = [Path.cwd() / f"{name}.yaml", Path.cwd() / "benches" / f"{name}.yaml"]
    candidates += [d / f"{name}.yaml" for d in _package_data_dirs()]
    for candidate in candidates:
        if _exists(candidate) and candidate.is_file():
            return candidate.resolve()
    tried = ", ".join(str(c) for c in [path, *candidates])
    raise SuiteError(f"suite {shown(str(spec))} not found (tried {tried})")


def load_suite(spec: str | Path | None = None) -> Suite:
    """Load a suite by path or name (see :func:`find_suite`)."""
    path = find_suite(spec)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise SuiteError(f"cannot read {path}: {exc}") from None
    try:
        return parse_suite(text, source=path)
    except SuiteError as exc:
        message = str(exc)
        raise SuiteError(message if str(path) in message else f"{message} (in {path})") from None


def _exists(path: Path) -> bool:
    """Path.exists() that answers False for a name the OS cannot look up (too long, NUL)."""
    try:
        return path.exists()
    except (OSError, ValueError):
        return False


def _resolve_map(entry: str, source: Path | None) -> Path:
    try:
        return _resolve_map_path(entry, source)
    except (OSError, ValueError, RuntimeError) as exc:  # a NUL byte, ~nosuchuser, a loop
        raise SuiteError(f"map {shown(entry)} is not a usable path: {exc}") from None


def _resolve_map_path(entry: str, source: Path | None) -> Path:
    p = Path(entry).expanduser()
    if p.is_absolute():
        return p
    if source is None:
        return (Path.cwd() / p).resolve()
    base = source.parent
    for root in (base, base.parent):
        if _exists(root / p):
            return (root / p).resolve()
    return (base / p).resolve()  # reported missing below


def _check_params(where: str, params: Any) -> dict[str, Any]:
    if params is None:
        return {}
    if not isinstance(params, Mapping):
        raise SuiteError(f"{where} must be a mapping of parameter names to values, got {shown(params)}")
    out: dict[str, Any] = {}
    for k, v in params.items():
        if not isinstance(k, str):
            raise SuiteError(f"{where}: parameter name {shown(k)} is not a string")
        if not isinstance(v, (int, float, str, bool)):
            raise SuiteError(f"{where}.{k} must be a number, string or bool, got {shown(v)}")
        out[k] = v
    return out


def _check_int(where: str, value: Any, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise SuiteError(f"{where} must be an integer >= {minimum}, got {shown(value)}")
    return value


def _check_name(where: str, name: Any) -> str:
    if not isinstance(name, str) or not _NAME_RE.match(name):
        raise SuiteError(f"{where} must be a name of letters, digits and _ . + - (no spaces), got {shown(name)}")
    return name


# The top-level fields a suite may have; any other is a typo, reported rather than ignored.
SUITE_FIELDS = frozenset(
    {
        "name",
        "description",
        "seed",
        "runs",
        "reference",
        "maps",
        "planners",
        "params",
        "planner_params",
        "peers",
    }
)


def parse_suite(text: str, source: Path | None = None, *, check_maps: bool = True) -> Suite:
    """Parse suite YAML ``text``; ``source`` is the file it came from (for paths)."""
    doc = _load_document(text, source)
    name = _check_name("name", doc.get("name", source.stem if source else "suite"))
    seed = _check_int("seed", doc.get("seed", 0), 0)
    runs = _check_int("runs", doc.get("runs", 50), 1)
    common = _check_params("params", doc.get("params"))
    per_planner = doc.get("planner_params") or {}
    if not isinstance(per_planner, Mapping):
        raise SuiteError("planner_params must map planner labels to parameter mappings")
    maps = _parse_maps(doc.get("maps"), source, check_maps)
    planners = _parse_planners(doc.get("planners", list(PAPER_PLANNERS)), common, per_planner, runs)
    labels = [p.label for p in planners]
    stray = [key for key in per_planner if key not in labels]
    if stray:
        raise SuiteError(
            f"planner_params.{stray[0]}: {shown(stray[0])} is not one of the suite's planners ({', '.join(labels)})"
        )
    peers = doc.get("peers")
    if peers is not None:
        planners += _parse_peers(peers, common, runs)
    if len({p.label for p in planners}) != len(planners):
        raise SuiteError(f"planner labels must be unique: {[p.label for p in planners]}")
    return Suite(
        name=name,
        description=str(doc.get("description", "")),
        source=source,
        seed=seed,
        runs=runs,
        reference=_reference(doc, planners),
        maps=tuple(maps),
        planners=tuple(planners),
        text=text,
    )


def _load_document(text: str, source: Path | None) -> Mapping[str, Any]:
    """The suite's YAML as a mapping with only known fields (else a SuiteError)."""
    try:
        doc = parse_yaml(text)
    except DocumentError as exc:
        raise SuiteError(f"{source or 'suite'}: invalid YAML: {exc}") from None
    if not isinstance(doc, Mapping):
        raise SuiteError(f"{source or 'suite'}: a suite must be a YAML mapping")
    unknown = sorted(set(doc) - SUITE_FIELDS)
    if unknown:
        raise SuiteError(f"unknown suite field(s) {unknown}; known: {sorted(SUITE_FIELDS)}")
    return doc


def _parse_maps(raw_maps: Any, source: Path | None, check_maps: bool) -> list[MapSpec]:
    """The ``maps`` list: one spec per entry, names unique (they key the database)."""
    if not isinstance(raw_maps, list) or not raw_maps:
        raise SuiteError("maps must be a non-empty list of map or problem files")
    maps = [_parse_map(i, entry, source, check_maps) for i, entry in enumerate(raw_maps)]
    if len({m.name for m in maps}) != len(maps):
        raise SuiteError(f"map names must be unique: {[m.name for m in maps]}")
    return maps


def _parse_map(i: int, entry: Any, source: Path | None, check_maps: bool) -> MapSpec:
    """Map entry ``i``: a path or ``{path, name}``; the name defaults to the file's stem."""
    if isinstance(entry, Mapping):
        key = entry.get("path")
        mname = entry.get("name")
    else:
        key, mname = entry, None
    if not isinstance(key, str) or not key:
        raise SuiteError(f"maps[{i}] must be a path or {{path: ..., name: ...}}, got {shown(entry)}")
    path = _resolve_map(key, source)
    if check_maps and not _exists(path):
        raise SuiteError(f"maps[{i}]: {shown(key)} not found (resolved to {path})")
    if mname is None:
        mname = Path(key).name.split(".")[0]
    return MapSpec(_check_name(f"maps[{i}].name", mname), key, path)


def _parse_planners(
    raw_planners: Any, common: Mapping[str, Any], per_planner: Mapping[str, Any], runs: int
) -> list[PlannerSpec]:
    """Our planners: each entry's parameters are the suite's ``params``, overridden by its
    label's ``planner_params``, overridden by the entry's own ``params``."""
    if not isinstance(raw_planners, list) or not raw_planners:
        raise SuiteError("planners must be a non-empty list")
    planners: list[PlannerSpec] = []
    for i, entry in enumerate(raw_planners):
        preset = "default"
        if isinstance(entry, Mapping):
            planner = entry.get("planner")
            label = entry.get("label", planner)
            extra = _check_params(f"planners[{i}].params", entry.get("params"))
            preset = entry.get("preset", preset)
            unknown = sorted(set(entry) - {"planner", "label", "params", "preset"})
            if unknown:
                raise SuiteError(
                    f"planners[{i}]: unknown key {shown(unknown[0])}; allowed: planner, label, params, preset"
                )
        else:
            planner, label, extra = entry, entry, {}
        if not isinstance(planner, str):
            raise SuiteError(f"planners[{i}] must name a planner, got {shown(entry)}")
        if preset not in _core.PRESETS:
            raise SuiteError(f"planners[{i}].preset must be one of {', '.join(_core.PRESETS)}, got {shown(preset)}")
        label = _check_name(f"planners[{i}].label", label)
        params = {**common, **_check_params(f"planner_params.{label}", per_planner.get(label)), **extra}
        planners.append(PlannerSpec(label, planner, params, peer=False, runs=runs, preset=preset))
    return planners


def _parse_peers(peers: Any, common: Mapping[str, Any], runs: int) -> list[PlannerSpec]:
    """The ``peers`` section: OMPL planners, all with the same runs and parameters."""
    if not isinstance(peers, Mapping):
        raise SuiteError("peers must be a mapping with planners, runs and params")
    peer_runs = _check_int("peers.runs", peers.get("runs", runs), 1)
    peer_params = {**common, **_check_params("peers.params", peers.get("params"))}
    peer_params.pop("max_iterations", None)  # OMPL planners have no iteration budget
    from .peers import PEER_PLANNERS

    raw = peers.get("planners", list(PEER_PLANNERS))
    if not isinstance(raw, list):
        raise SuiteError("peers.planners must be a list")
    out: list[PlannerSpec] = []
    for i, p in enumerate(raw):
        if p not in PEER_PLANNERS:
            raise SuiteError(f"peers.planners[{i}]: {shown(p)} is not one of {list(PEER_PLANNERS)}")
        out.append(PlannerSpec(p, p, dict(peer_params), peer=True, runs=peer_runs))
    return out


def _reference(doc: Mapping[str, Any], planners: list[PlannerSpec]) -> str:
    """The planner the statistics are normalized to: the suite's ``reference``, else rrt
    when benched, else the first planner; it must be one of ours (peers may not run)."""
    reference = doc.get("reference", "rrt" if any(p.label == "rrt" for p in planners) else planners[0].label)
    if reference not in {p.label for p in planners if not p.peer}:
        raise SuiteError(f"reference {shown(reference)} is not one of the suite's planners")
    return reference

"""YAML and JSON documents from files we do not trust (maps, problems, suites).

Two limits keep a small file from costing much: YAML aliases are refused (eight nested
ones in 0.6 KB expand to gigabytes), and nesting deeper than `MAX_DEPTH` is refused
(Python's parsers recurse, so 10^5 brackets would exhaust the stack).
"""

from __future__ import annotations

import json
import re
from typing import Any

import yaml

__all__ = ["MAX_DEPTH", "DocumentError", "parse_json", "parse_yaml"]

# Far deeper than any map, problem or suite (a vector map's polygon vertex is 5 deep).
MAX_DEPTH = 100


class DocumentError(ValueError):
    """The text is not a document we read; the message says where in it (line, column)."""


class _Loader(yaml.SafeLoader):
    """SafeLoader without aliases, with a bounded depth, and reading `1e-3` as a float
    (YAML 1.2), as ROS's yaml-cpp does."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None, index: yaml.Node | int | None) -> yaml.Node:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            problem = f"found the alias *{event.anchor}: aliases are refused, write the value out"
            raise yaml.composer.ComposerError(None, None, problem, event.start_mark)
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"nested deeper than {MAX_DEPTH} levels", self.peek_event().start_mark
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)[eE][-+]?\d+$"),
    list("-+0123456789."),
)


def parse_yaml(text: str) -> Any:
    """The YAML document of `text`; DocumentError (one line) when it is not one we read."""
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        context = f"{exc.context}, " if exc.context else ""
        raise DocumentError(f"{context}{exc.problem}{where}") from None
    except yaml.YAMLError as exc:
        raise DocumentError(" ".join(str(exc).split())) from None


def parse_json(text: str) -> Any:
    """The JSON document of `text`, no deeper than MAX_DEPTH; DocumentError otherwise."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise DocumentError(str(exc)) from None
    except RecursionError:
        raise DocumentError(f"nested deeper than {MAX_DEPTH} levels") from None
    if _deeper_than(data, MAX_DEPTH):
        raise DocumentError(f"nested deeper than {MAX_DEPTH} levels")
    return data


def _deeper_than(data: Any, limit: int) -> bool:
    """Whether lists and mappings nest more than `limit` deep (iterative: no recursion)."""
    stack = [(data, 1)]
    while stack:
        value, depth = stack.pop()
        if depth > limit:  # a scalar counts as a level, as in the YAML loader
            return True
        if isinstance(value, dict):
            children: Any = value.values()
        elif isinstance(value, list):
            children = value
        else:
            continue
        stack.extend((child, depth + 1) for child in children)
    return False

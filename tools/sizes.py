"""Files and functions over the house limits (800 lines a file, 80 a function), Rust and
Python, tests included:

    python tools/sizes.py            # the offenders, longest first; exit 1 if any
    python tools/sizes.py --all      # every file and function over half the limits

A Rust function runs from its `fn` line to the brace that closes its body; a Python one
is its `def` (with decorators) to its last line.
"""

from __future__ import annotations

import argparse
import ast
import re
import subprocess
import sys
from pathlib import Path

FILE_LIMIT = 800
FUNCTION_LIMIT = 80
ROOT = Path(
    subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True, text=True, check=True).stdout.strip()
)
_RUST_FN = re.compile(r"^\s*(pub(\([a-z]+\))?\s+)?(const\s+)?(unsafe\s+)?fn\s+(\w+)")


def tracked(suffix: str) -> list[Path]:
    out = subprocess.run(["git", "ls-files", f"*{suffix}"], cwd=ROOT, capture_output=True, text=True, check=True)
    return [ROOT / line for line in out.stdout.splitlines() if (ROOT / line).exists()]


def rust_functions(path: Path) -> list[tuple[str, int, int]]:
    """(name, first line, length) of every fn with a body."""
    lines = path.read_text().splitlines()
    found = []
    for i, line in enumerate(lines):
        m = _RUST_FN.match(line)
        if m:
            end = _body_end(lines, i)
            if end is not None:
                found.append((m.group(5), i + 1, end - i + 1))
    return found


def _body_end(lines: list[str], start: int) -> int | None:
    """The line that closes the body of the fn declared at `start`; None for a
    declaration without a body (a `;` outside brackets before any `{`)."""
    depth, nesting, opened = 0, 0, False
    for j in range(start, len(lines)):
        for ch in lines[j].split("//")[0]:
            if ch in "([":
                nesting += 1
            elif ch in ")]":
                nesting -= 1
            elif ch == ";" and not opened and nesting == 0:
                return None
            elif ch == "{":
                depth += 1
                opened = True
            elif ch == "}":
                depth -= 1
                if opened and depth == 0:
                    return j
    return None


def python_functions(path: Path) -> list[tuple[str, int, int]]:
    tree = ast.parse(path.read_text())
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            found.append((node.name, first, (node.end_lineno or node.lineno) - first + 1))
    return found


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--all", action="store_true", help="list everything over half the limits")
    args = ap.parse_args()
    scale = 0.5 if args.all else 1.0
    rows: list[tuple[int, str]] = []
    for suffix, functions in ((".rs", rust_functions), (".py", python_functions)):
        for path in tracked(suffix):
            rel = path.relative_to(ROOT)
            n = len(path.read_text().splitlines())
            if n > FILE_LIMIT * scale:
                rows.append((n, f"file {rel}: {n} lines"))
            for name, line, length in functions(path):
                if length > FUNCTION_LIMIT * scale:
                    rows.append((length, f"fn   {rel}:{line} {name}: {length} lines"))
    for _, text in sorted(rows, reverse=True):
        print(text)
    over = [
        r
        for r in rows
        if r[1].startswith("file") and r[0] > FILE_LIMIT or r[1].startswith("fn") and r[0] > FUNCTION_LIMIT
    ]
    if not args.all:
        sys.exit(1 if over else 0)


if __name__ == "__main__":
    main()

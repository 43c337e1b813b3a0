"""Which build made a result: the package version (one source, the workspace's in
Cargo.toml, compiled into the native module) and the commit it was built from."""

from __future__ import annotations

from mtrrt import _core

VERSION: str = _core.__version__
COMMIT: str = _core.BUILD_COMMIT


def describe() -> dict[str, str]:
    """{"version", "commit"}, as the CLI's --json output and the bench database record them."""
    return {"version": VERSION, "commit": COMMIT}


def label() -> str:
    """One line, e.g. "mtrrt 0.1.0+0123456789ab" (a PEP 440 local version naming the commit;
    ".dirty" when built with uncommitted changes), for OMPL's `version` column."""
    local = COMMIT.replace("-", ".")
    return f"mtrrt {VERSION}" if COMMIT == "unknown" else f"mtrrt {VERSION}+{local}"

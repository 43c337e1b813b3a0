from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
MAPS = ROOT / "maps"

# The first line of a child process that a test stops with SIGINT. A shell without job
# control (a CI runner, `cmd &` in a script) starts background commands with SIGINT
# ignored, the child inherits that, and Python then installs no KeyboardInterrupt handler;
# a terminal's foreground process has the default. This restores what a user at a terminal has.
DEFAULT_SIGINT = "import signal; signal.signal(signal.SIGINT, signal.default_int_handler)"


def interrupt(proc: subprocess.Popen[str], timeout: float) -> tuple[str, str]:
    """Sends SIGINT to `proc` and returns its (stdout, stderr); kills it if it outlives `timeout`."""
    proc.send_signal(signal.SIGINT)
    try:
        return proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise


BUNDLED = ("room", "clutter", "maze")
sys.path.insert(0, str(Path(__file__).resolve().parent))  # for `import checker`


@pytest.fixture(scope="session")
def bundled() -> dict:
    import mtrrt

    return {name: mtrrt.load_problem(MAPS / f"{name}.png") for name in BUNDLED}

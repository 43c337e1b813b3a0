"""Measurements behind docs/RELIABILITY.md (run by hand, one at a time; not a test).

    python tools/reliability_measure.py budgets|ctrl-c|memory

budgets: time-limit overshoot (stats time_s and the call's wall time minus the limit) and
         the iteration budget's exactness, per planner, on a map with an unreachable goal.
ctrl-c:  latency from SIGINT to the process's exit, while planning and while building a world.
memory:  bytes per node of each planner's search: peak RSS growth of runs of two sizes.
"""

from __future__ import annotations

import signal
import statistics
import subprocess
import sys
import time

import numpy as np

import mtrrt
from mtrrt.maps import MapData
from mtrrt.problem import Goal, Problem


def walled() -> Problem:
    """A goal boxed in by a closed ring of walls: no planner can reach it."""
    occ = np.zeros((300, 300), dtype=bool)
    occ[130:170, 130] = occ[130:170, 169] = occ[130, 130:170] = occ[169, 130:170] = True
    return Problem(MapData.from_occupancy(occ), (20.0, 20.0, 0.0), Goal(150.0, 150.0, 5.0))


def budgets() -> None:
    p = walled()
    for planner in mtrrt.PLANNERS:
        over, wall_over = [], []
        for seed in range(5):
            t0 = time.perf_counter()
            r = mtrrt.plan(p, planner, seed=seed, time_limit=0.2, max_iterations=10**9)
            wall = time.perf_counter() - t0
            assert not r.solved and r.status == "time limit", r.status
            over.append(r.stats.time_s - 0.2)
            wall_over.append(wall - 0.2)
        r = mtrrt.plan(p, planner, seed=0, max_iterations=5000, time_limit=60)
        print(
            f"{planner:8s} time_limit 0.2 s: overshoot median {statistics.median(over) * 1e3:.2f} ms, "
            f"max {max(over) * 1e3:.2f} ms (stats); wall median {statistics.median(wall_over) * 1e3:.1f} ms, "
            f"max {max(wall_over) * 1e3:.1f} ms; max_iterations 5000 -> iterations {r.stats.iterations}"
        )


PLAN_FOREVER = """
import mtrrt, sys
sys.path.insert(0, "tools")
from reliability_measure import walled
p = walled()
print("go", flush=True)
try:
    mtrrt.plan(p, sys.argv[1], seed=0, time_limit=600, max_iterations=10**12)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""

BUILD_FOREVER = """
import numpy as np
from mtrrt import _core
occ = np.zeros((4000, 4000), dtype=bool)
occ[::7, ::5] = True
rng = np.random.default_rng(0)
circles = np.c_[rng.uniform(0, 4000, (400, 2)), rng.uniform(1, 5, 400)]
print("go", flush=True)
try:
    # Circles make every one of the 16 M cells ask parry: many seconds of work.
    _core.World((0.0, 0.0, 4000.0, 4000.0), occupancy=occ, circles=circles)
    print("built", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


def _latency(code: str, *args: str) -> float:
    proc = subprocess.Popen([sys.executable, "-c", code, *args], stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "go"
    time.sleep(1.0)
    t0 = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    line = proc.stdout.readline().strip()
    dt = time.perf_counter() - t0
    proc.wait()
    assert line == "interrupted", line
    return dt


def ctrl_c() -> None:
    for planner in mtrrt.PLANNERS:
        lat = [_latency(PLAN_FOREVER, planner) for _ in range(3)]
        print(f"plan {planner:8s}: SIGINT -> KeyboardInterrupt {max(lat) * 1e3:.0f} ms (max of 3)")
    lat = [_latency(BUILD_FOREVER) for _ in range(3)]
    print(f"world build      : SIGINT -> KeyboardInterrupt {max(lat) * 1e3:.0f} ms (max of 3)")


MEMORY = """
import sys, numpy as np, mtrrt
from mtrrt.maps import MapData
from mtrrt.problem import Goal, Problem
from mtrrt.planning import native_world, native_robot
n, planner = int(sys.argv[1]), sys.argv[2]
occ = np.zeros((1000, 1000), dtype=bool)
occ[480:520, 480] = occ[480:520, 519] = occ[480, 480:520] = occ[519, 480:520] = True  # the goal boxed in
p = Problem(MapData.from_occupancy(occ), (20.0, 20.0, 0.0), Goal(500.0, 500.0, 1.0))
native_world(p.map)
def hwm():
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) * 1024
before = hwm()
r = mtrrt.plan(p, planner, seed=1, max_nodes=n, max_iterations=2**40, time_limit=600, keep_trees=False)
print(r.stats.nodes, hwm() - before)
"""


def memory() -> None:
    """Bytes per node of each planner's search (trees not copied out): the growth of peak
    RSS between runs ended by max_nodes at two sizes, over the growth in nodes."""
    for planner in mtrrt.PLANNERS:
        runs = []
        for n in (200_000, 1_000_000):
            cmd = [sys.executable, "-c", MEMORY, str(n), planner]
            out = subprocess.run(cmd, capture_output=True, text=True, check=True)
            runs.append(tuple(int(v) for v in out.stdout.split()))
        (n1, m1), (n2, m2) = runs
        print(
            f"{planner}: {n1} nodes +{m1 / 2**20:.0f} MB, {n2} nodes +{m2 / 2**20:.0f} MB peak RSS: "
            f"{(m2 - m1) / (n2 - n1):.0f} bytes/node"
        )


if __name__ == "__main__":
    {"budgets": budgets, "ctrl-c": ctrl_c, "memory": memory}[sys.argv[1]]()

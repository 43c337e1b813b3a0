"""Measurements behind docs/RELIABILITY.md (run by hand, one at a time; not a test).

    python tools/reliability_measure.py budgets|ctrl-c|memory|setup

budgets: time-limit overshoot (stats time_s and the call's wall time minus the limit) and
         the iteration budget's exactness, per planner, on a map with an unreachable goal.
ctrl-c:  latency from SIGINT to the process's exit, while planning and while building a world.
memory:  bytes per node of each planner's search: peak RSS growth of runs of two sizes,
         each run's growth checked against max_nodes x the documented bytes per node
         (exit status 1 when one is over; CI runs it).
setup:   wall time of a call with a 1 s time limit whose world is slow to build (one
         polygon of 20 000 vertices, a 4000 x 4000 noise raster), built afresh each call.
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
n, planner, keep = int(sys.argv[1]), sys.argv[2], sys.argv[3] == "keep"
occ = np.zeros((1000, 1000), dtype=bool)
occ[480:520, 480] = occ[480:520, 519] = occ[480, 480:520] = occ[519, 480:520] = True  # the goal boxed in
p = Problem(MapData.from_occupancy(occ), (20.0, 20.0, 0.0), Goal(500.0, 500.0, 1.0))
native_world(p.map)
def hwm():
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) * 1024
before = hwm()
r = mtrrt.plan(p, planner, seed=1, max_nodes=n, max_iterations=2**40, time_limit=600, keep_trees=keep)
print(r.stats.nodes, hwm() - before)
"""


# The documented bytes per node (docs/RELIABILITY.md) that `memory` holds each planner
# to: while searching, and with the trees copied out (`keep_trees`, the API's default).
BYTES_PER_NODE = {
    "rrt": (110, 195),
    "b2u-rrt": (110, 195),
    "mt-rrt": (110, 195),
    "sst": (150, 240),
    "kpiece": (140, 240),
}
# What a run costs beyond its nodes: allocator slack, the outcome, the path.
CONSTANT = 8 * 2**20


def memory() -> int:
    """Bytes per node of each planner's search: the growth of peak RSS between runs ended
    by max_nodes at two sizes, over the growth in nodes. Then every run's peak RSS growth
    against its nodes rounded up to a power of two (the vectors' capacity) x the documented
    bytes per node + a constant: 1 if one is over."""
    over = 0
    for planner in mtrrt.PLANNERS:
        runs = {}
        for n, keep in ((200_000, "drop"), (1_000_000, "drop"), (1_000_000, "keep")):
            cmd = [sys.executable, "-c", MEMORY, str(n), planner, keep]
            out = subprocess.run(cmd, capture_output=True, text=True, check=True)
            runs[n, keep] = tuple(int(v) for v in out.stdout.split())
        (n1, m1), (n2, m2), (_, m3) = runs.values()
        print(
            f"{planner}: {n1} nodes +{m1 / 2**20:.0f} MB, {n2} nodes +{m2 / 2**20:.0f} MB peak RSS: "
            f"{(m2 - m1) / (n2 - n1):.0f} bytes/node; trees copied out +{m3 / 2**20:.0f} MB"
        )
        searching, kept = BYTES_PER_NODE[planner]
        for (n, keep), (nodes, grown) in runs.items():
            capacity = 1 << (nodes - 1).bit_length()  # the trees' vectors double
            bound = capacity * (kept if keep == "keep" else searching) + CONSTANT
            if nodes > n or grown > bound:
                print(f"  over: {nodes} nodes (max_nodes {n}, trees {keep}) +{grown} B > bound {bound} B")
                over += 1
    return int(over > 0)


def star(n: int, convex: bool) -> MapData:
    """A 1000 x 1000 scene with one polygon of n vertices about its centre: a regular
    n-gon, or a star whose every other vertex sits at 40 % of the radius."""
    k = np.arange(n)
    r = np.full(n, 300.0) if convex else np.where(k % 2 == 0, 300.0, 120.0)
    a = 2 * np.pi * k / n
    poly = np.c_[500 + r * np.cos(a), 500 + r * np.sin(a)]
    return MapData.from_shapes((0.0, 0.0, 1000.0, 1000.0), polygons=(poly,))


def noise(side: int) -> MapData:
    occ = np.random.default_rng(0).random((side, side)) < 0.5
    occ[-40:, :40] = occ[:40, -40:] = False  # free corners for the start and the goal
    return MapData.from_occupancy(occ)


def setup() -> None:
    cases = {
        "convex 20000-gon": lambda: star(20_000, convex=True),
        "star of 20000 vertices": lambda: star(20_000, convex=False),
        "4000 x 4000 noise": lambda: noise(4000),
    }
    for name, make in cases.items():
        m = make()
        start, goal = (
            ((50.0, 50.0, 0.0), Goal(950.0, 950.0, 10.0))
            if m.occupancy is None
            else ((20.0, 20.0, 0.0), Goal(3980.0, 3980.0, 10.0))
        )
        t0 = time.perf_counter()
        r = mtrrt.plan(Problem(m, start, goal), "mt-rrt", seed=0, time_limit=1.0, keep_trees=False)
        print(f"{name}: call {time.perf_counter() - t0:.2f} s for time_limit 1 s ({r.status})")


if __name__ == "__main__":
    commands = {"budgets": budgets, "ctrl-c": ctrl_c, "memory": memory, "setup": setup}
    if len(sys.argv) != 2 or sys.argv[1] not in commands:
        sys.exit(f"usage: python tools/reliability_measure.py {'|'.join(commands)}")
    sys.exit(commands[sys.argv[1]]())

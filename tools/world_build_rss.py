"""Time and peak RSS of building the native world of a 4000 x 4000 raster.

    python tools/world_build_rss.py blocks|noise [SIDE]

Prints the build time and this process's peak RSS (VmHWM) before and after the build.
The rasters are the ones of crates/mtrrt-core/benches/world_build.rs (same recipes,
numpy's generator instead of xorshift).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from mtrrt import _core


def _hwm_mb() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def main() -> None:
    kind = sys.argv[1]
    side = int(sys.argv[2]) if len(sys.argv) > 2 else 4000
    rng = np.random.default_rng(1)
    if kind == "noise":
        occ = rng.integers(0, 10, size=(side, side), dtype=np.uint8) == 0
    else:
        occ = np.zeros((side, side), dtype=bool)
        for _ in range(2000):
            w, h = rng.integers(10, 110, size=2)
            c0, r0 = rng.integers(0, side - w), rng.integers(0, side - h)
            occ[r0 : r0 + h, c0 : c0 + w] = True
    before = _hwm_mb()
    t0 = time.perf_counter()
    world = _core.World((0.0, 0.0, float(side), float(side)), occupancy=occ)
    dt = time.perf_counter() - t0
    print(
        f"{kind} {side}x{side}: build {dt:.3f} s, {world.obstacle_count} boxes, "
        f"peak RSS {before:.0f} MB before, {_hwm_mb():.0f} MB after"
    )


if __name__ == "__main__":
    main()

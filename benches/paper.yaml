# The paper's experiment (Section V): RRT, B2U-RRT and MT-RRT, 50 runs each on the
# room, clutter and maze maps (450 x 350 pixels); metrics time to first solution,
# trajectory length and invalid connections, mean and variance normalized to RRT
# (Fig. 3), trees and paths (Fig. 2).  Run it with `mtrrt bench` (or `mtrrt bench paper`).
name: paper
description: "MT-RRT paper, Section V: 3 maps x (RRT, B2U-RRT, MT-RRT as tuned and as in the paper; SST; KPIECE1) x 50 runs"
seed: 0
runs: 50
reference: rrt
maps:
  - maps/room.png
  - maps/clutter.png
  - maps/maze.png
planners:
  - rrt
  - b2u-rrt
  - mt-rrt
  - sst
  - kpiece
  # The paper's literal readings (the `paper` preset, docs/PLANNERS.md): the Extend
  # without the library's choices, B2U-RRT guided by its whole goal tree, MT-RRT with
  # distance-only contacts and a fixed GMM budget per contact.
  - {planner: rrt, label: rrt-paper, preset: paper}
  - {planner: b2u-rrt, label: b2u-rrt-paper, preset: paper}
  - {planner: mt-rrt, label: mt-rrt-paper, preset: paper}
params:
  time_limit: 30.0        # seconds per run (a safety cap)
  max_iterations: 200000  # the budget that binds, so runs are reproducible
# OMPL's control-based planners on the identical problem (needs `pip install mtrrt[peers]`).
peers:
  planners: [control_RRT, control_KPIECE1]
  runs: 10
  params:
    time_limit: 30.0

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
  # The paper-literal readings (docs/PLANNERS.md): the Extend without the search-efficiency
  # choices, MT-RRT with distance-only contacts and a fixed GMM budget per contact.
  - {planner: rrt, label: rrt-paper, params: {free_sampling: "off", sight_filter: "off", sample_gap: 0, spin: "on", extend_checks: 1, retire_after: 0, extend_steps: 1, stoppable: "off", brake_to_goal: "off", approach_bias: 0, metric: position}}
  - {planner: b2u-rrt, label: b2u-rrt-paper, params: {free_sampling: "off", sight_filter: "off", sample_gap: 0, spin: "on", extend_checks: 1, retire_after: 0, extend_steps: 1, stoppable: "off", brake_to_goal: "off", approach_bias: 0, metric: position, guide: tree}}
  - planner: mt-rrt
    label: mt-rrt-paper
    params: {free_sampling: "off", sight_filter: "off", sample_gap: 0, spin: "on", extend_checks: 1, retire_after: 0, extend_steps: 1, stoppable: "off", brake_to_goal: "off", approach_bias: 0, metric: position, contact: distance, guidance: gmm, heuristic_spacing: 1.0e-9, goal_tree: "off", initial_trees: 20}
params:
  time_limit: 30.0        # seconds per run (a safety cap)
  max_iterations: 200000  # the budget that binds, so runs are reproducible
# OMPL's control-based planners on the identical problem (needs `pip install mtrrt[peers]`).
peers:
  planners: [control_RRT, control_KPIECE1]
  runs: 10
  params:
    time_limit: 30.0

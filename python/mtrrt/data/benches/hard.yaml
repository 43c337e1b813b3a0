# The hard suite: maps nobody here drew (Navigation2 ROS maps, MovingAI grids) and
# generated mazes (two with 10 px corridors; three short open ones with 20-30 px corridors,
# where a planner should finish in milliseconds), each with a robot sized for the map and a start and goal
# far apart along the free space (`maps/make_hard_maps.py` picks them, proves each solvable
# and writes the geodesic into the problem file; attribution in maps/hard/ATTRIBUTION.md).
# Run it with `mtrrt bench hard`. The wall clock binds here (max_iterations is out of
# reach), so runs are not reproducible bit for bit; their seeds still are.
name: hard
description: "Hard suite: 10 problems (Nav2 depot, warehouse, tb3_sandbox; MovingAI 8room, Berlin; two 10 px-corridor mazes; three short open mazes, 20-30 px corridors) x 5 planners x 20 runs, 2 s each"
seed: 0
runs: 20
reference: rrt
maps:
  - maps/hard/maze-short.problem.yaml
  - maps/hard/maze-long.problem.yaml
  - maps/hard/maze-open-20.problem.yaml
  - maps/hard/maze-open-25.problem.yaml
  - maps/hard/maze-open-30.problem.yaml
  - maps/hard/depot.problem.yaml
  - maps/hard/warehouse.problem.yaml
  - maps/hard/tb3_sandbox.problem.yaml
  - maps/hard/8room.problem.yaml
  - maps/hard/berlin.problem.yaml
planners: [rrt, b2u-rrt, mt-rrt, sst, kpiece]
params:
  time_limit: 2.0             # seconds per run: the budget that binds
  max_iterations: 100000000   # large enough that the clock, not the count, ends a run
# OMPL's control-based planners on the identical problem (needs `pip install mtrrt[peers]`).
# The C++ driver in benches/ompl_cpp/ runs KPIECE1, RRT and SST on the same problems natively.
peers:
  planners: [control_RRT, control_KPIECE1]
  runs: 10
  params:
    time_limit: 2.0

# Anytime improvement on the dynamics suite's scenes (benches/dynamics.yaml): every planner
# keeps its 1 s budget after its first solution and spends it lowering the duration
# (anytime = on; SST is anytime by itself), so the table's duration ratio is the improved
# path's over the lower bound (mtrrt.bounds), its time the first solution's. The dynamics
# suite gives the first solutions' ratios. Run it with `mtrrt bench improve`.
name: improve
description: "Anytime improvement, 1 s: the dynamics suite's scenes, duration over the lower bound after improving"
seed: 0
runs: 20
reference: rrt
maps:
  - maps/dynamics/bugtrap.problem.yaml
  - maps/dynamics/kinked.problem.yaml
  - maps/dynamics/parking.problem.yaml
  - maps/dynamics/door.problem.yaml
planners:
  - {planner: rrt, params: {anytime: "on"}}
  - {planner: b2u-rrt, params: {anytime: "on"}}
  - {planner: mt-rrt, params: {anytime: "on"}}
  - sst
  - {planner: kpiece, params: {anytime: "on"}}
params:
  time_limit: 1.0
  max_iterations: 100000000

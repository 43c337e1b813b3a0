# The dynamics suite: vector scenes where the dynamics matter, for a
# 0.5 x 0.25 m box with v in [-0.5, 0.5] m/s, |omega| <= 0.5 rad/s, a_v = a_omega = 0.25,
# dt = 0.1 s; every goal asks for arriving nearly at rest (|v| <= 0.05) facing a given way
# (+-0.3 rad). `maps/make_dynamics_scenes.py` writes the scenes and proves them solvable.
#   bugtrap  start inside a cup whose mouth faces away from the goal
#   kinked   a 6 m x 6 m room, two offset blocks leave a Z-shaped 0.7 m corridor
#   parking  parallel parking into a 0.75 m slot (1.5 robot lengths); only reversing solves it
#   door     a 0.45 m door approached at 0.4 m/s from 0.6 m off its axis
# Each problem has a disk variant (NAME-disk.problem.yaml, radius 0.14 m) for the OMPL
# comparisons (benches/ompl_cpp/run.py benches/dynamics.yaml --variant disk).
#
# The problem files use the full-state fields (5-number start, goal_speed_tolerance,
# goal_turn_rate_tolerance). Run it with `mtrrt bench dynamics`.
name: dynamics
description: "Dynamics suite: bug trap, kinked corridor, parallel parking, narrow door at speed; box robot, goals at rest with a heading"
seed: 0
runs: 20
reference: rrt
maps:
  - maps/dynamics/bugtrap.problem.yaml
  - maps/dynamics/kinked.problem.yaml
  - maps/dynamics/parking.problem.yaml
  - maps/dynamics/door.problem.yaml
planners: [rrt, b2u-rrt, mt-rrt, sst, kpiece]
params:
  time_limit: 10.0
  max_iterations: 100000000
peers:
  planners: [control_RRT, control_KPIECE1]
  runs: 10
  params:
    time_limit: 10.0

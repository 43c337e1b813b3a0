# The car suite: a kinematic bicycle about its rear axle, 4.0 x 1.8 m with its back
# 0.9 m behind the axle, wheelbase 2.6 m, steering lock 0.6 rad (turning radius 3.82 m),
# v in [-1.5, 3] m/s, a_v = 1 m/s^2, steering rate 0.8 rad/s, dt = 0.5 s; every goal asks
# for arriving nearly at rest (|v| <= 0.1). `maps/make_car_scenes.py` writes the scenes
# and, with --prove, proves each solvable by a witness path the independent checker accepts.
#   parallel  parallel parking into a 6.6 m slot between two parked cars
#   bay       a 3.2 m bay open to the west, its goal facing out: entered in reverse
#   dead-end  a U-turn in a 6.5 m dead-end street: a three-point turn
#   bugtrap   start inside a cup whose mouth faces away from the goal
#   depot, warehouse  a 2.0 x 1.0 m forklift (turning radius 1.42 m) across Navigation2's
#             depot and warehouse maps (maps/hard/), near the hard problems' start and goal
# Run it with `mtrrt bench car`.
name: car
description: "Car suite: parallel parking, a bay entered in reverse, a three-point turn, a bug trap, a forklift on two Nav2 maps; a bicycle about its rear axle, goals at rest"
seed: 0
runs: 20
reference: rrt
maps:
  - maps/car/parallel.problem.yaml
  - maps/car/bay.problem.yaml
  - maps/car/dead-end.problem.yaml
  - maps/car/bugtrap.problem.yaml
  - maps/car/depot.problem.yaml
  - maps/car/warehouse.problem.yaml
planners: [rrt, b2u-rrt, mt-rrt, sst, kpiece]
params:
  time_limit: 5.0             # seconds per run: the issue's bound for a car scene
  max_iterations: 100000000   # large enough that the clock, not the count, ends a run

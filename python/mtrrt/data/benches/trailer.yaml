# The trailer suite: the car suite's car (a bicycle about its rear axle, 4.0 x 1.8 m,
# wheelbase 2.6 m, lock 0.6 rad, v in [-1.5, 3] m/s) towing a trailer hitched at its rear
# axle: the trailer's axle 2.5 m behind, its 2.3 x 1.6 m body, jack-knifing beyond a hitch
# angle of 1 rad. `maps/make_car_scenes.py` writes the scenes and, with --prove, proves
# each solvable by a witness path the independent checker accepts (the trailer integrated
# on its own and swept against the map).
#   bugtrap-trailer  the car suite's bug trap, towing
#   bay-trailer      the trailer backed into the 3.2 m bay, car and trailer facing out
# Run it with `mtrrt bench trailer`.
name: trailer
description: "Trailer suite: a car towing a trailer out of a bug trap and backing it into a bay; goals at rest, the trailer's heading bounded in the bay"
seed: 0
runs: 20
reference: rrt
maps:
  - maps/car/bugtrap-trailer.problem.yaml
  - maps/car/bay-trailer.problem.yaml
planners: [rrt, b2u-rrt, mt-rrt, sst, kpiece]
params:
  time_limit: 10.0            # seconds per run: the issue's bound for a trailer scene
  max_iterations: 100000000   # large enough that the clock, not the count, ends a run

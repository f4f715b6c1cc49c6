# @package _global_
# quickstart: the README's main job. 3 planners x 2 steer functions x 2 environments x 5 seeds = 60 runs.
experiment:
  name: quickstart
  version: 1
defaults:
  - override /robot: point
time_limit: 0.5
control:
  seeds: [0, 1, 2, 3, 4]
report:
  figures: [success, distributions, anytime, time_split, paths, summary]
hydra:
  sweeper:
    params:
      env: random_outdoor,random_indoor
      planner: rrt,rrt_star,informed_rrt_star
      steer: dubins,reeds_shepp

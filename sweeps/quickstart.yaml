# @package _global_
# quickstart: the README's main job. 3 planners x 2 steer functions x 2 environments x 10 seeds = 120 runs
# (10 seeds, so that every group has a 95 % median interval and the paired tests can find a difference).
# A well-posed comparison: both environments are solvable by every planner within the time limit, so every figure
# has data. Bench-MR's random_outdoor grid (goal heading 0 facing the map border: a third of the runs end
# approximate at 0.5 s) stays in the paper sweeps, where comparability needs it.
experiment:
  name: quickstart
  version: 2
defaults:
  - override /robot: point
time_limit: 0.5
control:
  seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
report:
  figures: [success, distributions, critical_difference, anytime, time_split, paths, summary]
hydra:
  sweeper:
    params:
      env: random_polygons,random_indoor
      planner: rrt,rrt_star,informed_rrt_star
      steer: dubins,reeds_shepp

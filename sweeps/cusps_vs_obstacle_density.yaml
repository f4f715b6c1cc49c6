# @package _global_
# Paper Fig. 11 (right): cusps, path length, curvature and exact solutions against the obstacle density of random
# outdoor grids, Reeds-Shepp steering. Reduced scale by default.
#   benchmr -m +sweep=cusps_vs_obstacle_density                       # reduced: 12 x 3 x 8 = 288 runs
#     (8 seeds per density: only 3 densities, so more seeds for the trend's 24 points per planner)
#   benchmr -m +sweep=cusps_vs_obstacle_density experiment.scale=paper # the paper: 100 x 100, 15 s, 10 seeds
experiment:
  name: cusps_vs_obstacle_density
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, time_limit: 1.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7]}
    paper: {size: 100, time_limit: 15.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
defaults:
  - override /env: random_outdoor
  - override /robot: car
  - override /steer: reeds_shepp
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [metric_vs_parameter, success, distributions, summary]
hydra:
  sweeper:
    params:
      env.obstacle_ratio: 0.01,0.02,0.03
      planner: rrt,rrt_star,informed_rrt_star,bit_star,kpiece,est,sbl,stride,rrt_sharp,cforest,spars,spars2
# Claims: the paper's statements of this figure (paraphrased), tested by the report (benchmr/report/claims.py)
claims:
  - id: more_cusps_when_denser
    figure: Fig. 11
    words: "Denser obstacles lead to more cusps"
    metric: cusps
    trend: env.obstacle_ratio
    per: planner
    expect: increasing
  - id: fewer_exact_solutions_when_denser
    figure: Fig. 11
    words: "Fewer problems are solved exactly among denser obstacles"
    metric: success
    trend: env.obstacle_ratio
    per: planner
    expect: decreasing

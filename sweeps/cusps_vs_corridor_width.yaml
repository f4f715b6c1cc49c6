# @package _global_
# Paper Fig. 11 (left): cusps, path length, curvature and exact solutions against the corridor width of indoor
# grids, Reeds-Shepp steering. Reduced scale by default (small maps, short limits, 3 seeds).
#   benchmr -m +sweep=cusps_vs_corridor_width                       # reduced: 12 x 6 x 5 = 360 runs
#     (5 seeds per width: 30 points per planner for the Spearman trend)
#   benchmr -m +sweep=cusps_vs_corridor_width experiment.scale=paper # the paper: 100 x 100, 100 branches, 10 seeds
experiment:
  name: cusps_vs_corridor_width
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, time_limit: 1.0, seeds: [0, 1, 2, 3, 4]}
    paper: {size: 100, branches: 100, time_limit: 15.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
defaults:
  - override /env: random_indoor
  - override /robot: car
  - override /steer: reeds_shepp
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
  branches: ${experiment.scales.${experiment.scale}.branches}
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [metric_vs_parameter, success, distributions, summary]
hydra:
  sweeper:
    params:
      env.corridor_radius: 3,4,5,6,7,8
      planner: rrt,rrt_star,informed_rrt_star,bit_star,kpiece,est,sbl,stride,rrt_sharp,cforest,spars,spars2
# Claims: the paper's statements of this figure (paraphrased), tested by the report (benchmr/report/claims.py)
claims:
  - id: fewer_cusps_in_wider_corridors
    figure: Fig. 11
    words: "Wider corridors need fewer cusps"
    metric: cusps
    trend: env.corridor_radius
    per: planner
    expect: decreasing
  - id: more_exact_solutions_in_wider_corridors
    figure: Fig. 11
    words: "More problems are solved exactly in wider corridors"
    metric: success
    trend: env.corridor_radius
    per: planner
    expect: increasing

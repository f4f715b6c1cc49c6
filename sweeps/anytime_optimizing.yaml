# @package _global_
# Paper Fig. 7 and 8, second half: asymptotically optimal planners on the indoor grids of
# sweeps/feasible_with_smoothers.yaml, at increasing time limits (Reeds-Shepp), with their anytime progress.
#   benchmr -m +sweep=anytime_optimizing                        # reduced: 6 x 3 x 6 = 108 runs (6 seeds
#     per limit: 18 points per planner for the Spearman trend, short limits)
#   benchmr -m +sweep=anytime_optimizing experiment.scale=paper # the paper: 150 x 150, r = 5, 5 seeds (and
#                                                               #   time_limit=5,10,15,30,45,60 as the sweep axis)
experiment:
  name: anytime_optimizing
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, seeds: [0, 1, 2, 3, 4, 5]}
    paper: {size: 150, branches: 100, seeds: [0, 1, 2, 3, 4]}
defaults:
  - override /env: random_indoor
  - override /robot: car
  - override /steer: reeds_shepp
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
  branches: ${experiment.scales.${experiment.scale}.branches}
  corridor_radius: 5
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [success, distributions, anytime, time_split, paths, summary]
hydra:
  sweeper:
    params:
      planner: rrt_star,informed_rrt_star,sorrt_star,bit_star,rrt_sharp,cforest
      time_limit: 0.5,1,2
# Claims: the paper's statements of this figure (paraphrased), tested by the report (benchmr/report/claims.py)
claims:
  - id: informed_improves_with_time
    figure: Fig. 7
    words: "The asymptotically optimal planners' paths get shorter with more planning time (Informed RRT*)"
    metric: path_length
    trend: time_limit
    within: {planner: informed_rrt_star}
    expect: decreasing
  - id: optimizers_improve_with_time
    figure: Fig. 7
    words: "Given more time, every asymptotically optimal planner finds shorter paths"
    metric: path_length
    trend: time_limit
    per: planner
    expect: decreasing

# @package _global_
# Paper Fig. 12 (Bench-MR's "Timing Details"): where planning time goes, collision checking, steering and the
# rest, for RRT, Informed RRT*, the lattice planner MHA* and CForest (the paper's four) on indoor grids with the
# car and Reeds-Shepp steering. The time_split figure draws the shares; the claims test them per run.
# Scale: a share is measured in every run, and its spread over maps is small, so 10 seeds at short limits detect
# differences of a tenth of the time; the paper's runs are longer (RRT to its first solution, Informed RRT* 10 s).
#   benchmr -m +sweep=planning_time_split --dry-run                  # reduced: 4 planners x 10 seeds = 40 runs
#   benchmr -m +sweep=planning_time_split experiment.scale=paper     # 100 x 100, 100 branches, 10 s, 10 seeds
experiment:
  name: planning_time_split
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, time_limit: 1.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
    paper: {size: 100, branches: 100, time_limit: 10.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
defaults:
  - override /env: random_indoor
  - override /robot: car
  - override /steer: reeds_shepp
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
  branches: ${experiment.scales.${experiment.scale}.branches}
  corridor_radius: 5
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [time_split, success, distributions, summary]
hydra:
  sweeper:
    params:
      planner: rrt,informed_rrt_star,mhastar,cforest
# Claims: the paper's statements of this figure (paraphrased), tested by the report (benchmr/report/claims.py)
claims:
  - id: rrt_mostly_collision_checking
    figure: Fig. 12
    words: "Collision checking takes most of RRT's planning time"
    metric: collision_share
    a: {planner: rrt}
    b: 0.5
    expect: higher
  - id: informed_less_collision_share_than_rrt
    figure: Fig. 12
    words: "Informed RRT* spends a smaller share of its time on collision checking than RRT (its rewiring and nearest-neighbour queries take the rest)"
    metric: collision_share
    a: {planner: informed_rrt_star}
    b: {planner: rrt}
    expect: lower
  - id: steering_minor_for_rrt
    figure: Fig. 12
    words: "Steering (computing Reeds-Shepp curves) takes a smaller share of RRT's time than collision checking"
    metric: steer_share
    a: {planner: rrt}
    b: 0.5
    expect: lower

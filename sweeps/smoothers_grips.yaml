# @package _global_
# Paper Fig. 8: the post-smoothers on RRT's paths (indoor grids, car, Reeds-Shepp): GRIPS against SimplifyMax,
# shortcut and B-spline. The report draws the raw and smoothed paths' metrics side by side.
#   benchmr -m +sweep=smoothers_grips                        # reduced: 50 x 50, 1 s, 10 seeds = 40 runs
#     (10 paired runs: each claim compares a path with itself smoothed, or two smoothers of one run)
#   benchmr -m +sweep=smoothers_grips experiment.scale=paper # the paper's: 150 x 150, r = 5, 15 s, 5 seeds
experiment:
  name: smoothers_grips
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, time_limit: 1.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
    paper: {size: 150, branches: 100, time_limit: 15.0, seeds: [0, 1, 2, 3, 4]}
defaults:
  - override /env: random_indoor
  - override /robot: car
  - override /steer: reeds_shepp
  - override /planner: rrt
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
  branches: ${experiment.scales.${experiment.scale}.branches}
  corridor_radius: 5
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [success, distributions, time_split, paths, summary]
hydra:
  sweeper:
    params:
      smoother: grips,simplify_max,shortcut,bspline
# Claims: the paper's statements of this figure (paraphrased), tested by the report (benchmr/report/claims.py)
claims:
  - id: grips_shortens
    figure: Fig. 8
    words: "GRIPS shortens the planner's paths"
    metric: path_length
    a: {smoother: grips, variant: smoothed}
    b: {smoother: grips, variant: raw}
    expect: lower
  - id: simplify_max_shortens
    figure: Fig. 8
    words: "SimplifyMax shortens the planner's paths"
    metric: path_length
    a: {smoother: simplify_max, variant: smoothed}
    b: {smoother: simplify_max, variant: raw}
    expect: lower
  - id: simplify_max_shorter_than_shortcut
    figure: Fig. 8
    words: "SimplifyMax gives shorter paths than the shortcut smoother alone"
    metric: path_length
    a: {smoother: simplify_max, variant: smoothed}
    b: {smoother: shortcut, variant: smoothed}
    expect: lower
  - id: bspline_lowers_curvature
    figure: Fig. 8
    words: "B-spline smoothing lowers the paths' curvature"
    metric: normalized_curvature
    a: {smoother: bspline, variant: smoothed}
    b: {smoother: bspline, variant: raw}
    expect: lower

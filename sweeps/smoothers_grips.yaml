# @package _global_
# Paper Fig. 8: the post-smoothers on RRT's paths (indoor grids, car, Reeds-Shepp): GRIPS against SimplifyMax,
# shortcut and B-spline. The report draws the raw and smoothed paths' metrics side by side.
#   benchmr -m +sweep=smoothers_grips                        # reduced: 50 x 50, 1 s, 3 seeds = 12 runs
#   benchmr -m +sweep=smoothers_grips experiment.scale=paper # the paper's: 150 x 150, r = 5, 15 s, 5 seeds
experiment:
  name: smoothers_grips
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, time_limit: 1.0, seeds: [0, 1, 2]}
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

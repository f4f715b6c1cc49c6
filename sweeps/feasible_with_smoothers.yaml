# @package _global_
# Paper Fig. 7 and 8, first half: feasible planners followed by each post-smoother on indoor grids (Reeds-Shepp).
# Compare with sweeps/anytime_optimizing.yaml (the optimizing planners on the same grids); the report draws the
# raw and smoothed paths' metrics side by side.
#   benchmr -m +sweep=feasible_with_smoothers                        # reduced: 4 x 5 x 3 = 60 runs
#   benchmr -m +sweep=feasible_with_smoothers experiment.scale=paper # the paper: 150 x 150, r = 5, 50 s, 5 seeds
experiment:
  name: feasible_with_smoothers
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, time_limit: 1.0, seeds: [0, 1, 2]}
    paper: {size: 150, branches: 100, time_limit: 50.0, seeds: [0, 1, 2, 3, 4]}
defaults:
  - override /env: random_indoor
  - override /robot: car
  - override /steer: reeds_shepp
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
  branches: ${experiment.scales.${experiment.scale}.branches}
  corridor_radius: 5
objective:
  stop_at_first_solution: true
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [success, distributions, time_split, paths, summary]
hydra:
  sweeper:
    params:
      planner: rrt,rrt_connect,kpiece,bkpiece
      smoother: none,shortcut,simplify_max,bspline,reduce_vertices

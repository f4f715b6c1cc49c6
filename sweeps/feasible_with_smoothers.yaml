# @package _global_
# Paper Fig. 7 and 8, first half: feasible planners followed by each post-smoother on indoor grids (Reeds-Shepp).
# Compare with sweeps/anytime_optimizing.yaml (the optimizing planners on the same grids); the report draws the
# raw and smoothed paths' metrics side by side.
#   benchmr -m +sweep=feasible_with_smoothers                        # reduced: 9 x 5 x 8 = 360 runs
#     (8 paired runs per claim; the feasible planners stop at their first solution, so runs are short)
#   benchmr -m +sweep=feasible_with_smoothers experiment.scale=paper # the paper: 150 x 150, r = 5, 50 s, 5 seeds
experiment:
  name: feasible_with_smoothers
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, time_limit: 1.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7]}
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
      planner: rrt,rrt_connect,kpiece,bkpiece,est,sbl,stride,spars,spars2   # the paper's feasible set
      smoother: none,shortcut,simplify_max,bspline,reduce_vertices
# Claims: the paper's statements of this figure (paraphrased), tested by the report (benchmr/report/claims.py)
claims:
  - id: simplify_max_shortens_rrt
    figure: Fig. 8
    words: "Post-smoothing with SimplifyMax shortens the feasible planners' paths"
    metric: path_length
    a: {planner: rrt, smoother: simplify_max, variant: smoothed}
    b: {planner: rrt, smoother: simplify_max, variant: raw}
    expect: lower
  - id: shortcut_shortens_kpiece
    figure: Fig. 8
    words: "Shortcutting shortens KPIECE's paths"
    metric: path_length
    a: {planner: kpiece, smoother: shortcut, variant: smoothed}
    b: {planner: kpiece, smoother: shortcut, variant: raw}
    expect: lower

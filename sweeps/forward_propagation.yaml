# @package _global_
# Paper Fig. 6 (extend functions): RRT and SST with forward propagation of the kinematic car and of the kinematic
# single-track model against RRT with Reeds-Shepp steering, on indoor (corridor) grids with the car. Reduced scale
# by default (small maps, 5 s, 8 seeds: 8 paired runs, the fewest for which the paired test can reach
# Holm's level over two claims); the paper's scale is one override away.
#   benchmr -m +sweep=forward_propagation                        # reduced: 3 planners x 3 steer options x 5 seeds
#   benchmr -m +sweep=forward_propagation experiment.scale=paper  # 100 x 100 grids, 100 branches, 15 s, 10 seeds
# The sweep is the product of the planners and the steer options: fp_rrt and fp_sst with steer=reeds_shepp are
# refused in one line (they need a model), and so is rrt with steer=kinematic_single_track (the model cannot follow
# pose-to-pose curves: benchmr.dynamics.steer.geometric_refusal): those 3 of the 9 jobs end as error records, and
# the sweep's exit status says so. rrt with steer=kinematic_car plans the car model's own Reeds-Shepp curves
# (turning radius L / tan(max |δ|) = 0.078 m), beside rrt with the car robot's 4 m.
experiment:
  name: forward_propagation
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, time_limit: 5.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7]}
    paper: {size: 100, branches: 100, time_limit: 15.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
defaults:
  - override /env: random_indoor
  - override /robot: car
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
  branches: ${experiment.scales.${experiment.scale}.branches}
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [success, distributions, summary]
hydra:
  sweeper:
    params:
      planner: rrt,fp_rrt,fp_sst
      steer: reeds_shepp,kinematic_car,kinematic_single_track
# Claims: the paper's statements of this figure (paraphrased), tested by the report (benchmr/report/claims.py)
claims:
  - id: rs_rrt_succeeds_more_than_fp
    figure: Fig. 6
    words: "Geometric RRT with Reeds-Shepp steering solves more problems than RRT with forward propagation of the kinematic car"
    metric: success
    a: {planner: rrt, steer: reeds_shepp}
    b: {planner: fp_rrt, steer: kinematic_car}
    expect: higher
  - id: rs_rrt_shorter_than_fp
    figure: Fig. 6
    words: "Forward propagation yields longer paths than steering with Reeds-Shepp curves"
    metric: path_length
    a: {planner: rrt, steer: reeds_shepp}
    b: {planner: fp_rrt, steer: kinematic_car}
    expect: lower

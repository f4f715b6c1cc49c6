# @package _global_
# Paper Fig. 6 (which extend function?), indoor grids: every steer function with RRT and RRT*, benchmr's own
# (native_rrt, native_rrt_star: nearest neighbours, extension and rewiring by the steer function's own distance and
# curve, a clean comparison) and OMPL's (rrt, rrt_star: neighbours in Dubins/Reeds-Shepp/SE(2), motions along the
# steer curve). Every curvature-bounded steer function turns at the car's 4 m (CC/HC: kappa = 1/4 m, sigma = 0.2;
# Bench-MR fixed kappa = 0.2, a 5 m radius, for CC/HC only: run those with steer.kappa=0.2 to reproduce it).
# On parking1 with the car: sweeps/steer_functions_parking.yaml.
#   benchmr -m +sweep=steer_functions                        # reduced: 4 planners x 7 steer functions x 8 seeds
#   (8 seeds: the paired claims need 8 pairs to reach Holm's level over three claims; 2 s is enough for RRT)
#   benchmr -m +sweep=steer_functions experiment.scale=paper # the paper: 150 x 150 grids, 10 s, 10 seeds
experiment:
  name: steer_functions
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, time_limit: 2.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7]}
    paper: {size: 150, branches: 100, time_limit: 10.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
defaults:
  - override /env: random_indoor
  - override /robot: car
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
  branches: ${experiment.scales.${experiment.scale}.branches}
  corridor_radius: 5
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [success, distributions, anytime, time_split, paths, summary]
hydra:
  sweeper:
    params:
      planner: native_rrt,native_rrt_star,rrt,rrt_star
      steer: linear,dubins,reeds_shepp,cc_dubins,cc_reeds_shepp,hc_reeds_shepp,posq
# Claims: the paper's statements of this figure (paraphrased), tested by the report (benchmr/report/claims.py)
claims:
  - id: reeds_shepp_shorter_than_dubins
    figure: Fig. 6
    words: "Reeds-Shepp curves, which may reverse, give shorter paths than Dubins curves"
    metric: path_length
    a: {planner: native_rrt, steer: reeds_shepp}
    b: {planner: native_rrt, steer: dubins}
    expect: lower
  - id: reeds_shepp_has_cusps_dubins_none
    figure: Fig. 6
    words: "Reeds-Shepp paths have cusps (changes of driving direction), Dubins paths none"
    metric: cusps
    a: {planner: native_rrt, steer: reeds_shepp}
    b: {planner: native_rrt, steer: dubins}
    expect: higher
  - id: linear_shortest
    figure: Fig. 6
    words: "Straight-line steering (no curvature bound) gives shorter paths than the car's Reeds-Shepp curves"
    metric: path_length
    a: {planner: native_rrt, steer: linear}
    b: {planner: native_rrt, steer: reeds_shepp}
    expect: lower

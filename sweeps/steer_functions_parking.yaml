# @package _global_
# Paper Fig. 6 (which extend function?) on parking1 with the car: every steer function with RRT and RRT*, benchmr's
# own (native_rrt, native_rrt_star: neighbours, extension and rewiring by the steer function's own distance and
# curve) and OMPL's (rrt, rrt_star: neighbours in Dubins/Reeds-Shepp/SE(2), motions along the steer curve), over the
# world's five start/goal pairs. The companion of steer_functions (indoor grids); parking1 has a fixed size, so the
# paper's scale is more seeds and a longer time limit.
#   benchmr -m +sweep=steer_functions_parking                        # reduced: 4 planners x 7 steer x 5 pairs x 2 seeds
#   benchmr -m +sweep=steer_functions_parking experiment.scale=paper # 10 s, 10 seeds
experiment:
  name: steer_functions_parking
  version: 1
  scale: reduced
  scales:
    reduced: {time_limit: 2.0, seeds: [0, 1]}
    paper: {time_limit: 10.0, seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
defaults:
  - override /env: parking1
  - override /robot: car
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
control:
  seeds: ${experiment.scales.${experiment.scale}.seeds}
report:
  figures: [success, distributions, anytime, time_split, paths, summary]
hydra:
  sweeper:
    params:
      env.scenario: 0,1,2,3,4
      planner: native_rrt,native_rrt_star,rrt,rrt_star
      steer: linear,dubins,reeds_shepp,cc_dubins,cc_reeds_shepp,hc_reeds_shepp,posq

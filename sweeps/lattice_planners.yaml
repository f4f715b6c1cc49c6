# @package _global_
# The lattice planners (ARA*, AD*, ANA*, MHA*; SBPL's unicycle_0.25.mprim) and the grid searches (A*, Theta*)
# on a Moving AI row with a point robot and the car (the paper's third planner class, Fig. 11 and 12). Paths are
# re-checked densely (Bench-MR trusted SBPL's). Reduced scale by default (row 718, 10 s).
#   benchmr -m +sweep=lattice_planners                        # reduced: 6 planners x 2 robots = 12 runs
#   benchmr -m +sweep=lattice_planners experiment.scale=paper # the notebook's last five Berlin rows, 15 s
experiment:
  name: lattice_planners
  version: 1
  scale: reduced
  scales:
    reduced: {rows: "718", time_limit: 10.0}
    paper: {rows: "-5,-4,-3,-2,-1", time_limit: 15.0}
defaults:
  - override /env: berlin_0_256
time_limit: ${experiment.scales.${experiment.scale}.time_limit}
report:
  figures: [success, distributions, anytime, time_split, paths, reference_ratio, summary]
hydra:
  sweeper:
    params:
      env.scenario: ${experiment.scales.${experiment.scale}.rows}
      robot: point,car
      planner: arastar,adstar,anastar,mhastar,astar,thetastar

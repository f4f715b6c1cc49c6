# @package _global_
# Paper Fig. 9: PRM* with uniform (iid) sampling against the state lattice (ARA*) on indoor grids (corridor
# radius 3, the car's polygon model, Reeds-Shepp steering for PRM*; ARA* plans with its primitives,
# unicycle_0.25.mprim). Bench-MR gave PRM* 0.3 s (cost_threshold 0: it optimizes for the whole limit) and ARA*
# 1 s, over 100 runs. Reduced scale by default (small maps, 5 seeds). The Halton variant of PRM* joins when
# deterministic sampling lands.
#   benchmr -m +sweep=sampling_vs_lattice                        # reduced: 2 planners x 5 seeds = 10 runs
#   benchmr -m +sweep=sampling_vs_lattice experiment.scale=paper # the paper: 100 x 100, 100 branches, 100 seeds
experiment:
  name: sampling_vs_lattice
  version: 1
  scale: reduced
  scales:
    reduced: {size: 50, branches: 40, runs: 5}
    paper: {size: 100, branches: 100, runs: 100}
defaults:
  - override /env: random_indoor
  - override /robot: car
  - override /steer: reeds_shepp
env:
  width: ${experiment.scales.${experiment.scale}.size}
  height: ${experiment.scales.${experiment.scale}.size}
  branches: ${experiment.scales.${experiment.scale}.branches}
  corridor_radius: 3
time_limit: 1.0   # s; Bench-MR gave PRM* 0.3 s and ARA* 1 s (one run config has one limit: add
                  #   time_limit=0.3,1 to the command for both)
objective:
  cost_threshold: null
control:
  runs: ${experiment.scales.${experiment.scale}.runs}   # seeds 0, 1, ... (from seed)
report:
  figures: [success, distributions, anytime, time_split, paths, summary]
hydra:
  sweeper:
    params:
      planner: prm_star,arastar

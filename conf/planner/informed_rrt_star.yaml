# Informed RRT* (Gammell et al. 2014): RRT* that samples only the informed set once a
# solution exists; asymptotically optimal.
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: InformedRRTstar
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  delay_collision_checking: true
  goal_bias: 0.05                 # probability of sampling the goal
  number_sampling_attempts: 100
  ordered_sampling: false
  ordering_batch_size: 1
  prune_threshold: 0.05
  range: 0.0                      # state-space distance (m) of one extension; 0: chosen at setup (0.2 × the space's extent)
  rewire_factor: 1.1              # scales the rewiring radius / k
  use_k_nearest: true

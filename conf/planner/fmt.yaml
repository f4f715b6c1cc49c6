# Fast Marching Tree (FMT*, Janson et al. 2015): one batch of num_samples samples, then a
# marching search; asymptotically optimal as num_samples grows. Slow with Dubins (often no solution).
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: FMT
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  cache_cc: true
  extended_fmt: true
  heuristics: false
  num_samples: 1000       # samples of the single batch
  radius_multiplier: 1.1
  use_k_nearest: true

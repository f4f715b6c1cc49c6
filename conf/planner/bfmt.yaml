# Bidirectional FMT* (Starek et al. 2015); asymptotically optimal. Refused with forward-only
# Dubins steering (invalid paths).
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: BFMT
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  balanced: false         # no setter in the ompl wheel: must stay at its default
  cache_cc: true
  extended_fmt: true
  heuristics: true
  nearest_k: true
  num_samples: 1000       # samples of the single batch
  optimality: true        # no setter in the ompl wheel: must stay at its default
  radius_multiplier: 1.0

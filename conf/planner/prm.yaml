# Probabilistic roadmap (Kavraki et al. 1996); grows its roadmap until the time limit or the
# objective's cost threshold. Refused with forward-only Dubins steering (invalid paths).
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: PRM
sampler: uniform             # uniform (OMPL's) or halton (Bench-MR's deterministic sampling, index offset from the seed)
params:
  max_nearest_neighbors: 0  # roadmap neighbours per milestone; 0: OMPL's default strategy (10 nearest)

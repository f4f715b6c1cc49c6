# PRM* (Karaman & Frazzoli 2011): PRM with a growing connection radius; asymptotically optimal.
# Refused with forward-only Dubins steering (invalid paths). Declares no parameters.
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: PRMstar
sampler: uniform             # uniform (OMPL's) or halton (Bench-MR's deterministic sampling, index offset from the seed)
params: {}

# Lazy bidirectional KPIECE; stops at its first solution. Refused with forward-only Dubins
# steering (invalid paths).
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: LBKPIECE1
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  border_fraction: 0.9
  min_valid_path_fraction: 0.5
  range: 0.0                    # state-space distance (m) of one extension; 0: chosen at setup (0.2 × the space's extent)

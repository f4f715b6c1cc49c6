# RRT-Connect (Kuffner & LaValle 2000): two trees grown towards each other; stops at its
# first solution.
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: RRTConnect
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  intermediate_states: false
  range: 0.0                  # state-space distance (m) of one extension; 0: chosen at setup (0.2 × the space's extent)

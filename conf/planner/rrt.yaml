# RRT (LaValle 1998): a rapidly-exploring random tree; stops at its first solution.
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: RRT
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  goal_bias: 0.05             # probability of sampling the goal
  intermediate_states: false
  range: 0.0                  # state-space distance (m) of one extension; 0: chosen at setup (0.2 × the space's extent)

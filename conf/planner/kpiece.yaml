# KPIECE (Sucan & Kavraki 2009): exploration guided by a grid on the (x, y) projection; stops
# at its first solution.
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: KPIECE1
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  border_fraction: 0.9
  failed_expansion_score_factor: 0.5
  goal_bias: 0.05                     # probability of sampling the goal
  min_valid_path_fraction: 0.2
  range: 0.0                          # state-space distance (m) of one extension; 0: chosen at setup (0.2 × the space's extent)

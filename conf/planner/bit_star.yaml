# Batch Informed Trees (BIT*, Gammell et al. 2015); OMPL names it kBITstar with k-nearest
# neighbours (the default). Asymptotically optimal.
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: BITstar
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  delay_rewiring_to_first_solution: false          # no effect in OMPL 2.0 (OMPL warns when it is read or set)
  drop_unconnected_samples_on_prune: false
  find_approximate_solutions: false
  prune_threshold_as_fractional_cost_change: 0.05
  rewire_factor: 1.1                               # scales the rewiring radius / k
  samples_per_batch: 100                           # samples added per batch
  stop_on_each_solution_improvement: false
  use_graph_pruning: true
  use_just_in_time_sampling: false
  use_k_nearest: true
  use_strict_queue_ordering: true                  # no effect in OMPL 2.0 (OMPL warns when it is read or set)

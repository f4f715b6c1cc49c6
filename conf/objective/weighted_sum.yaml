# A weighted sum of additive objectives: Σ weight · cost. Terms: path_length (m), min_curvature (rad).
# max_min_clearance is a minimum over the path, not a sum, and is refused here.
_target_: benchmr.objectives.weighted_sum.WeightedSum
weights:
  path_length: 1.0
  min_curvature: 1.0
cost_threshold: null           # stop once the best weighted cost is at or below it; null: never
stop_at_first_solution: false  # stop at the first solution (overrides cost_threshold)

# Minimise the normalized curvature κ_norm (the paper's): the total absolute turning (rad) of the driving direction
# over the cusp-free pieces of the path, measured along the steer function's own curves.
_target_: benchmr.objectives.curvature.MinCurvature
cost_threshold: null           # rad; stop once the best cost is at or below it; null: never
stop_at_first_solution: false  # stop at the first solution (overrides cost_threshold)

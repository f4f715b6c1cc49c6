# Minimise the path length (m). OMPL planners minimise the steer function's distance (OMPL's
# PathLengthOptimizationObjective). Unlike Bench-MR (cost threshold 100), an optimizing planner uses its whole
# time limit unless told otherwise.
_target_: benchmr.objectives.path_length.PathLength
cost_threshold: null           # m; stop once the best cost is at or below it; null: never (use the whole time limit)
stop_at_first_solution: false  # stop at the first solution (overrides cost_threshold)

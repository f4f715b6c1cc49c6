# Maximise the smallest clearance (m) along the path: grids use the exact distance field, polygon worlds the exact
# distance to the obstacles. Every optimizing OMPL planner takes it (PRM and PRM* too: they solve with Python's lock
# released). The record's planner_parameters.objective_cost is the final path's smallest clearance.
_target_: benchmr.objectives.clearance.MaxMinClearance
cost_threshold: null           # m; stop once the best path's smallest clearance is at or above it; null: never
stop_at_first_solution: false  # stop at the first solution (overrides cost_threshold)

# PDST, Path-Directed Subdivision Trees (Ladd & Kavraki 2004) with forward propagation of the steer option's model
# (steer=kinematic_car or steer=kinematic_single_track): benchmr's compiled planner, since the ompl wheel cannot
# construct OMPL's control::PDST. Samples are path segments in the cells of a binary space partition of (x, y),
# chosen by fewest selections in the largest cell; no distance metric. Stops at its first solution.
_target_: benchmr.planners.fp_pdst.FpPdst
goal_bias: 0.05               # probability of extending the sample that ends nearest the goal (benchmr's rule)
sampler: uniform              # the only choice: PDST draws no states, so halton has nothing to act on
propagation_step_size: 0.1    # s per propagation step (Bench-MR: setPropagationStepSize(0.1))
min_control_duration: 2       # propagation steps (Bench-MR: setMinMaxControlDuration(2, 10))
max_control_duration: 10      # propagation steps
max_iterations: 0             # stop after this many iterations; 0: only the time limit or a solution stops it

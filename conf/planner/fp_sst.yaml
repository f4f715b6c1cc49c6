# SST, Stable Sparse RRT (Li, Littlefield & Bekris 2016) with forward propagation of the steer option's model
# (steer=kinematic_car or steer=kinematic_single_track): benchmr's compiled planner, since the ompl wheel cannot
# construct OMPL's control::SST. Best-first selection within selection_radius, a witness set of radius
# pruning_radius with one active node each; keeps improving its path length until the time limit.
# Parameters: OMPL's names and defaults (control SST), Bench-MR's propagation settings.
_target_: benchmr.planners.fp_sst.FpSst
goal_bias: 0.05               # probability of drawing the goal state
sampler: uniform              # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
selection_radius: 0.2         # δ_BN, state metric (‖Δp‖ m + 0.5·|Δθ| rad + |Δv| + |Δδ|)
pruning_radius: 0.1           # δ_s, state metric
propagation_step_size: 0.1    # s per propagation step (Bench-MR: setPropagationStepSize(0.1))
min_control_duration: 2       # propagation steps (Bench-MR: setMinMaxControlDuration(2, 10))
max_control_duration: 10      # propagation steps
max_iterations: 0             # stop after this many iterations; 0: only the time limit (or the objective) stops it

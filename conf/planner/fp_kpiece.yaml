# OMPL's control KPIECE1 with forward propagation of the steer option's model (steer=kinematic_car or
# steer=kinematic_single_track), as Bench-MR's "FP KPIECE1": OMPL samples controls and durations, benchmr's compiled
# model integrates each propagation step and tests it for collision; stops at its first solution.
# params: OMPL's declared parameters at their OMPL defaults; the ompl wheel binds setters only for control RRT's.
_target_: benchmr.backends.ompl.control.OmplControlPlanner
ompl_name: KPIECE1
params:
  goal_bias: 0.05              # (no setter in the wheel for control KPIECE1: defaults only)
  border_fraction: 0.8
  bad_score_factor: 0.45
  good_score_factor: 0.9
  max_close_samples: 30
sampler: uniform              # the only choice: it draws no states
propagation_step_size: 0.1    # s per propagation step (Bench-MR: setPropagationStepSize(0.1))
min_control_duration: 2       # propagation steps (Bench-MR: setMinMaxControlDuration(2, 10))
max_control_duration: 10      # propagation steps

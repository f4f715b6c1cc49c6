# OMPL's control EST with forward propagation of the steer option's model (steer=kinematic_car or
# steer=kinematic_single_track), as Bench-MR's "FP EST": OMPL samples controls and durations, benchmr's compiled
# model integrates each propagation step and tests it for collision; stops at its first solution.
# params: OMPL's declared parameters at their OMPL defaults; the ompl wheel binds setters only for control RRT's.
_target_: benchmr.backends.ompl.control.OmplControlPlanner
ompl_name: EST
params:
  goal_bias: 0.05              # probability of sampling the goal (no setter in the wheel: default only)
  range: 0.0                   # 0: chosen at setup (no setter in the wheel: default only)
sampler: uniform              # the only choice: its samples only aim a one-control directed sampler, which ignores them
propagation_step_size: 0.1    # s per propagation step (Bench-MR: setPropagationStepSize(0.1))
min_control_duration: 2       # propagation steps (Bench-MR: setMinMaxControlDuration(2, 10))
max_control_duration: 10      # propagation steps

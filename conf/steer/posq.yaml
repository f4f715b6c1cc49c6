# POSQ (Palmieri & Arras 2014): a closed-loop, bidirectional extend function for differential-drive robots; the
# curve is the control law's roll-out at time step dt. Gains and step are Bench-MR's steer.posq.* (alpha, phi,
# rho, v, v_max, rho_end_condition, dt, axis_length). No minimum turning radius (unicycle kinematics): it ignores
# the robot's turning radius. Fixed against Bench-MR: stops when the goal is nearer than rho_end (Bench-MR: 1 m),
# the distance is the whole roll-out's length (Bench-MR: its last step), the loop is bounded by max_steps.
_target_: benchmr.steering.posq.PosqSteer
k_alpha: 3.0          # gain on the bearing error alpha
k_beta: -1.0          # gain on beta (Bench-MR's posq.phi)
k_rho: 1.0            # gain on the distance rho
k_v: 1.0              # tanh gain of the speed
v_max: 1.0            # m/s, largest wheel speed
rho_end: 0.005        # m, the roll-out stops once the goal is nearer
dt: 0.1               # s, integration time step
axis_length: 0.54     # m, distance between the wheels
max_steps: 20000      # bound on integration steps (2000 s); a roll-out that reaches it has no curve

# Bench-MR's forward propagation 1: the kinematic single-track model (CommonRoad KS), state (x, y, θ, v, δ),
# controls a (m/s²) and δ̇ (rad/s): the kinematic car's equations with v̇ = a and δ̇ integrated (v and δ stay
# in their bounds), RK4 at a fixed step. Start and goal are at rest (v = δ = 0). Only the fp_* planners plan
# with it: it cannot follow the curvature jumps of pose-to-pose steer curves.
_target_: benchmr.dynamics.steer.KinematicSingleTrackSteer
wheelbase: ${robot.wheelbase}   # m, from the robot config (Bench-MR: forwardpropagation.car_length 1.1)
speed: [-1.5, 1.5]              # m/s, bounds of the state v
steering_angle: [-1.5, 1.5]     # rad, bounds of the state δ
acceleration: [-1.5, 1.5]       # m/s², bounds of the control a
steering_rate: [-1.5, 1.5]      # rad/s, bounds of the control δ̇
integration_step: 0.01          # s, the fixed RK4 step (OMPL's ODE solver default)

# Bench-MR's forward propagation 0: the kinematic car, state (x, y, θ), controls v (m/s) and δ (rad),
# ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan δ / L, integrated with RK4 at a fixed step. The fp_* planners propagate
# it; geometric planners join poses by Reeds-Shepp curves of its minimum turning radius L / tan(max |δ|),
# which the car drives exactly (0.078 m with Bench-MR's bounds).
_target_: benchmr.dynamics.steer.KinematicCarSteer
wheelbase: ${robot.wheelbase}   # m, from the robot config (Bench-MR: forwardpropagation.car_length 1.1)
speed: [-1.5, 1.5]              # m/s, bounds of the control v
steering_angle: [-1.5, 1.5]     # rad, bounds of the control δ
integration_step: 0.01          # s, the fixed RK4 step (OMPL's ODE solver default)

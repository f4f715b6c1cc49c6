# OMPL PathSimplifier::smoothBSpline, Bench-MR's "B-Spline" with its defaults. Re-validated with OMPL's path.check().
_target_: benchmr.backends.ompl.smoothers.BSplineSmoother
max_steps: 5        # subdivision and smoothing rounds
min_change: 0.005   # stop once a round moves the path by less than this (state-space distance, m)

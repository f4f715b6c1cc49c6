# OMPL PathSimplifier::simplifyMax: shortcuts, better goals, B-spline (metric spaces only), vertex reduction and
# collapsing, repeated until nothing changes (Bench-MR's "SimplifyMax"). Re-validated with OMPL's path.check().
_target_: benchmr.backends.ompl.smoothers.SimplifyMaxSmoother

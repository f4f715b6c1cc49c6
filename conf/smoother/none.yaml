# No post-smoothing: the planner's path is evaluated as it is.
_target_: benchmr.smoothers.none.NoSmoother

# CHOMP (Ratliff et al. 2009) on the environment's distance field, with Bench-MR's parameters. Its output is a
# sequence of positions; benchmr gives them headings along the path. It ignores the footprint and turning radius:
# the smoothed path is re-checked densely like every other path.
_target_: benchmr.smoothers.chomp.ChompSmoother
nodes: 100              # free nodes of the trajectory (the two ends stay fixed)
alpha: 0.05             # step size of the covariant gradient step
epsilon: 4.0            # m; obstacles closer than this cost
gamma: 0.8              # weight of the obstacle term against smoothness
error_tolerance: 1.0e-6 # stop once the total cost changes by less than this
max_iterations: 1500

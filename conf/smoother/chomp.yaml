# CHOMP (Ratliff et al. 2009; Zucker et al., IJRR 2013) on the environment's distance field, with Bench-MR's
# parameters and the robot's body as circles (as the IJRR paper's spheres): each circle costs by the distance field
# at its centre minus its radius. Its output is a sequence of positions; benchmr gives them headings along the path
# (a cusp keeps the body's heading). It ignores the turning radius: the smoothed path is re-checked densely like
# every other, and when CHOMP's optimum collides the last iterate found collision free is returned.
_target_: benchmr.smoothers.chomp.ChompSmoother
nodes: 100              # free nodes of the trajectory (the two ends stay fixed)
alpha: 0.05             # step size of the covariant gradient step
epsilon: 4.0            # m; obstacles closer than this cost
gamma: 0.8              # weight of the obstacle term against smoothness
error_tolerance: 1.0e-6 # stop once the total cost changes by less than this
max_iterations: 1500
circles: 4              # circles covering a polygon footprint along its long axis (benchmr's; a point is one circle)
check_every: 10         # iterations between collision checks of the iterate (benchmr's)

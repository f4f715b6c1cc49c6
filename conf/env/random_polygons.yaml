# A random polygon world ("asteroid field", Bench-MR's PolygonMazeGenerator): random convex obstacles on a
# jittered lattice over [0, 100) m², as in Bench-MR's "Polygon Maze Generation" notebook, planned from
# (10, 10, 45°) to (90, 82, 45°). The seed is the run's; obstacles within keep_free_radius of the start or
# goal position are removed, so any robot with a circumscribed radius up to that is free there.
_target_: benchmr.environments.random_polygons.RandomPolygonWorld
seed: ${seed}
bounds: [0.0, 0.0, 100.0, 100.0]   # [x_min, y_min, x_max, y_max], m
placement: lattice                 # lattice | uniform
spacing: 15.0                      # m between lattice sites
jitter: 5.0                        # m, std of each site's offset
count: 40                          # candidates for placement=uniform
density: 1.0                       # probability that a candidate obstacle is kept
num_points: 10                     # random points whose convex hull is one obstacle
min_width: 0.5                     # m, pushed out from the obstacle's centre in x
min_height: 0.5                    # m, in y
std_width: 2.0                     # m, std of the points in x
std_height: 2.0                    # m, in y
start: [10.0, 10.0, 0.7853981633974483]   # [x m, y m, yaw rad]
goal: [90.0, 82.0, 0.7853981633974483]
keep_free_radius: 3.0              # m
resolution: 0.2                    # m
index_cell_size: null              # m; null: about the mean edge length

# The University of Freiburg building 079 SLAM map, thresholded as in Bench-MR's "Image Grid Maze" notebook:
# the 911 x 368 image resized to 455 x 184 cells of 1 m (half size), occupied iff luminance <= 0.98. The start
# and goal are the notebook's poses (m, m, rad). The goal is free for a point but not for the car at any heading
# (clearance 0.5 m); the nearest car-free pose with yaw 0 is [375.5, 140.5, 0.0].
_target_: benchmr.environments.image_grid.ImageGrid
source: freiburg.png
occupancy_threshold: 0.98
width: 455
height: 184
cell_size: 1.0
start: [92.5, 110.0, 0.0]
goal: [373.0, 140.0, 0.0]

# The Intel Research Lab (Seattle) SLAM map, thresholded as in Bench-MR's "Image Grid Maze" notebook:
# resized to 150 x 150 cells of 1 m, a cell is occupied iff its luminance is <= 0.98 (light grey "unknown"
# counts as occupied). The start and goal are the notebook's poses (m, m, rad).
_target_: benchmr.environments.image_grid.ImageGrid
source: intel-lab.png
occupancy_threshold: 0.98
width: 150
height: 150
cell_size: 1.0
start: [25.0, 115.0, 0.0]
goal: [117.5, 20.0, 0.0]

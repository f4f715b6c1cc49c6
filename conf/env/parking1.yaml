# Bench-MR's parking1 (forward parking): rows of parked cars either side of a lane, drawn in
# polygon_mazes/parking1.svg (18.7 m × 14.4 m; 13 obstacles). Robot: car. Pick a pair with env.scenario=0..4.
#
# Poses. Pair 0 is the pair of Bench-MR's "Polygon Worlds Testing" notebook and documentation. Bench-MR's
# "Benchmark Polygon Worlds" notebook listed five other pairs (inventory §4) that do not fit the shipped
# drawing as Bench-MR reads it (y_world = -y_svg, the group's translate applied): (0, -2.27, 0|3.14) puts the
# car on the top-left parked car and past the drawing's left edge, (7.72, -7.72, -1.58) on the middle
# obstacle, (15, -2.27, 0|3.14) on three parked cars; only (10, -7.72, 1.58) is free. Pairs 1-4 are benchmr's
# replacements: they keep that notebook's pattern (lane start, slot A, the slot beside it, lane end) with the
# positions moved into the drawing's lane (y = -7.27) and its free bottom slots (x = 9 and x = 12). All ten
# poses are collision free for the car (tests/environments/test_polygon.py checks them).
#
# Bounds: the drawing has no outer wall; the bounding box of the obstacles is widened by 1 m (`margin`) so
# that the car's body may overhang the outermost parked cars' line, as in Bench-MR (which bounded only the
# pose's position); pair 0's start needs 0.13 m of it.
_target_: benchmr.environments.svg_world.SvgWorld
source: parking1.svg
scenario: 0
scaling: 1.0
margin: 1.0
bounds: null
resolution: 0.2
index_cell_size: null
start: null
goal: null
poses:  # [x m, y m, yaw rad]
  - {start: [2.0, -7.27, 0.0], goal: [9.0, -11.72, -1.58]}      # lane -> slot A, nose in (Bench-MR's docs)
  - {start: [9.0, -11.72, -1.58], goal: [2.0, -7.27, 3.14]}     # slot A -> back to the lane start
  - {start: [9.0, -11.72, -1.58], goal: [12.0, -11.72, 1.58]}   # slot A -> slot B beside it, reversed in
  - {start: [9.0, -11.72, -1.58], goal: [16.0, -7.27, 0.0]}     # slot A -> lane end
  - {start: [16.0, -7.27, 3.14], goal: [9.0, -11.72, -1.58]}    # lane end -> slot A

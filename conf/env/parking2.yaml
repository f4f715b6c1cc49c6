# Bench-MR's parking2 (backward parking): parked cars either side of a lane, drawn in
# polygon_mazes/parking2.svg (19.3 m × 14.3 m; 16 obstacles). Robot: car. Pick a pair with env.scenario=0..4.
#
# Poses. Pair 0 is the pair of Bench-MR's "Polygon Worlds Testing" notebook and documentation. Bench-MR's
# "Benchmark Polygon Worlds" notebook listed five other pairs (inventory §4) that do not fit the shipped
# drawing: (0, -2.27, 0|3.14) puts the car on the top-left parked car and past the drawing's left edge,
# (10.91, 2.73, 1.57) above the drawing, (13.5, -7, 1.57) on a parked car. Pairs 1-4 are benchmr's
# replacements: they keep that notebook's pattern (lane start S, top slot P, bottom slot Q: S->P, P->S, S->Q,
# Q->S, Q->P) with S, P and Q moved into the drawing's lane (y = -7.27) and its free slots (top x = 12,
# bottom x = 14.7). All ten poses are collision free for the car (tests/environments/test_polygon.py).
#
# Bounds: the drawing has no outer wall; the obstacles' bounding box is widened by 1 m (`margin`).
_target_: benchmr.environments.svg_world.SvgWorld
source: parking2.svg
scenario: 0
scaling: 1.0
margin: 1.0
bounds: null
resolution: 0.2
index_cell_size: null
start: null
goal: null
poses:  # [x m, y m, yaw rad]
  - {start: [2.5, -7.27, 0.0], goal: [12.0, -3.0, -1.57]}       # lane -> top slot, nose in (Bench-MR's docs)
  - {start: [12.0, -3.0, -1.57], goal: [2.5, -7.27, 3.14]}      # top slot -> back to the lane start
  - {start: [2.5, -7.27, 0.0], goal: [14.7, -11.7, 1.57]}       # lane -> bottom slot, reversed in
  - {start: [14.7, -11.7, 1.57], goal: [2.5, -7.27, 3.14]}      # bottom slot -> back to the lane start
  - {start: [14.7, -11.7, 1.57], goal: [12.0, -3.0, -1.57]}     # bottom slot -> top slot

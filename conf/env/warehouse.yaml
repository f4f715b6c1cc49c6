# Bench-MR's warehouse: four long shelves with pallets around them inside outer walls, drawn in
# polygon_mazes/warehouse.svg (85.8 m × 80.5 m; 88 obstacles). Robot: warehouse_robot. Pick a pair with
# env.scenario=0..4.
#
# Poses. Pair 0 is the pair of Bench-MR's "Polygon Worlds Testing" notebook and documentation. Bench-MR's
# "Benchmark Polygon Worlds" notebook listed five other pairs (inventory §4) that do not fit the shipped
# drawing: (-2.5, 4.55), (65, 2.5), (-2.5, -55) and (55, 5.5) lie outside the walls, (14.5, -28), (48, -28),
# (65, -55), (14.5, 0), (3, -5) and (66, -5) on shelves, pallets or walls. Pairs 1-4 are benchmr's
# replacements with the same kinds of problems (corner to corner, aisle to aisle, aisle to the top), placed
# on the drawing's open floor and in its aisles. All ten poses are collision free for the warehouse robot
# (tests/environments/test_polygon.py).
_target_: benchmr.environments.svg_world.SvgWorld
source: warehouse.svg
scenario: 0
scaling: 1.0
margin: 0.0
bounds: null
resolution: 0.2
index_cell_size: null
start: null
goal: null
poses:  # [x m, y m, yaw rad]
  - {start: [7.5, -10.0, -1.58], goal: [76.5, -10.0, 1.58]}     # top left -> top right (Bench-MR's docs)
  - {start: [7.5, -66.0, 0.0], goal: [76.5, -10.0, 1.58]}       # bottom left -> top right
  - {start: [26.75, -38.0, 1.58], goal: [60.0, -38.0, 1.58]}     # first aisle -> third aisle
  - {start: [60.0, -66.0, 3.14], goal: [26.5, -10.0, 1.58]}    # below the third aisle -> top, between pallets
  - {start: [7.5, -30.0, -1.58], goal: [78.5, -40.0, 1.58]}     # left aisle -> right aisle

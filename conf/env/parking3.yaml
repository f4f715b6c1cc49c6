# Bench-MR's parking3 (parallel parking): a lane between two rows of parallel-parked cars, drawn in
# polygon_mazes/parking3.svg (36.6 m × 26.6 m; 18 obstacles). Robot: car. Pick a pair with env.scenario=0..4.
#
# Poses. Pair 0 is the pair of Bench-MR's "Polygon Worlds Testing" notebook and documentation. Bench-MR's
# "Benchmark Polygon Worlds" notebook listed five other pairs (inventory §4) that do not fit the shipped
# drawing: all its poses, (15.45, -2.27), (3.4, 0.34), (5, -2.27), (19.5, -6), (19.5, -2.5), (4.5, 0.5), lie
# on the top wall (and the last two above the drawing). Pairs 1-4 are benchmr's replacements, keeping its
# pattern (lane -> slot, slot -> lane, slot -> slot) between the lane's west end (3.82, -13), the free top
# slot (13.5, -9.3) and the free bottom slot (29, -15.5). All ten poses are collision free for the car
# (tests/environments/test_polygon.py).
#
# Bounds: the obstacles' bounding box widened by 1 m (`margin`), as the other parking worlds.
_target_: benchmr.environments.svg_world.SvgWorld
source: parking3.svg
scenario: 0
scaling: 1.0
margin: 1.0
bounds: null
resolution: 0.2
index_cell_size: null
start: null
goal: null
poses:  # [x m, y m, yaw rad]
  - {start: [3.82, -13.0, 0.0], goal: [29.0, -15.5, 0.0]}       # lane -> bottom slot (Bench-MR's docs)
  - {start: [29.0, -15.5, 0.0], goal: [3.82, -13.0, 3.14]}      # bottom slot -> back to the lane's west end
  - {start: [3.82, -13.0, 0.0], goal: [13.5, -9.3, 0.0]}        # lane -> top slot
  - {start: [13.5, -9.3, 3.14], goal: [3.82, -13.0, 3.14]}      # top slot -> lane's west end
  - {start: [13.5, -9.3, 0.0], goal: [29.0, -15.5, 0.0]}        # top slot -> bottom slot

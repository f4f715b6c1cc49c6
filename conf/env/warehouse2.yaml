# Bench-MR's warehouse2: shelves, pallet rows and a dividing wall with one passage, drawn in
# polygon_mazes/warehouse2.svg (124.5 m × 81.3 m; 80 obstacles). Robot: warehouse_robot. Pick a pair with
# env.scenario=0..4.
#
# Poses. Bench-MR gives one pair for this world (its "Polygon Worlds Testing" notebook and documentation):
# pair 0. Pairs 1-4 were designed for benchmr (Bench-MR has none): the reverse of pair 0, corner to corner,
# and two crossings of the dividing wall's passage between shelf lanes. All ten poses are collision free for
# the warehouse robot.
_target_: benchmr.environments.svg_world.SvgWorld
source: warehouse2.svg
scenario: 0
scaling: 1.0
margin: 0.0
bounds: null
resolution: 0.2
index_cell_size: null
start: null
goal: null
poses:  # [x m, y m, yaw rad]
  - {start: [7.5, -10.0, -1.58], goal: [116.0, -70.0, -1.58]}   # top left -> bottom right (Bench-MR's docs)
  - {start: [116.0, -70.0, 1.58], goal: [7.5, -10.0, 1.58]}     # bottom right -> top left
  - {start: [7.5, -75.0, 0.0], goal: [116.0, -10.0, 1.58]}      # bottom left -> top right
  - {start: [30.0, -23.5, 0.0], goal: [100.0, -41.0, 0.0]}      # lane between shelves 1 and 2 -> pallet lane
  - {start: [100.0, -73.5, 3.14], goal: [30.0, -40.5, 3.14]}    # below the pallets -> lane between shelves 2 and 3

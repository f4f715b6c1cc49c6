# The Moving AI street map Denver_1_256 (256 x 256 cells of 1 m) with one problem of its .scen file (see
# moving_ai.yaml); sweep env.scenario to run several rows, e.g. env.scenario='range(-5,0)' for the last five.
_target_: benchmr.environments.moving_ai.MovingAiGrid
map: Denver_1_256.map
scenarios: null
scenario: -1
bucket: null
cell_size: 1.0
border: false
start_yaw: 0.0
goal_yaw: 0.0
start: null
goal: null

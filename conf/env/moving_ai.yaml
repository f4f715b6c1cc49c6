# A Moving AI street map (Sturtevant 2012) with one start/goal problem of its .scen file; the problem's optimal
# 8-connected length (no corner cutting) is the run's reference length. Bench-MR's Moving AI notebook runs the
# last five rows of Berlin_0_256 with the point robot and no border: sweep env.scenario='range(-5,0)'.
# Cells are 1 m; x is the map column, y the row counted from the bottom (the file's rows flipped).
_target_: benchmr.environments.moving_ai.MovingAiGrid
map: Berlin_0_256.map      # shipped name or path of a .map file
scenarios: null            # the .scen file; null: <map>.scen beside the map or shipped
scenario: -1               # row of the .scen file from 0 (negative from the end), within `bucket` if given
bucket: null
cell_size: 1.0             # m per cell
border: false              # pad the map with one blocked cell on each side
start_yaw: 0.0             # rad (the scenario files give positions only)
goal_yaw: 0.0              # rad
start: null                # explicit [x, y, yaw] (m, m, rad) instead of the scenario's, with `goal`
goal: null

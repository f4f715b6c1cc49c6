# AD* (Likhachev et al. 2005) as SBPL runs it on a static map: ARA*'s anytime search, backward from the
# goal states to the start; benchmr's own compiled code. Ignores the run's steer
# function: the path is the primitives' poses (a trajectory), re-checked densely by the run.
_target_: benchmr.planners.lattice.ADStar
primitives: unicycle_0.25.mprim   # a shipped .mprim file (benchmr/data/sbpl_mprim) or a path; Bench-MR's default
generate: null     # or generated primitives instead: {turning_radius: 4.0, resolution: 0.25, headings: 16,
                   #   forward: true, backward: true, turn_in_place: true} (m, m, count)
nominal_speed: 0.2                # m/s, SBPL's cost: time = length / speed (Bench-MR's sbpl.forward_velocity)
time_to_turn_45_degs: 0.6         # s, turns in place (Bench-MR's sbpl.time_to_turn_45_degs_in_place)
heuristic: euclidean              # euclidean (distance over the speed, SBPL's) or dijkstra (heading-free lattice
                                  #   relaxation with obstacles: more informed, but slower to a first solution)
initial_epsilon: 3.0              # Bench-MR's sbpl.initial_solution_eps
epsilon_decrement: 0.2            # SBPL's step between iterations
search_until_first_solution: false  # Bench-MR: false (search for the whole time limit)
goal_tolerance_x: null            # m, a goal box with goal_tolerance_y; null: the scenario's goal radius
goal_tolerance_y: null
goal_tolerance_theta: null        # rad; null: the scenario's heading tolerance

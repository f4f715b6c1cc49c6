# benchmr's own SPARS2 (Dobson & Bekris, "Improving sparse roadmap spanners", ICRA 2013; OMPL's SPARStwo),
# compiled: SPARS without the dense graph; the quality (spanner) test uses interface points stored per sparse node
# and pair of its neighbours. Distances, edges and motion checks are the steer function's own (any compiled
# two-way steer function: dubins, cc_dubins and posq are refused). One query per run, as OMPL's solve(): start and
# goal are the first guards; the roadmap grows until max_failures consecutive samples add nothing or the time limit
# (or, with the objective's stop_at_first_solution, until start and goal connect), then the path is the shortest
# through the sparse graph. The record's planner_parameters.roadmap keeps the sizes. Parameters named and
# defaulted as OMPL's SPARStwo.
_target_: benchmr.planners.spars.NativeSPARS2
stretch_factor: 3.0           # t > 1: the spanner's stretch
sparse_delta_fraction: 0.25   # Δ, the sparse visibility range, as a fraction of the bounds' diagonal
dense_delta_fraction: 0.001   # δ, the range of the interface points' witnesses, as a fraction of the bounds' diagonal
max_failures: 5000            # consecutive samples that add nothing and end the growth
max_nodes: 100000             # the growth stops (and says so) at about this many sparse nodes
max_iterations: 0             # stop after this many iterations (0: no limit)
sampler: uniform              # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)

# benchmr's own SPARS (Dobson, Krontiris & Bekris, "Sparse roadmap spanners", WAFR 2012; OMPL's SPARS), compiled:
# a sparse roadmap grown by its coverage, connectivity, interface and quality criteria, the quality (spanner)
# test judged on a dense graph of every sample; distances, edges and motion checks are the steer function's own
# (any compiled two-way steer function: dubins, cc_dubins and posq are refused). One query per run, as OMPL's
# solve(): start and goal are the first guards; the roadmap grows until max_failures consecutive samples add
# nothing or the time limit (or, with the objective's stop_at_first_solution, until start and goal connect), then
# the path is the shortest through the sparse graph. The record's planner_parameters.roadmap keeps the sizes.
# Parameters named and defaulted as OMPL's SPARS.
_target_: benchmr.planners.spars.NativeSPARS
stretch_factor: 3.0           # t > 1: the spanner's stretch (roadmap paths <= t x the dense graph's)
sparse_delta_fraction: 0.25   # Δ, the sparse visibility range, as a fraction of the bounds' diagonal
dense_delta_fraction: 0.001   # δ, the interface range, as a fraction of the bounds' diagonal
max_failures: 1000            # consecutive samples that add nothing and end the growth
max_nodes: 100000             # the growth stops (and says so) at about this many sparse nodes
max_iterations: 0             # stop after this many iterations (0: no limit)
sampler: uniform              # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)

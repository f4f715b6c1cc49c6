# OMPL PathSimplifier::reduceVertices: drop the vertices whose neighbours connect directly. Re-validated with
# OMPL's path.check().
_target_: benchmr.backends.ompl.smoothers.ReduceVerticesSmoother
max_steps: 0           # attempts; 0: as many as the path has states
max_empty_steps: 0     # attempts without improvement before stopping; 0: as many as the path has states
range_ratio: 0.33      # largest jump, as a fraction of the path's states

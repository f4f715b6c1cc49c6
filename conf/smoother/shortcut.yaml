# OMPL PathSimplifier::partialShortcutPath (OMPL 1.5's shortcutPath), Bench-MR's "Shortcut" with its defaults.
# The result is re-validated with OMPL's path.check().
_target_: benchmr.backends.ompl.smoothers.ShortcutSmoother
max_steps: 0           # shortcut attempts; 0: as many as the path has states
max_empty_steps: 0     # attempts without improvement before stopping; 0: as many as the path has states
range_ratio: 0.33      # largest shortcut, as a fraction of the path's states
snap_to_vertex: 0.005  # shortcut ends this close (fraction of the path length) snap to a vertex

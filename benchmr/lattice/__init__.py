"""Lattice planning: SBPL motion primitives, the (x, y, heading) lattice and its heuristics."""

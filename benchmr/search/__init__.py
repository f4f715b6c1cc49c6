"""Graph search building blocks (compiled): the open list, and exact search on occupancy grids."""

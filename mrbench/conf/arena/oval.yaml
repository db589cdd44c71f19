# A stadium-shaped corridor of the ring's width (0.8 m): the outer wall is a stadium of
# 3.0 × 2.0 m (radius 1.0 m, straights 1.0 m), the island one of 1.4 × 0.4 m (radius 0.2 m,
# the same straights), so both are concentric. Centre line 5.77 m long.
kind: oval
outer_length: 3.0
outer_width: 2.0
island_length: 1.4
island_width: 0.4
wall_height: 0.40
wall_thickness: 0.05
origin: 0.0

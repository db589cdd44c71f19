# SPEC §2: rectangular ring, outer walls 3.0 × 2.0 m, island 1.4 × 0.4 m → corridor 0.8 m wide.
# Centre line 2.2 × 1.2 m, 6.8 m long: ~140 steps of a fast robot per lap.
kind: ring
outer_length: 3.0     # m, along x
outer_width: 2.0      # m, along y
island_length: 1.4    # m
island_width: 0.4     # m
wall_height: 0.40     # m
wall_thickness: 0.05  # m
origin: 0.5           # m: s = 0 lies this far clockwise from the left end of the top straight

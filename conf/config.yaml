# mrbench primary config. Compose with `mrbench arena` / `mrbench.env.make_env`;
# each group below is one axis of variation (SPEC §3).
defaults:
  - arena: ring
  - robots: paper
  - reward: paper
  - camera: pybullet
  - _self_

seed: 0

# The test run of §4.1 (SPEC §2 for the jitter).
test:
  max_steps: 500          # a test run ends at the first collision or after this many steps
  jitter_xy: 0.02         # m, uniform ±, applied to each start point
  jitter_yaw_deg: 3.0     # deg, uniform ±

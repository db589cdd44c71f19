# mrbench primary config. Compose with `mrbench arena` / `mrbench.env.make_env`;
# each group below is one axis of variation (SPEC §3).
defaults:
  - arena: ring
  - robots: paper
  - reward: paper
  - camera: pybullet
  - agent: dqn
  - curriculum: none
  - _self_

seed: 0
device: cpu       # torch device of the learners: cpu or cuda
threads: 1        # torch threads per trial (one trial per core beats one trial on two)

train:
  steps: 30000    # SPEC §2: three-robot training steps (curriculum stage 1 comes on top)
  window: 500     # §4.2: training metrics per this many steps (Fig. 6)
  eval_every: 500 # §4.1: after the warm-up and then every this many steps, an evaluation
  eval_runs: 10   # §4.1: test runs per evaluation

# The test run of §4.1 (SPEC §2 for the jitter).
test:
  max_steps: 500          # a test run ends at the first collision or after this many steps
  jitter_xy: 0.02         # m, uniform ±, applied to each start point
  jitter_yaw_deg: 3.0     # deg, uniform ±

# One DQN per robot (§2.1, §2.2, §4.1); values the paper leaves open are SPEC §2's.
gamma: 0.95               # SPEC §2
target_update: 100        # C, in updates (eq. 2); SPEC §2: learned the lone slow robot faster than 500
batch_size: 32            # §4.1
replay_capacity: 100000   # §4.1
# bf16: the update's forward and backward of the online network run their
# convolutions under bf16 autocast (fp32 head, loss and master weights); acting and the
# target network's TD targets stay fp32. Measured, slow robot alone, 10,000 steps, mean
# test-run steps over the evaluations from step 5,000 on (evaluations >= 400 of 11), seeds
# 0/1/2: fp32 138 (1), 280 (4), 384 (7); this bf16 130 (1), 361 (6), 350 (5): as well.
# All-bf16 (acting and targets too) learned worse: 75 (0), 82 (0), 362 (7); bf16 update
# and TD targets (acting fp32), 12.9 → 10.7 ms per update, too: 153 (2), 119 (1), 287 (3).
# Curves: reports/dev/precision_slow_alone.png. fp32: the exact reference.
# auto (default): bf16 only where the CPU runs it natively (AVX-512 BF16 or AMX); elsewhere
# it is emulated and slower than fp32 (73.5 against 27.8 ms per update on a Xeon without
# them, 304 against 42 ms on an AVX2-only EPYC: reports/dev/bench_epyc-avx2_2026-12-16.json), so fp32.
# The choice and its reason go into each trial's meta.json (mrbench/machine/__init__.py).
precision: auto
update_together: auto     # one batched update of all learning robots (mrbench/learn/group.py): auto = on CUDA
warmup: 500               # §4.1: a robot's first learning steps only collect experience
epsilon:                  # §4.1: linear, per robot, over its own learning steps from its first (warm-up included)
  start: 0.1
  end: 0.0
  steps: 12500
optimizer:                # RMSpropGraves (Graves 2013, as in Chainer); SPEC §2
  lr: 2.5e-4
  alpha: 0.95
  momentum: 0.0
  # Inside the square root. SPEC §2 had 0.01; measured here on the slow robot alone, 10,000
  # steps (pybullet camera), mean test-run steps over the evaluations from step 5,000 on (evaluations with a
  # mean >= 400 of 11): eps 0.01: seed 0 159 (1), seed 1 75 (0), seed 2 124 (0);
  # eps 1e-4 (Graves 2013's value, Chainer's default): seed 0 307 (5), seed 1 318 (4),
  # seed 2 357 (7). Curves: reports/dev/slow_alone.png.
  # 0.01 swamps this network's small squared gradients and slows learning, so 1e-4.
  eps: 1.0e-4
network:                  # §4.1; hidden layer and ReLU: SPEC §2
  filters: 32
  kernel: 8
  pool: 2
  hidden: 256
  # false: each max-pool floors and drops an odd last row or column, so no Q-value reads
  # the image's last 2 rows and 3 columns (the road just ahead). true: Chainer's
  # max_pooling_2d default (cover_all=True; the paper's optimizer is Chainer's), PyTorch's
  # ceil_mode: the whole image, a 32 × 2 × 7 feature map instead of 32 × 1 × 6.
  cover_all: false

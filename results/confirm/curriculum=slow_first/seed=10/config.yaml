arena:
  kind: ring
  outer_length: 3.0
  outer_width: 2.0
  island_length: 1.4
  island_width: 0.4
  wall_height: 0.4
  wall_thickness: 0.05
  origin: 0.5
robots:
  diameter: 0.22
  height: 0.34
  agents:
    slow: 0.5
    fast_1: 1.0
    fast_2: 1.0
  actions:
  - - 0.048
    - 0.0
    - 0.0
  - - 0.032
    - 0.0
    - 0.0
  - - 0.016
    - 0.0
    - 0.0
  - - 0.027
    - 0.0012
    - -5.2
  - - 0.027
    - -0.0012
    - 5.2
  noise:
    translation: 0.03
    rotation_deg: 0.3
  sensors:
    count: 8
    range: 1.0
  restart:
    backup: 0.1
    rotate_deg: 30.0
    turn: clockwise
  contact: maker
reward:
  far_distance: 0.15
  far_by_action:
  - 15.0
  - 10.0
  - 5.0
  - 10.0
  - 10.0
  collision: -20.0
  otherwise: 0.0
  profit_sharing:
    k: 5
    beta: 0.7
camera:
  backend: raycast
  width: 48
  height: 27
  hfov_deg: 120.0
  mount_height: 0.3
  mount_gap: 0.005
  pitch_deg: 15.0
  near: 0.01
  far: 6.0
  pixels:
    road: 255
    robot: 127
    other: 0
    island: 63
agent:
  gamma: 0.95
  target_update: 100
  batch_size: 32
  replay_capacity: 100000
  warmup: 500
  precision: fp32
  update_together: auto
  epsilon:
    start: 0.1
    end: 0.0
    steps: 12500
  optimizer:
    lr: 0.00025
    alpha: 0.95
    momentum: 0.0
    eps: 0.0001
  network:
    filters: 32
    kernel: 8
    pool: 2
    hidden: 256
    cover_all: false
curriculum:
  name: slow_first
  scale: 1.0
  hand_over: last
  stages:
  - name: slow_alone
    steps: 10000
    present:
    - slow
    learning:
    - slow
    restart_epsilon: false
  - name: slow_frozen
    steps: 6000
    present: null
    learning:
    - fast_1
    - fast_2
    restart_epsilon: false
  - name: all_learning
    steps: null
    present: null
    learning: null
    restart_epsilon: false
seed: 10
device: cpu
threads: 1
train:
  steps: 30000
  window: 500
  eval_every: 500
  eval_runs: 10
test:
  max_steps: 500
  jitter_xy: 0.02
  jitter_yaw_deg: 3.0
  heading: clockwise

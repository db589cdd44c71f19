# @package _global_
# The same pipeline at toy size: 2 seeds × the 2 conditions, a few hundred steps each,
# small replay memories; about a minute on 2 cores.
#   mrbench run +experiment=smoke               (make smoke)
run:
  experiment: smoke
  checkpoint_every: 100

train:
  steps: 200
  window: 50
  eval_every: 100
  eval_runs: 3

test:
  max_steps: 60

curriculum:
  scale: 0.01   # fixed stage lengths × 0.01: slow_first's slow robot alone 100 steps, frozen 60

agent:
  warmup: 50
  replay_capacity: 1000
  epsilon:
    steps: 300

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: 0,1
      curriculum: none,slow_first

# @package _global_
# The whole pipeline at test size, a few seconds a trial: the tests compose it
# (tests/conftest.py), and it is the quickest way to try an override end to end.
#   mrbench run +experiment=tiny              one trial (seed 0, no curriculum)
#   mrbench run -m +experiment=tiny           2 seeds × the 2 conditions
run:
  experiment: tiny
  checkpoint_every: 10

train:
  steps: 40
  window: 10
  eval_every: 20
  eval_runs: 2

test:
  max_steps: 20

curriculum:
  scale: 0.002   # slow_first: the slow robot alone 20 steps, frozen 12

agent:
  warmup: 10
  replay_capacity: 100
  batch_size: 4

hydra:
  sweeper:
    params:
      seed: 0,1
      curriculum: none,slow_first

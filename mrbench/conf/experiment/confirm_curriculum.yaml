# @package _global_
# The confirmatory plan's curriculum trials (docs/preregistration.md): seeds 10-19 in the
# paper's world with `slow_first` (10,000 steps of the slow robot alone, then 30,000
# three-robot steps), beside confirm_none's in results/confirm/.
#   mrbench run +experiment=confirm_curriculum
defaults:
  - override /world: paper

run:
  experiment: confirm

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: range(10,20)
      curriculum: slow_first

agent:
  precision: fp32

# @package _global_
# The confirmatory plan's no-curriculum trials (docs/preregistration.md): seeds 10-19 in the
# paper's world, trained to the curriculum's 40,000 environment steps. Their first 30,000
# steps are the paper's no-curriculum condition (a trial's first steps do not depend on
# train.steps); the whole trial is the equal-budget reading of verdict (c).
#   mrbench run +experiment=confirm_none        (make confirm runs it and confirm_curriculum)
defaults:
  - override /world: paper

run:
  experiment: confirm

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: range(10,20)
      curriculum: none
      train.steps: 40000

agent:
  precision: fp32

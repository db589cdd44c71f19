# @package _global_
# The paper's world, without curriculum, with the curriculum's whole budget: 40,000
# three-robot steps, as many environment steps as a curriculum trial runs (its 10,000 of
# the slow robot alone and 30,000 with all robots; SPEC §2 gives both paper conditions
# 30,000 three-robot steps). Verdict (c) reads three-robot steps; at equal environment steps
# (10,500-30,000) the curriculum's lead is -8.2 [-55.6, +36.4] (reports/paper_world/summary.md,
# "Verdict (c) in each world"). These trials ask whether it leads at an equal budget: they
# land in results/paper_world's experiment as the condition
# `curriculum=none,train.steps=40000`, and its report sets their final scores beside the
# paper's two conditions on the same seeds.
#   mrbench run +experiment=budget          (10 trials, about 4-5 h on 2 cores)
defaults:
  - override /world: paper

run:
  experiment: paper_world

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: range(0,10)
      curriculum: none
      train.steps: 40000

agent:
  precision: fp32

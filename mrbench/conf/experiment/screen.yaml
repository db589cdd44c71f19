# @package _global_
# The screen of the world's rules: each reading of the paper's world (conf/world/) on 5 seeds without
# curriculum, fp32 like the paper experiment; the first world's seeds 0-4 of
# results/curriculum/ are the baseline:
#   mrbench run +experiment=screen
run:
  experiment: screen

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: range(0,5)
      world: clockwise,maker,cover_all

agent:
  precision: fp32

# @package _global_
# The paper's comparison (§4.2): 10 seeds × {no curriculum, curriculum}, as one multirun.
#   mrbench run +experiment=curriculum          (make reproduce)
run:
  experiment: curriculum

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: range(0,10)
      curriculum: none,slow_first

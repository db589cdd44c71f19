# @package _global_
# The paper's comparison (§4.2) in the paper's world (conf/world/paper.yaml: the restart
# turns clockwise, a contact is charged to the robot that made it): 10 seeds ×
# {no curriculum, curriculum}, beside the first world's (+experiment=curriculum).
#   mrbench run +experiment=paper_world          (make reproduce)
defaults:
  - override /world: paper

run:
  experiment: paper_world

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: range(0,10)
      curriculum: none,slow_first

# One precision for all 20 trials, whatever CPU each runs on (as +experiment=curriculum).
agent:
  precision: fp32

# @package _global_
# The paper's comparison (§4.2) in the first world (results/curriculum/): 10 seeds ×
# {no curriculum, curriculum}, as one multirun. The paper's world: +experiment=paper_world.
#   mrbench run +experiment=curriculum          (make reproduce EXPERIMENT=curriculum)
defaults:
  - override /world: first   # results/curriculum/'s world (conf/world/first.yaml)

run:
  experiment: curriculum

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: range(0,10)
      curriculum: none,slow_first

# One precision for all 20 trials, whatever CPU each runs on: fp32 is the exact reference
# and the only one native everywhere (bf16 is emulated, 1.7x slower than fp32, on CPUs
# without AVX-512 BF16 or AMX, such as the Intel Xeon and the AVX2-only AMD EPYC seen here).
agent:
  precision: fp32

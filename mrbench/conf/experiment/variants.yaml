# @package _global_
# Two further readings of the curriculum (§2.3, §4.2), each on 5 seeds, fp32 like the
# paper experiment. Their trials go into the paper experiment's folder as two more
# conditions, so `mrbench report` draws and tabulates them beside none and slow_first:
#   mrbench run +experiment=variants
# The archive (results/) has the ε-restarted reading on seeds 5-8 as well, which tests its
# lead in the final networks' retests (on 8 seeds it does not hold: reports/curriculum/summary.md):
#   mrbench run +experiment=variants 'seed=range(5,9)' curriculum=slow_first_eps
defaults:
  - override /world: first   # results/curriculum/'s world (conf/world/first.yaml)

run:
  experiment: curriculum

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: range(0,5)
      curriculum: slow_first_best,slow_first_eps

agent:
  precision: fp32

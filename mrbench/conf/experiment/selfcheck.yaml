# @package _global_
# A self-check in about half an hour on 2 cores: the first 4,000 environment steps of 2
# seeds × the paper's two conditions in the paper's world. They are the first steps of the
# trials `make reproduce` runs (run.* is not part of a trial's config), so it resumes them.
#   mrbench run +experiment=selfcheck             (make selfcheck, which then runs
#   mrbench compare runs/paper_world results/paper_world on the steps both cover)
defaults:
  - override /world: paper

run:
  experiment: paper_world
  stop_at: 4000

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      seed: 0,1
      curriculum: none,slow_first

agent:
  precision: fp32

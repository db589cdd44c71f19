# A reading of §2.3 (+experiment=variants): the slow robot is frozen with "the parameter
# values of DQN which were acquired through the initial learning" taken as its
# best-evaluated network of stage 1, not its last. The report's hand-over table
# (reports/curriculum/summary.md) sets each seed's handed-over network beside the
# curriculum's final score.
defaults:
  - slow_first
  - _self_

name: slow_first_best
hand_over: best

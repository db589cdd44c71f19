# A reading of §2.3 for issue 11's variants: the slow robot is frozen with "the parameter
# values of DQN which were acquired through the initial learning" taken as its
# best-evaluated network of stage 1, not its last. Its last solo evaluations on seeds 0–5
# scored 77.7 / 77.0 / 500 / 469.4 / 500 / 74.8 steps, its best 500 / 180.1 / 500 / 500 /
# 500 / 124.5 (results/curriculum; the report's hand-over table sets each beside the
# curriculum's final score).
defaults:
  - slow_first
  - _self_

name: slow_first_best
hand_over: best

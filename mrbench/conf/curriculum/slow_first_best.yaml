# A reading of §2.3 for issue 11's variants: the slow robot is frozen with "the parameter
# values of DQN which were acquired through the initial learning" taken as its
# best-evaluated network of stage 1, not its last (on seeds 0–2 the last solo evaluation
# scored 77.7 / 77.0 / 500 steps and the curriculum's final scores followed: 69.7 / 80.6 /
# 380.4; results/curriculum, README Results).
defaults:
  - slow_first
  - _self_

name: slow_first_best
hand_over: best

# §2.3, §4.2: the slow robot learns alone first; then it stops learning (acts greedily with
# its learned parameters) while the two fast robots learn; 6,000 steps later it learns again.
# Stage 1's steps are extra (SPEC §2): both conditions have train.steps three-robot steps.
name: slow_first
scale: 1.0           # multiplies the fixed stage lengths (toy-sized experiments)
hand_over: last      # the frozen slow robot acts with its last network (best: its best-evaluated)
stages:
  - name: slow_alone
    steps: 10000
    present: [slow]
    learning: [slow]
  - name: slow_frozen
    steps: 6000
    present: null
    learning: [fast_1, fast_2]
  - name: all_learning
    steps: null
    present: null
    learning: null
    restart_epsilon: false   # true: its ε schedule starts again (curriculum=slow_first_eps)

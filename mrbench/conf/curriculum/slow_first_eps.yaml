# A reading of §4.2's "the slow robot restarts learning" (+experiment=variants): its
# ε-greedy schedule starts again (0.1 → 0 over 12,500 steps) in stage 3. By default it goes
# on from stage 1, so the slow robot learns again at ε ≈ 0.001 (seeds 0–2) and cannot
# explore out of a bad frozen policy.
name: slow_first_eps
scale: 1.0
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
    restart_epsilon: true

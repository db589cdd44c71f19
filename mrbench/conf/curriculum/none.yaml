# §4.2 without curriculum: every robot present and learning for all of train.steps.
name: none
scale: 1.0           # multiplies the fixed stage lengths (toy-sized experiments)
hand_over: last      # no stage freezes a robot here
stages:
  - name: all
    steps: null       # null: the rest of train.steps (three-robot steps)
    present: null     # null: every robot of the robots config
    learning: null    # null: every robot present

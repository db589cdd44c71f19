# §3.2 cases A–D with "far" from SPEC §2.
far_distance: 0.15                 # m: far when every distance sensor reads at least this
far_by_action: [15, 10, 5, 10, 10] # A: far & action 0 → 15; B: far & action 2 → 5; C: far & other → 10
collision: -20                     # D
otherwise: 0
# §4.1, eq. 4: at a collision, the previous k rewards gain beta^i · r(t).
profit_sharing:
  k: 5
  beta: 0.7

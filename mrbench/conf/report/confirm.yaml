# The confirmatory plan's settings (docs/preregistration.md), fixed before any of its
# trials ran: `mrbench report` reads them for the plan's tests, and `--set` does not
# change them (a plan changed after its data is not the plan).
experiment: confirm                       # results/confirm/: the plan's trials
seeds: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
curriculum: curriculum=slow_first         # condition folders, as `mrbench run` names them
none: curriculum=none,train.steps=40000   # trained to the curriculum's 40,000 environment steps
paper_steps: 30000      # three-robot steps of the paper's conditions: the none trial's prefix
budget_steps: 40000     # environment steps of a curriculum trial (10,000 alone + 30,000)
final_evals: 3          # a final score: the mean of the last this many all-robot evaluations
late_part: 3            # (b) reads the last 1/late_part of the all-robot evaluations
alpha: 0.05             # family-wise, Holm's step-down over every test of the family
null_passes: 0.1        # (b) not reproduced: the upper edge of its interval below this many
                        # passes per test run (fewer than one in ten test runs)
resamples: 10000        # percentile bootstrap over seeds, 95 %
level: 0.95
bootstrap_seed: 0
mc_seeds: 5             # further bootstrap seeds whose spread is each edge's Monte-Carlo error

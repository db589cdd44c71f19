# The report's choices (`mrbench report`), not a trial's: changing them re-reads the same
# runs differently and never retrains. summary.md prints them.
target_steps: 400       # "steps to reach a mean test-run length of" this (both step axes)
final_evals: 3          # a trial's final score: its last this many three-robot evaluations
late_part: 3            # "late" evaluations: the last 1/3 of them (overtakes verdict)
alpha: 0.05             # Mann–Whitney p below this: a verdict, above: inconclusive
paper_experiment: curriculum   # the experiment whose seeds are the paper's
paper_seeds: 10                # seeds 0–9 (§4.2)
labels:                 # curriculum name → legend label
  none: without curriculum
  slow_first: with curriculum
colours:
  none: tab:blue
  slow_first: tab:red

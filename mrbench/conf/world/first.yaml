# @package _global_
# The first world (results/curriculum/): the SPEC §2 rules as the groups above set them.
# The other options of this group each change one rule to a reading of the paper's text
# (mrbench/sim/rules.py), screened on 5 seeds without curriculum:
#   mrbench run +experiment=screen

# @package _global_
# The paper's world, the default: the two rules of the first world that contradict the
# paper's text changed to what it says (mrbench/sim/rules.py), each measured by the screen
# (+experiment=screen, without curriculum, against the first world on the same seeds;
# reports/screen/summary.md, reports/dev/world_readings.md):
# - §4.1: "All robots move in clockwise in the problem environment", and the restart uses
#   "only images of the camera mounted of the robot": the restart turns clockwise
#   (robots.restart.turn=clockwise). Screen, seeds 0-1 (chosen on): windows with a robot
#   driving counterclockwise 62.5 % → 0.0 %, final score +108.8 [45.2, 172.3]; all 5 seeds,
#   rerun at the fix below (354f34d): 39.3 % → 0.0 % (0 on every seed), final score +54.1
#   [-81.5, 189.6], higher on 3 of 5. It does what §4.1 says; a gain in final score without
#   curriculum is not shown.
# - §4.1: "the robot with collision executes the restart action"; §4.2: an overtaken robot
#   "cannot detect overtaking robots because there is no rear camera": a contact is charged
#   to the robot that moved into the other (robots.contact=maker). Screen, seeds 0-1:
#   counterclockwise windows 62.5 % → 22.5 %, final score +47.1 [38.3, 56.0]; all 5 seeds:
#   39.3 % → 32.0 %, +92.8 [23.9, 173.3], higher on 5 of 5 (Wilcoxon p = 0.062, the smallest
#   5 seeds can give).
# Not changed: pooling (agent.network.cover_all=false). The paper does not say how its
# pooling treats the image's last rows; Chainer's cover_all=true did not help in the screen
# (seeds 0-1: counterclockwise windows 62.5 % → 79.2 %, final score -63.4 [-125.2, -1.6];
# all 5 seeds: 39.3 % → 50.3 %, +53.1 [-57.3, 183.2], higher on 2 of 5: no clear help).
# Fixed, after a defect measured on its trials at db650e5: the clockwise restart could keep
# the robot's heading (turn 0), while §4.1's restart "rotates in clockwise or in
# counter-clockwise". Where a robot's back-up was blocked, that was a fixed point: in
# paper_world, curriculum, seed 4, three robots stayed wedged beside the island's end from
# step 13,800 to the stage's reset at 16,000 (every step a collision; 4 jammed windows in 14
# trials, none in the first world's 20). The restart now always turns, and a turn whose
# image shows a wall right ahead of the body comes last: at the recorded poses the
# robots drive free within 7-17 steps under every fixed action, where before (and with only
# the 0° turn removed) they never did (reports/dev/world_readings.md; tests/test_rules.py).
robots:
  restart:
    turn: clockwise
  contact: maker
agent:
  network:
    cover_all: false

# @package _global_
# The paper's world, the default: two rules of the first world (world=first) contradict the
# paper's text, and here follow it (mrbench/sim/rules.py). The screen measures each against
# the first world on the same seeds, without curriculum (+experiment=screen;
# reports/screen/summary.md, reports/dev/world_readings.md):
# - §4.1: "All robots move in clockwise in the problem environment", and the restart uses
#   "only images of the camera mounted of the robot": the restart turns clockwise
#   (robots.restart.turn=clockwise). All 5 seeds: windows with a robot driving
#   counterclockwise 39.3 % → 0.0 % (0 on every seed), final score +54.1 [-81.5, 189.6],
#   higher on 3 of 5: it does what §4.1 says; a gain in final score is not shown.
# - §4.1: "the robot with collision executes the restart action"; §4.2: an overtaken robot
#   "cannot detect overtaking robots because there is no rear camera": a contact is charged
#   to the robot that moved into the other (robots.contact=maker). All 5 seeds:
#   counterclockwise windows 39.3 % → 32.0 %, final score +92.8 [23.9, 173.3], higher on
#   5 of 5 (Wilcoxon p = 0.062, the smallest 5 seeds can give).
# The restart always turns (§4.1: it "rotates in clockwise or in counter-clockwise"), and a
# turn whose image shows a wall right ahead of the body comes last. A 0° turn where the
# back-up is blocked is a fixed point: with it, three robots of paper_world's curriculum
# seed 4 stayed wedged beside the island's end for 2,200 steps, every step a collision; at
# those recorded poses the robots now drive free within 7-17 steps under every fixed action
# (reports/dev/world_readings.md; tests/test_rules.py).
# Pooling as PyTorch's default (agent.network.cover_all=false): the paper does not say how
# its pooling treats the image's last rows, and Chainer's cover_all=true did not help in the
# screen (all 5 seeds: counterclockwise windows 39.3 % → 50.3 %, final score +53.1
# [-57.3, 183.2], higher on 2 of 5).
robots:
  restart:
    turn: clockwise
  contact: maker
agent:
  network:
    cover_all: false

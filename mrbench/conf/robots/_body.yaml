# What every robot shares (§3.1, §3.2, SPEC §2); the options paper/equal add the agents.
diameter: 0.22        # m
height: 0.34          # m
# §3.2, fast robot, robot frame: [forward m, left m, rotation deg counter-clockwise]
actions:
  - [0.048, 0.0, 0.0]       # 0 straight, high
  - [0.032, 0.0, 0.0]       # 1 straight, middle
  - [0.016, 0.0, 0.0]       # 2 straight, low
  - [0.027, 0.0012, -5.2]   # 3 turn right: 2.7 cm forward, 0.12 cm left, rotate 5.2° clockwise
  - [0.027, -0.0012, 5.2]   # 4 turn left: the mirror of 3
# SPEC §2: Gaussian actuation noise in training and test; 0 turns it off.
noise:
  translation: 0.03   # σ as a fraction of each translation component
  rotation_deg: 0.3   # σ in degrees, added to every step's rotation
# SPEC §2: 8 distance sensors, every 45° from the heading, from the robot's surface.
sensors:
  count: 8
  range: 1.0          # m
# SPEC §2: after a collision in training, back up (less if that would collide), then
# rotate. §4.1: "the robot with collision executes the restart action by which the robot
# moves backward and rotates in clockwise or in counter-clockwise", "by using only images
# of the camera mounted of the robot".
restart:
  backup: 0.10        # m
  rotate_deg: 30.0
  # clockwise: the nonzero rotate_deg step whose image shows the island's walls on the
  # right, no wall right ahead of the body, and the most road (§4.1 "All robots move in
  # clockwise"; reads camera.pixels.island, mrbench/sim/rules.py); road: rotate_deg toward
  # the image half with more road (the first world's). The world group (conf/world/) sets
  # it, and why.
  turn: clockwise
# Who a robot–robot contact is charged to (reward D and the restart). maker: the robot that
# moved into the other, both only when both did (§4.1 "the robot with collision executes the
# restart action"; §4.2: an overtaken robot "cannot detect overtaking robots because there is
# no rear camera"); both: each robot in it (the first world's). Set by conf/world/ too.
contact: maker

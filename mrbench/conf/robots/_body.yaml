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
# rotate toward the camera-image half that shows more road.
restart:
  backup: 0.10        # m
  rotate_deg: 30.0

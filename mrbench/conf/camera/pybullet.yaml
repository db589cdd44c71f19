# §3.1, §4.1: forward camera, 120° horizontal FOV, 48 × 27, three values. Mount: SPEC §2.
backend: pybullet     # the reference: pybullet's tiny renderer
width: 48
height: 27
hfov_deg: 120.0       # horizontal; pybullet's fov is vertical and is converted
mount_height: 0.30    # m above the floor
mount_gap: 0.005      # m outside the robot's front surface (a camera inside a body sees it)
pitch_deg: 15.0       # down
near: 0.01            # m
far: 6.0              # m
# island: the island's walls in the raw image (§5: walls of two colours, "black, brown and
# white"); the DQN's input maps it to `other`, so it sees three values (§3.1). Only the
# clockwise restart reads it (robots.restart.turn=clockwise).
pixels: {road: 255, robot: 127, other: 0, island: 63}

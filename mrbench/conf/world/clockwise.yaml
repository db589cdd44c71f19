# @package _global_
# §4.1: "All robots move in clockwise in the problem environment." The restart turns the
# robot to go on clockwise, reading only its own camera: the island's walls (a colour of
# their own, camera.pixels.island) on the image's right, the most road ahead.
robots:
  restart:
    turn: clockwise

"""The world's rules that the paper reads two ways: named here, a leaf the config check
imports without loading the simulator."""

from __future__ import annotations

from typing import Final

# robots.contact: who a robot–robot contact is charged to (reward D and the restart).
# both: each robot in it (the first world's rule); maker: only the robot that moved into
# the other, both only when both did (§4.1: "the robot with collision executes the restart").
CONTACTS: Final = ("both", "maker")
# robots.restart.turn: which way the restart rotates. road: toward the image half that shows
# more road (the first world's rule); clockwise: toward the heading, among nonzero
# `rotate_deg` steps, whose image shows the island's walls on its right, no wall right ahead
# of the body, and the most road (§4.1: "All robots move in clockwise", read from the
# robot's own camera only).
RESTART_TURNS: Final = ("road", "clockwise")
ISLAND_PIXEL: Final[int] = 63  # camera.pixels.island when a config has none

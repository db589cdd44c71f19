"""A robot's observation and action spaces, from the composed config alone: the
environment, the learners and the bench all take the frame stack's shape from here."""

from __future__ import annotations

from typing import Any, Final

import numpy as np
from gymnasium import spaces

FRAMES: Final = 2  # §2.1: a state is the current and the previous camera image (replay.py's layout)


def observation_space_of(cfg: Any) -> spaces.Box:
    """(FRAMES, H, W) uint8 camera images, the current one first."""
    shape = (FRAMES, int(cfg.camera.height), int(cfg.camera.width))
    return spaces.Box(0, 255, shape, np.uint8)


def action_space_of(cfg: Any) -> spaces.Discrete:
    """One index per entry of robots.actions (§3.2's five moves)."""
    return spaces.Discrete(len(cfg.robots.actions))

"""Camera geometry both renderers share, without a simulator."""

from __future__ import annotations

import math
from typing import Any


def vertical_fov_deg(hfov_deg: float, width: int, height: int) -> float:
    """pybullet's `fov` is vertical: tan(v/2) = tan(h/2) · H / W."""
    return math.degrees(2 * math.atan(math.tan(math.radians(hfov_deg) / 2) * height / width))


def ahead_columns(cfg: Any, radius: float) -> slice:
    """The image columns whose bottom row looks at the floor the robot's body drives over
    next: the bottom row meets the floor `d` ahead of the camera, and the body's half-width
    `radius` at `d` spans ± W/2 · (radius / d) / tan(h/2) columns about the centre; the
    columns wholly inside it, so that a wall the body only grazes (driving along it) is not
    ahead.
    `cfg` is the camera's config (width, height, hfov_deg, mount_height, pitch_deg)."""
    width, height, hfov = int(cfg.width), int(cfg.height), float(cfg.hfov_deg)
    down = math.radians(float(cfg.pitch_deg) + vertical_fov_deg(hfov, width, height) / 2)
    floor = float(cfg.mount_height) / math.tan(min(down, math.radians(89.0)))  # m
    half = width / 2 * (radius / floor) / math.tan(math.radians(hfov) / 2)
    return slice(max(0, math.ceil(width / 2 - half)), min(width, math.floor(width / 2 + half)))

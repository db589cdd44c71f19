"""Camera geometry both renderers share, without a simulator."""

from __future__ import annotations

import math


def vertical_fov_deg(hfov_deg: float, width: int, height: int) -> float:
    """pybullet's `fov` is vertical: tan(v/2) = tan(h/2) · H / W."""
    return math.degrees(2 * math.atan(math.tan(math.radians(hfov_deg) / 2) * height / width))

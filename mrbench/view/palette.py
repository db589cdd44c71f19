"""The robots' colours, one per robot in the order of `robots.agents`: matplotlib's names for
the figures and their RGB for rerun and the videos (the same tab10 values)."""

from __future__ import annotations

from typing import Final

ROBOT_COLOURS: Final = ("tab:orange", "tab:blue", "tab:green", "tab:red", "tab:purple")
ROBOT_RGB: Final = ((255, 127, 14), (31, 119, 180), (44, 160, 44), (214, 39, 40), (148, 103, 189))


def robot_rgb(i: int) -> tuple[int, int, int]:
    """Robot i's colour as 0–255 RGB."""
    return ROBOT_RGB[i % len(ROBOT_RGB)]

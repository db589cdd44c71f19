"""The corridor drawn from above with matplotlib, from the arena's geometry alone (no
simulator): the report's trajectories and `mrbench arena` share it."""

from __future__ import annotations

import math
from typing import Any

import matplotlib.pyplot as plt
from matplotlib.patches import Circle, Polygon, Rectangle

from mrbench.sim.arena import Arena, Box


def _box_patch(b: Box, **style: Any) -> Polygon:
    return Polygon(b.corners(), **style)


def draw_corridor(ax: plt.Axes, arena: Arena) -> None:
    """Road, walls, centre line and start points of `arena`, from above."""
    (ax_, ay), t = arena.outer, arena.wall_thickness
    ax.add_patch(Rectangle((-ax_ - t, -ay - t), 2 * (ax_ + t), 2 * (ay + t), color="0.85", lw=0))
    for plate in arena.road_plates():
        ax.add_patch(_box_patch(plate, color="white", lw=0))
    boxes, cylinders = arena.wall_shapes()
    for b in boxes:
        ax.add_patch(_box_patch(b, color="black", lw=0))
    for c in cylinders:
        ax.add_patch(Circle((c.x, c.y), c.radius, color="black", lw=0))
    centre = arena.centre_vertices
    ax.plot(centre[:, 0], centre[:, 1], ls="--", lw=0.8, color="0.5", label="centre line")
    for k, (x, y, yaw) in enumerate(arena.start_poses()):
        ax.annotate(
            "",
            (x + 0.18 * math.cos(yaw), y + 0.18 * math.sin(yaw)),
            (x, y),
            arrowprops={"arrowstyle": "->", "color": "0.4", "lw": 1.2},
        )
        ax.text(x, y + 0.16, f"start {k}", ha="center", fontsize=7, color="0.3")

"""`mrbench arena`: a top-down picture of the scene beside each robot's camera image.

Drawn from the same objects the simulator uses (the arena's wall shapes, the world's
poses, sensors and images), so what the picture shows is what the robots live in.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Circle

from mrbench.env.multi_robot import MultiRobotEnv
from mrbench.view.palette import ROBOT_COLOURS
from mrbench.view.picture import draw_corridor


def _draw_robots(ax: plt.Axes, env: MultiRobotEnv, infos: dict[str, dict]) -> None:
    scene = env.scene
    for i, agent in enumerate(env.possible_agents):
        x, y, yaw = scene.poses[i]
        colour = ROBOT_COLOURS[i % len(ROBOT_COLOURS)]
        for angle, reading in zip(scene.sensor_angles, infos[agent]["sensors"], strict=True):
            a = yaw + angle
            r0, r1 = scene.radius, scene.radius + reading
            ax.plot(
                [x + r0 * math.cos(a), x + r1 * math.cos(a)],
                [y + r0 * math.sin(a), y + r1 * math.sin(a)],
                color=colour,
                lw=0.6,
                alpha=0.7,
            )
        ax.add_patch(Circle((x, y), scene.radius, color=colour, alpha=0.9, lw=0))
        ax.plot(
            [x, x + scene.radius * math.cos(yaw)],
            [y, y + scene.radius * math.sin(yaw)],
            color="black",
            lw=1.5,
        )
        speed = env.cfg.robots.agents[agent]
        ax.text(x, y - scene.radius - 0.08, f"{agent} (×{speed:g})", ha="center", fontsize=8)


def draw_arena(env: MultiRobotEnv, seed: int, out: Path) -> Path:
    """Reset `env` with `seed`, draw it, write `out` (PNG or any format matplotlib knows)."""
    obs, infos = env.reset(seed=seed)
    n = len(env.possible_agents)
    fig = plt.figure(figsize=(11, max(4.2, 1.6 * n)), constrained_layout=True)
    grid = fig.add_gridspec(n, 2, width_ratios=[2.2, 1])
    top = fig.add_subplot(grid[:, 0])
    draw_corridor(top, env.arena)
    _draw_robots(top, env, infos)
    (ox, oy), t = env.arena.outer, env.arena.wall_thickness
    top.set(
        xlim=(-ox - t - 0.05, ox + t + 0.05),
        ylim=(-oy - t - 0.05, oy + t + 0.05),
        aspect="equal",
        xlabel="x (m)",
        ylabel="y (m)",
    )
    cfg = env.cfg
    top.set_title(
        f"arena={cfg.arena.kind}: corridor {env.arena.corridor_width:.2f} m, centre line "
        f"{env.arena.length:.2f} m; robots travel clockwise (seed {seed})",
        fontsize=9,
    )
    for i, agent in enumerate(env.possible_agents):
        ax = fig.add_subplot(grid[i, 1])
        ax.imshow(obs[agent][0], cmap="gray", vmin=0, vmax=255, interpolation="nearest")
        ax.set_title(
            f"{agent}: camera {cfg.camera.width}×{cfg.camera.height}, {cfg.camera.hfov_deg:g}° FOV",
            fontsize=8,
        )
        ax.set_xticks([])
        ax.set_yticks([])
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out

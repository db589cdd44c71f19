"""Three-valued camera images from pybullet's tiny renderer (§3.1, §4.1).

The segmentation mask, not the colours, decides each pixel: road 255, robot body 127,
everything else 0; in the raw image (`raw=True`) the island's walls are `pixels.island`.
`camera.backend=pybullet` is the reference backend.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from mrbench.sim.bullet import p
from mrbench.sim.optics import vertical_fov_deg


class PybulletCamera:
    """A forward camera on each robot of one pybullet client."""

    def __init__(
        self, client: int, cfg: Any, radius: float, lut: np.ndarray, raw_lut: np.ndarray
    ) -> None:
        self.client = client
        self.width, self.height = int(cfg.width), int(cfg.height)
        self.offset = radius + float(cfg.mount_gap)  # from the robot's centre, forward
        self.mount_height = float(cfg.mount_height)
        self.pitch = math.radians(cfg.pitch_deg)
        fov = vertical_fov_deg(cfg.hfov_deg, self.width, self.height)
        self.projection = p.computeProjectionMatrixFOV(
            fov, self.width / self.height, cfg.near, cfg.far, physicsClientId=client
        )
        self.lut = lut  # (max body id + 2,) uint8: segmentation id + 1 → pixel value
        self.raw_lut = raw_lut  # the same with the island's walls `pixels.island`

    def eye(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Camera position, forward and up vectors for a robot pose (x, y, yaw)."""
        x, y, yaw = (float(v) for v in pose)
        c, s = math.cos(yaw), math.sin(yaw)
        eye = np.array([x + self.offset * c, y + self.offset * s, self.mount_height])
        cp, sp = math.cos(self.pitch), math.sin(self.pitch)
        forward = np.array([cp * c, cp * s, -sp])
        up = np.array([sp * c, sp * s, cp])
        return eye, forward, up

    def render(self, pose: np.ndarray, raw: bool = False) -> np.ndarray:
        """One robot's image. (3,) → (H, W) uint8, row 0 at the top; `raw`: four-valued,
        the island's walls `pixels.island`."""
        eye, forward, up = self.eye(pose)
        view = p.computeViewMatrix(eye, eye + forward, up, physicsClientId=self.client)
        _, _, _, _, seg = p.getCameraImage(
            self.width,
            self.height,
            view,
            self.projection,
            shadow=0,  # sticky in pybullet: pass it on every call
            renderer=p.ER_TINY_RENDERER,
            physicsClientId=self.client,
        )
        seg = np.asarray(seg, dtype=np.int64).reshape(self.height, self.width)
        return (self.raw_lut if raw else self.lut)[seg + 1]

    def images(self, poses: np.ndarray) -> np.ndarray:
        """Every robot's image. (N, 3) → (N, H, W) uint8."""
        return np.stack([self.render(pose) for pose in poses])

    def image(self, poses: np.ndarray, i: int) -> np.ndarray:
        """Robot i's image. (N, 3) → (H, W) uint8."""
        return self.render(poses[i])

    def raw_views(self, worlds: np.ndarray, i: int) -> np.ndarray:
        """Robot i's four-valued image in each of T arrangements of the world (the other
        robots' bodies stay where they are synced). (T, N, 3) → (T, H, W) uint8."""
        return np.stack([self.render(poses[i], raw=True) for poses in worlds])

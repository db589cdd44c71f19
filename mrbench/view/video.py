"""`mrbench video`: one traced test run as an mp4 a user can play without a viewer.

Each frame: the top-down arena with every robot's body, heading and trail so far, beside
each robot's camera image scaled up, a frame counter and the collisions marked
where and when they happened. The traces keep poses only, so the images are rendered again
from them with the ray-cast camera (the same pixels the robots saw with `camera=raycast`,
99.97 % of them with `camera=pybullet`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Final

import cv2
import numpy as np

from mrbench.errors import ConfigError
from mrbench.sim.arena import Arena
from mrbench.sim.raycast import RaycastCamera
from mrbench.view.palette import robot_rgb
from mrbench.view.traces import TestRun

PX_PER_M: Final[float] = 180.0  # arena panel scale
CAMERA_SCALE: Final[int] = 5  # each camera pixel as a 5 × 5 block
MARGIN: Final[int] = 12  # px around the arena
FPS: Final[int] = 20
HIT_BGR: Final = (0, 0, 230)


class Painter:
    """Draws frames of one test run: a fixed arena background, then robots per step."""

    def __init__(self, test: TestRun) -> None:
        cfg = test.cfg
        self.test = test
        self.arena = Arena.from_config(cfg.arena)
        self.radius = float(cfg.robots.diameter) / 2
        self.camera = RaycastCamera(cfg.camera, self.arena, self.radius, float(cfg.robots.height))
        (ox, oy), t = self.arena.outer, self.arena.wall_thickness
        self.half = (ox + t, oy + t)
        self.arena_size = (
            int(2 * self.half[0] * PX_PER_M) + 2 * MARGIN,
            int(2 * self.half[1] * PX_PER_M) + 2 * MARGIN,
        )
        h, w = int(cfg.camera.height) * CAMERA_SCALE, int(cfg.camera.width) * CAMERA_SCALE
        self.cam_size, self.label_h = (w, h), 18
        rows = len(test.agents) * (h + self.label_h)
        height = max(self.arena_size[1], rows) + 30
        width = self.arena_size[0] + w + 2 * MARGIN
        self.size = (width + width % 2, height + height % 2)  # even sizes: codecs want them
        self.background = self._background()

    def px(self, xy: np.ndarray) -> np.ndarray:
        """Arena metres (x right, y up) → panel pixels (column, row)."""
        xy = np.asarray(xy, dtype=np.float64)
        col = MARGIN + (xy[..., 0] + self.half[0]) * PX_PER_M
        row = MARGIN + (self.half[1] - xy[..., 1]) * PX_PER_M
        return np.stack([col, row], axis=-1)

    def _poly(self, img: np.ndarray, corners: np.ndarray, bgr: tuple[int, int, int]) -> None:
        cv2.fillPoly(img, [np.round(self.px(corners)).astype(np.int32)], bgr, cv2.LINE_AA)

    def _background(self) -> np.ndarray:
        img = np.full((self.size[1], self.size[0], 3), 255, np.uint8)
        (ox, oy), t = self.arena.outer, self.arena.wall_thickness
        outer = np.array(
            [(-ox - t, -oy - t), (ox + t, -oy - t), (ox + t, oy + t), (-ox - t, oy + t)]
        )
        self._poly(img, outer, (217, 217, 217))
        for plate in self.arena.road_plates():
            self._poly(img, plate.corners(), (255, 255, 255))
        boxes, cylinders = self.arena.wall_shapes()
        for b in boxes:
            self._poly(img, b.corners(), (0, 0, 0))
        for c in cylinders:
            centre = tuple(int(v) for v in np.round(self.px([c.x, c.y])))
            cv2.circle(img, centre, round(c.radius * PX_PER_M), (0, 0, 0), -1, cv2.LINE_AA)
        line = np.round(self.px(self.arena.centre_vertices)).astype(np.int32)
        cv2.polylines(img, [line], True, (128, 128, 128), 1, cv2.LINE_AA)
        return img

    def colour(self, i: int) -> tuple[int, int, int]:
        """Robot i's colour as OpenCV's BGR."""
        r, g, b = robot_rgb(i)
        return b, g, r

    def frame(self, t: int) -> np.ndarray:
        """Frame t (0 = the start): (H, W, 3) uint8 BGR."""
        test, img = self.test, self.background.copy()
        pose = test.poses[t].astype(np.float64)  # (N, 3)
        for i in range(len(test.agents)):
            trail = np.round(self.px(test.poses[: t + 1, i, :2])).astype(np.int32)
            cv2.polylines(img, [trail], False, self.colour(i), 2, cv2.LINE_AA)
        for i, (x, y, yaw) in enumerate(pose):
            centre = np.round(self.px([x, y])).astype(int)
            tip = np.round(
                self.px([x + self.radius * math.cos(yaw), y + self.radius * math.sin(yaw)])
            ).astype(int)
            cv2.circle(img, tuple(centre), round(self.radius * PX_PER_M), self.colour(i), -1)
            cv2.line(img, tuple(centre), tuple(tip), (0, 0, 0), 2, cv2.LINE_AA)
        for step, i, kind in test.hits:
            if step <= t:
                c = tuple(np.round(self.px(test.poses[step, i, :2])).astype(int))
                cv2.drawMarker(img, c, HIT_BGR, cv2.MARKER_TILTED_CROSS, 26, 3)
                cv2.putText(
                    img, f"{test.agents[i]}: {kind}", (c[0] + 14, c[1] - 10),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.45, HIT_BGR, 1, cv2.LINE_AA,
                )  # fmt: skip
        steps = len(test.poses) - 1
        text = f"eval {test.evaluation}  run {test.run}  step {t}/{steps}"
        cv2.putText(
            img, text, (MARGIN, self.size[1] - 10), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1,
            cv2.LINE_AA,
        )  # fmt: skip
        self._cameras(img, pose)
        return img

    def _cameras(self, img: np.ndarray, pose: np.ndarray) -> None:
        images = self.camera.images(pose)  # (N, H, W) uint8, row 0 at the top
        (w, h), x0 = self.cam_size, self.arena_size[0] + MARGIN
        for i, (name, image) in enumerate(zip(self.test.agents, images, strict=True)):
            y0 = MARGIN + i * (h + self.label_h)
            cv2.putText(
                img, f"{name} camera", (x0, y0 + 12), cv2.FONT_HERSHEY_SIMPLEX, 0.45,
                self.colour(i), 1, cv2.LINE_AA,
            )  # fmt: skip
            big = np.kron(image, np.ones((CAMERA_SCALE, CAMERA_SCALE), np.uint8))
            img[y0 + self.label_h : y0 + self.label_h + h, x0 : x0 + w] = big[..., None]


def write_video(test: TestRun, out: Path, still: Path | None = None) -> int:
    """Write the test run as an mp4 (MPEG-4 part 2, `mp4v`); returns the frame count.
    `still`: also the middle frame as a PNG."""
    painter = Painter(test)
    out.parent.mkdir(parents=True, exist_ok=True)
    writer = cv2.VideoWriter(str(out), cv2.VideoWriter_fourcc(*"mp4v"), FPS, painter.size)
    if not writer.isOpened():
        raise ConfigError(f"-o {out}: OpenCV cannot write an mp4 there")
    frames = len(test.poses)
    try:
        for t in range(frames):
            frame = painter.frame(t)
            writer.write(frame)
            if still is not None and t == frames // 2:
                still.parent.mkdir(parents=True, exist_ok=True)
                cv2.imwrite(str(still), frame)
    finally:
        writer.release()
    return frames

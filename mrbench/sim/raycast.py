"""A vectorised ray-cast camera (`camera.backend=raycast`): the same three-valued images as
pybullet's tiny renderer, for many robots of many worlds in one call.

The corridor is 2.5-D: walls (0) rise from the floor to `wall_height`, robots (127) are
upright cylinders, the road (255) is the floor between the walls. A robot's camera sits
below the walls' tops, so a ray that descends can only end on the road, a robot or a wall,
and one that rises ends on a robot, a wall or nothing (0). With t the distance along a
ray's view axis (its direction d has d·forward = 1, so t is also the view depth), a pixel is
- a robot, where the nearest robot side it meets lies before the floor, below the robot's
  top, before the island and within the far plane;
- the road, where the floor point lies inside the corridor, before any robot and before
  the island; walls and the sky are both 0.
The outer wall is convex, so it hides nothing inside it; only the island can. Rays sample
pixel column u at x = u and image row v (0 at the top) at y = H − 1 − v from the bottom,
where pybullet's tiny renderer samples (not at pixel centres; measured: these offsets give
99.97 % agreement on the ring, one row off gives 96.8 %), which `tests/test_raycast.py`
checks. The model needs the camera below the robots' and the walls' tops (the config check
refuses others: `camera=pybullet` renders any mount).

float32 torch on one thread: its elementwise ops are ≈ 2× numpy's at these sizes, and a
pixel costs ≈ 45 of them; a call's fixed cost (≈ 0.2 ms) is why the evaluation renders
its 10 worlds in one call. Only the (image, robot) pairs inside the view cone are ray-cast
(a conservative cull: the same pixels, `tests/test_raycast.py` checks).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np
import torch

from mrbench.sim.arena import Arena
from mrbench.sim.optics import vertical_fov_deg
from mrbench.sim.rules import ISLAND_PIXEL

Tensor = torch.Tensor
MISS = 1e30  # a distance that stands for "never" (finite: no inf − inf)
ABSENT = 1e3  # m: where an absent robot is put (float32 arithmetic stays finite)
MISS_SCALE = 1e30  # a miss's margin (≥ 1e-8 in any real miss) times this is ≥ MISS … ≈ inf


class RaycastCamera:
    """Forward cameras on robots of radius `radius`, height `robot_height`, in `arena`."""

    def __init__(self, cfg: Any, arena: Arena, radius: float, robot_height: float) -> None:
        if arena.kind not in ("ring", "oval"):
            raise ValueError(f"camera.backend=raycast: arena.kind={arena.kind!r} not supported")
        self.width, self.height = int(cfg.width), int(cfg.height)
        self.arena, self.radius = arena, radius
        (bx, by) = arena.island
        if arena.kind == "ring":
            self.island_box, self.island_discs = (bx, by), np.zeros((0, 2))
        else:  # a stadium: a box between two discs (none for a circle)
            h = bx - by
            self.island_box = (h, by) if h > 0 else (0.0, 0.0)
            self.island_discs = np.array([(h, 0.0), (-h, 0.0)])
        self.offset = radius + float(cfg.mount_gap)
        self.near, self.far = float(cfg.near), float(cfg.far)
        px = cfg.pixels  # uint8 arithmetic composes the image: wrap-around is intended
        self.other = np.uint8(px.other)
        self.island = np.uint8(px.get("island", ISLAND_PIXEL))
        self.robot_minus_other = np.uint8((int(px.robot) - int(px.other)) % 256)
        self.road_minus_other = np.uint8((int(px.road) - int(px.other)) % 256)
        pitch = math.radians(cfg.pitch_deg)
        cp, sp = math.cos(pitch), math.sin(pitch)
        tan_v = math.tan(math.radians(vertical_fov_deg(cfg.hfov_deg, self.width, self.height)) / 2)
        tan_h = tan_v * self.width / self.height
        u = np.arange(self.width, dtype=np.float64)
        v = np.arange(self.height, dtype=np.float64)
        ndc_x = 2 * u / self.width - 1  # column u sampled at x = u
        ndc_y = 2 * (self.height - 1 - v) / self.height - 1  # row v from the top: y = H − 1 − v
        a, b = np.meshgrid(ndc_x * tan_h, ndc_y * tan_v)  # (H, W): along right, along up
        # Robot frame, yaw 0: forward (cp, 0, −sp), up (sp, 0, cp), right (0, −1, 0).
        dx = (cp + b * sp).ravel()  # (P,) horizontal, along the heading
        dy = (-a).ravel()  # (P,) horizontal, to the left
        dz = (-sp + b * cp).ravel()  # (P,) vertical
        mount = float(cfg.mount_height)
        with np.errstate(divide="ignore"):
            t_floor = np.where(dz < 0, -mount / dz, np.inf)
            t_top = np.where(dz > 0, (robot_height - mount) / dz, np.inf)
        floor = np.isfinite(t_floor) & (t_floor <= self.far)  # the ray meets the floor in view
        with np.errstate(divide="ignore"):
            t_wall_top = np.where(dz > 0, (arena.wall_height - mount) / dz, np.inf)
        # a wall is seen where the ray meets it before the floor, above its top and the far plane
        self.t_wall_limit = torch.tensor(
            np.minimum(np.minimum(t_floor, t_wall_top), self.far), dtype=torch.float32
        )  # (P,)
        f32 = torch.float32
        self.dx, self.dy = torch.tensor(dx, dtype=f32), torch.tensor(dy, dtype=f32)
        self.dd = self.dx**2 + self.dy**2  # (P,) |d_xy|², the same at every yaw
        self.neg_inv_dd = -1 / self.dd
        self.t_floor = torch.tensor(np.where(floor, t_floor, np.inf), dtype=f32)  # (P,)
        below_top = np.minimum(np.minimum(t_floor, t_top), self.far)  # a robot side in view
        self.t_robot_limit = torch.tensor(below_top, dtype=f32)  # (P,)
        fx, fy = np.where(floor, t_floor, 0.0) * dx, np.where(floor, t_floor, 0.0) * dy
        self.fx, self.fy = torch.tensor(fx, dtype=f32), torch.tensor(fy, dtype=f32)  # floor hit
        # the cone a robot side can be met in: the widest ray's angle off the heading and the
        # farthest horizontal reach, both with a margin (culling is conservative)
        self.half_angle = float(np.abs(np.arctan2(dy, dx)).max()) + 1e-3
        self.reach = float((below_top * np.hypot(dx, dy)).max()) * 1.001 + 1e-3

    def images(self, poses: np.ndarray) -> np.ndarray:
        """Every robot's image in one world. (N, 3) → (N, H, W) uint8."""
        return self.render(poses, others_of(poses))

    def image(self, poses: np.ndarray, i: int) -> np.ndarray:
        """Robot i's image. (N, 3) → (H, W) uint8."""
        return self.render(poses[i : i + 1], others_of(poses)[i : i + 1])[0]

    def raw_views(self, worlds: np.ndarray, i: int) -> np.ndarray:
        """Robot i's four-valued image in each of T arrangements of the world, in one call.
        (T, N, 3) → (T, H, W) uint8, the island's walls `pixels.island`."""
        worlds = np.asarray(worlds, np.float64)
        return self.render(worlds[:, i], others_of(worlds)[:, i], raw=True)

    def render(self, poses: np.ndarray, others: np.ndarray, raw: bool = False) -> np.ndarray:
        """Images of M robots. poses (M, 3) x, y, yaw; others (M, K, 2) the centres of the
        robots each one can see (NaN for none) → (M, H, W) uint8, row 0 at the top; `raw`:
        the island's walls `pixels.island` instead of `other`.

        Per-image scalars are computed in float64 numpy and sent to torch in one table; the
        per-pixel work is float32 arithmetic until the two final comparisons (torch's
        comparisons and selects cost 4–10× its arithmetic here, so a miss is a distance
        ≥ MISS rather than a mask).
        """
        poses = np.asarray(poses, np.float64).reshape(-1, 3)
        others = np.asarray(others, np.float64).reshape(len(poses), -1, 2)
        if np.isnan(others).any():  # no robot: one far beyond the far plane
            others = np.nan_to_num(others, nan=ABSENT)
        m, k = len(poses), others.shape[1]
        cos, sin = np.cos(poses[:, 2:3]), np.sin(poses[:, 2:3])  # (M, 1)
        ex, ey = poses[:, 0:1] + self.offset * cos, poses[:, 1:2] + self.offset * sin
        # circles: the other robots, then the island's discs (an oval's), in camera frames
        if len(self.island_discs):
            discs = np.broadcast_to(self.island_discs, (m, len(self.island_discs), 2))
            rel = np.concatenate([others, discs], axis=1)  # (M, K + I, 2)
        else:
            rel = others  # (M, K, 2)
        rx, ry = ex - rel[..., 0], ey - rel[..., 1]  # the eye relative to each centre
        ox, oy = cos * rx + sin * ry, cos * ry - sin * rx
        cc = ox**2 + oy**2 - self.circle_radii(k) ** 2  # > 0: the eye is outside
        hx, hy = self.island_box
        table = np.stack([cos, sin, ex, ey, -hx - ex, hx - ex, -hy - ey, hy - ey])  # (8, M, 1)
        c, s, ex_t, ey_t, x1, x2, y1, y2 = torch.from_numpy(table.astype(np.float32)).unbind()
        t_robot = self._nearest_robot(ox[:, :k], oy[:, :k], cc[:, :k])  # (M, P)
        dx = (c * self.dx).addcmul_(s, self.dy, value=-1)  # (M, P) world-frame directions
        dy = (s * self.dx).addcmul_(c, self.dy)
        t_island = _box_entry(dx, dy, x1, x2, y1, y2) if hx > 0 else torch.full_like(dx, MISS)
        if len(self.island_discs):
            discs_t = np.stack([ox[:, k:], oy[:, k:], cc[:, k:]])[..., None]  # (3, M, I, 1)
            t_discs = self._circle_entry(*torch.from_numpy(discs_t.astype(np.float32)).unbind())
            t_island = torch.minimum(t_island, t_discs.amin(dim=1))
        fx = (c * self.fx).addcmul_(s, self.fy, value=-1).add_(ex_t)  # (M, P) floor points
        fy = (s * self.fx).addcmul_(c, self.fy).add_(ey_t)
        # road: the floor point is inside the outer wall and comes before any robot and the
        # island (which also keeps it off the island: a point inside lies past its entry)
        first = torch.minimum(t_robot, t_island).sub_(self.t_floor)  # > 0: the floor first
        road = torch.minimum(self._road_margin(fx, fy), first).numpy() > 0  # NaN: never
        robot = torch.minimum(t_island, self.t_robot_limit).sub_(t_robot).numpy() > 0
        # robot and road exclude each other (a robot comes before the floor or not at all)
        image = robot.view(np.uint8) * self.robot_minus_other
        image += road.view(np.uint8) * self.road_minus_other
        image += self.other
        if raw:  # the island's walls: met before a robot, the floor, their top and far
            wall = torch.minimum(self.t_wall_limit - t_island, t_robot - t_island).numpy() > 0
            image[wall] = self.island
        return image.reshape(m, self.height, self.width)

    def _nearest_robot(self, ox: np.ndarray, oy: np.ndarray, cc: np.ndarray) -> Tensor:
        """The nearest robot side along each ray (≥ MISS for none) for the other robots at
        ox, oy (M, K) from each eye, camera frame. (M, P).

        Only the (image, robot) pairs inside the cone some ray can meet are ray-cast (about
        a quarter of them on the ring), then folded into their images by a scatter-min.
        """
        d = np.hypot(ox, oy)  # (M, K) the eye's distance to each centre
        off_axis = np.abs(np.arctan2(-oy, -ox)) - np.arcsin(np.minimum(self.radius / d, 1.0))
        rows, cols = np.nonzero((d - self.radius <= self.reach) & (off_axis <= self.half_angle))
        t_robot = torch.full((len(ox), len(self.dx)), MISS)
        if len(rows):
            pairs = np.stack([ox[rows, cols], oy[rows, cols], cc[rows, cols]])[..., None]
            t = self._circle_entry(*torch.from_numpy(pairs.astype(np.float32)).unbind())  # (L, P)
            index = torch.from_numpy(rows)[:, None].expand_as(t)
            t_robot.scatter_reduce_(0, index, t, "amin")
        return t_robot

    def _circle_entry(self, ox: Tensor, oy: Tensor, cc: Tensor) -> Tensor:
        """Near root of |o + t d|² = r² for circles at o (camera frame, …, 1) with cc =
        |o|² − r² > 0 (the eye is outside) → (…, P); ≥ MISS where the ray misses or meets
        the circle only before the near plane (pybullet clips that; a circle behind too)."""
        half_b = (ox * self.dx).addcmul_(oy, self.dy)  # o · d
        disc = half_b.square().addcmul_(self.dd, cc, value=-1)
        t = disc.clamp(min=1e-30).sqrt_().add_(half_b).mul_(self.neg_inv_dd)  # sqrt(0) is slow
        bad = torch.minimum(disc, t - self.near).clamp_(max=0)  # < 0: a miss, or too near
        return t.sub_(bad, alpha=MISS_SCALE)

    def circle_radii(self, robots: int) -> np.ndarray:
        """Radii of `robots` robots and then of the island's discs. (K + I,)."""
        island = [self.arena.island[1]] * len(self.island_discs)
        return np.array([self.radius] * robots + island)

    def _road_margin(self, x: Tensor, y: Tensor) -> Tensor:
        """> 0 where floor points lie inside the outer wall. (M, P)."""
        ax, ay = self.arena.outer
        x, y = x.abs_(), y.abs_()
        if self.arena.kind == "ring":
            return torch.minimum(torch.rsub(x, ax), torch.rsub(y, ay))
        d = torch.hypot((x - (ax - ay)).clamp_(min=0), y)  # distance to the stadiums' spine
        return torch.rsub(d, ay)


def others_of(poses: np.ndarray) -> np.ndarray:
    """For each robot of each world, the centres of the others. (…, N, 3) → (…, N, N − 1, 2)."""
    n = poses.shape[-2]
    return poses[..., _others_index(n), :2]


@lru_cache
def _others_index(n: int) -> np.ndarray:
    """Row i: every robot index but i. (N, N − 1) int64."""
    return np.array([[j for j in range(n) if j != i] for i in range(n)], np.int64).reshape(n, n - 1)


def _box_entry(dx: Tensor, dy: Tensor, x1: Tensor, x2: Tensor, y1: Tensor, y2: Tensor) -> Tensor:
    """Slab test against an axis-aligned box from eyes outside it; x1 … y2 (M, 1) are the
    box's faces relative to each eye. (M, P), ≥ MISS for a miss or a box behind."""
    ix, iy = dx.reciprocal(), dy.reciprocal()
    tx1, tx2, ty1, ty2 = x1 * ix, x2 * ix, y1 * iy, y2 * iy
    near = torch.maximum(torch.minimum(tx1, tx2), torch.minimum(ty1, ty2))
    far = torch.minimum(torch.maximum(tx1, tx2), torch.maximum(ty1, ty2))
    miss = (near - far).clamp_(min=0).sub_(far.clamp_(max=0))  # > 0 for a miss
    return near.add_(miss, alpha=MISS_SCALE)

"""Corridor geometry: walls, road, centre line with arc length, start poses (Fig. 5).

Pure numpy and exact. The arena is centred on the origin, x along its length, z up;
robots travel clockwise seen from above (§4.1). Both shapes are two nested convex walls:
`ring` two axis-aligned rectangles, `oval` two concentric stadiums.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Final

import numpy as np

ARC_SEGMENTS: Final[int] = 64  # per half circle: wall faces lie within 0.3 mm of the arc
START_POINTS: Final[int] = 3  # Fig. 5
HEADINGS: Final = ("clockwise", "counterclockwise")  # the way the start poses face


@dataclass(frozen=True)
class Box:
    """An upright box: centre (x, y), half extents (hx, hy) in its own frame, yaw (rad)."""

    x: float
    y: float
    hx: float
    hy: float
    yaw: float = 0.0

    def corners(self) -> np.ndarray:
        """The four corners, counter-clockwise. (4, 2)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        local = np.array(
            [(-self.hx, -self.hy), (self.hx, -self.hy), (self.hx, self.hy), (-self.hx, self.hy)]
        )
        return local @ np.array([[c, s], [-s, c]]) + (self.x, self.y)


@dataclass(frozen=True)
class Cylinder:
    x: float
    y: float
    radius: float


@dataclass(frozen=True)
class Arena:
    """One corridor. Build it with `Arena.from_config(cfg.arena)`."""

    kind: str
    outer: tuple[float, float]  # half extents of the outer wall's inside (m)
    island: tuple[float, float]  # half extents of the island (m)
    wall_height: float
    wall_thickness: float
    origin: float  # m clockwise from the top straight's left end to s = 0

    @classmethod
    def from_config(cls, cfg: Any) -> Arena:
        return cls(
            kind=str(cfg.kind),
            outer=(cfg.outer_length / 2, cfg.outer_width / 2),
            island=(cfg.island_length / 2, cfg.island_width / 2),
            wall_height=float(cfg.wall_height),
            wall_thickness=float(cfg.wall_thickness),
            origin=float(cfg.origin),
        )

    # --- road and walls ----------------------------------------------------------------

    @property
    def corridor_width(self) -> float:
        return self.outer[1] - self.island[1]

    @property
    def _straight(self) -> float:
        """Half length of an oval's straights (0 for a circle)."""
        return self.outer[0] - self.outer[1]

    def clearance(self, xy: np.ndarray) -> np.ndarray:
        """Distance from each point to the nearest wall; negative off the road. (..., 2) → (...)."""
        xy = np.asarray(xy, dtype=np.float64)
        x, y = np.abs(xy[..., 0]), np.abs(xy[..., 1])
        if self.kind == "ring":
            to_outer = np.minimum(self.outer[0] - x, self.outer[1] - y)
            qx, qy = x - self.island[0], y - self.island[1]
            outside = np.hypot(np.maximum(qx, 0), np.maximum(qy, 0))
            to_island = outside + np.minimum(np.maximum(qx, qy), 0)
            return np.minimum(to_outer, to_island)
        d = np.hypot(np.maximum(x - self._straight, 0), y)  # distance to the stadiums' spine
        return np.minimum(self.outer[1] - d, d - self.island[1])

    def wall_shapes(self) -> tuple[list[Box], list[Cylinder]]:
        """Outer wall and island as upright boxes and cylinders, for the simulator."""
        t = self.wall_thickness
        (ax, ay), (bx, by) = self.outer, self.island
        if self.kind == "ring":
            boxes = [
                Box(0, ay + t / 2, ax + t, t / 2),
                Box(0, -ay - t / 2, ax + t, t / 2),
                Box(ax + t / 2, 0, t / 2, ay),
                Box(-ax - t / 2, 0, t / 2, ay),
                Box(0, 0, bx, by),
            ]
            return boxes, []
        h = self._straight
        boxes = [Box(0, ay + t / 2, h, t / 2), Box(0, -ay - t / 2, h, t / 2)]
        boxes += _arc_boxes(h, ay + t / 2, t / 2, (ay + t) * math.tan(math.pi / (2 * ARC_SEGMENTS)))
        cylinders = [Cylinder(h, 0, by), Cylinder(-h, 0, by)]
        if h > 0:
            boxes.append(Box(0, 0, h, by))
        return boxes, cylinders

    def road_plates(self) -> list[Box]:
        """Floor plates that cover the road and nothing a robot can see beyond it."""
        (ax, ay), (bx, by) = self.outer, self.island
        if self.kind == "ring":
            return [
                Box(0, (ay + by) / 2, ax, (ay - by) / 2),
                Box(0, -(ay + by) / 2, ax, (ay - by) / 2),
                Box((ax + bx) / 2, 0, (ax - bx) / 2, by),
                Box(-(ax + bx) / 2, 0, (ax - bx) / 2, by),
            ]
        h, half = self._straight, (ay - by) / 2
        plates = [Box(0, (ay + by) / 2, h, half), Box(0, -(ay + by) / 2, h, half)]
        tangential = ay * math.tan(math.pi / (2 * ARC_SEGMENTS))
        return plates + _arc_boxes(h, (ay + by) / 2, half, tangential)

    # --- centre line -------------------------------------------------------------------

    @cached_property
    def centre_vertices(self) -> np.ndarray:
        """The centre line as a closed clockwise polyline from the top straight's left end.

        (V, 2) float64; the last vertex repeats the first.
        """
        cx, cy = (self.outer[0] + self.island[0]) / 2, (self.outer[1] + self.island[1]) / 2
        if self.kind == "ring":
            pts = [(-cx, cy), (cx, cy), (cx, -cy), (-cx, -cy), (-cx, cy)]
            return np.array(pts, dtype=np.float64)
        h = self._straight
        n = 4 * ARC_SEGMENTS
        right = np.linspace(math.pi / 2, -math.pi / 2, n + 1)
        left = np.linspace(-math.pi / 2, -3 * math.pi / 2, n + 1)
        arc_r = np.stack([h + cy * np.cos(right), cy * np.sin(right)], axis=1)
        arc_l = np.stack([-h + cy * np.cos(left), cy * np.sin(left)], axis=1)
        pts = np.concatenate([[(-h, cy)], arc_r, arc_l])
        keep = np.r_[True, np.any(np.abs(np.diff(pts, axis=0)) > 1e-12, axis=1)]
        return pts[keep]  # a circle (h = 0) has no straights

    @cached_property
    def _cumulative(self) -> np.ndarray:
        seg = np.diff(self.centre_vertices, axis=0)
        return np.concatenate([[0.0], np.cumsum(np.hypot(seg[:, 0], seg[:, 1]))])

    @property
    def length(self) -> float:
        """Length of the centre line (m)."""
        return float(self._cumulative[-1])

    def arc_step(self, before: np.ndarray, after: np.ndarray) -> np.ndarray:
        """after − before along the centre line (m), unwrapped across s = 0: a step moves
        far less than half a lap."""
        length = self.length
        return (after - before + length / 2) % length - length / 2

    def arc_length(self, xy: np.ndarray) -> np.ndarray:
        """s(x, y) in [0, length): clockwise arc length of the nearest centre-line point.

        (..., 2) → (...); s = 0 lies `origin` metres past the top straight's left end.
        """
        xy = np.asarray(xy, dtype=np.float64)
        v = self.centre_vertices
        a, d = v[:-1], np.diff(v, axis=0)  # (S, 2)
        rel = xy[..., None, :] - a  # (..., S, 2)
        lengths2 = np.einsum("sk,sk->s", d, d)
        t = np.clip(np.einsum("...sk,sk->...s", rel, d) / lengths2, 0.0, 1.0)
        gap = rel - t[..., None] * d
        nearest = np.argmin(np.einsum("...sk,...sk->...s", gap, gap), axis=-1)
        cum = self._cumulative
        seg_len = np.sqrt(lengths2)
        t_near = np.take_along_axis(t, nearest[..., None], axis=-1)[..., 0]
        s = cum[nearest] + t_near * seg_len[nearest]
        return np.mod(s - self.origin, self.length)

    def ray_arc(self, xy: np.ndarray) -> np.ndarray:
        """s in [0, length) of the centre-line point on the ray from the arena's centre
        through (x, y). (..., 2) → (...).

        Both walls are convex around the centre, so each ray crosses the road once: this
        position is continuous and strictly monotone along any path round the road, where
        `arc_length`'s nearest point collapses an outer corner's square to one vertex and
        jumps at an inner corner (tests/test_passes.py).
        """
        xy = np.asarray(xy, dtype=np.float64)
        u = xy / np.maximum(np.hypot(xy[..., :1], xy[..., 1:]), 1e-12)  # (..., 2) unit
        v = self.centre_vertices
        a, d = v[:-1], np.diff(v, axis=0)  # (S, 2)
        ux, uy = u[..., None, 0], u[..., None, 1]  # (..., 1)
        denom = ux * d[:, 1] - uy * d[:, 0]  # u × d, (..., S)
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = (a[:, 0] * uy - a[:, 1] * ux) / denom  # where on the segment: a × u / u × d
            t = (a[:, 0] * d[:, 1] - a[:, 1] * d[:, 0]) / denom  # how far out: a × d / u × d
        hit = (lam >= 0) & (lam <= 1) & (t > 0)
        seg = np.argmax(hit, axis=-1)  # a vertex shared by two segments: either gives its s
        lam_hit = np.clip(np.take_along_axis(lam, seg[..., None], axis=-1)[..., 0], 0.0, 1.0)
        cum = self._cumulative
        s = cum[seg] + lam_hit * (cum[seg + 1] - cum[seg])
        return np.mod(s - self.origin, self.length)

    def centre_pose(self, s: float) -> tuple[float, float, float]:
        """(x, y, yaw) on the centre line at arc length s, heading clockwise."""
        cum, v = self._cumulative, self.centre_vertices
        u = (s + self.origin) % self.length
        i = int(np.clip(np.searchsorted(cum, u, side="right") - 1, 0, len(cum) - 2))
        d = v[i + 1] - v[i]
        frac = (u - cum[i]) / (cum[i + 1] - cum[i])
        x, y = v[i] + frac * d
        return float(x), float(y), math.atan2(d[1], d[0])

    def start_poses(self, heading: str = HEADINGS[0]) -> np.ndarray:
        """Fig. 5 / SPEC §2: three poses at 0, 1/3 and 2/3 of the centre line, heading
        clockwise, or turned by 180° for `heading="counterclockwise"`. (3, 3)."""
        if heading not in HEADINGS:
            raise ValueError(f"heading {heading!r}: one of {HEADINGS}")
        step = self.length / START_POINTS
        poses = np.array([self.centre_pose(k * step) for k in range(START_POINTS)])
        if heading == "counterclockwise":
            poses[:, 2] = np.arctan2(-np.sin(poses[:, 2]), -np.cos(poses[:, 2]))  # yaw + π
        return poses


def _arc_boxes(h: float, radius: float, half_radial: float, half_tangential: float) -> list[Box]:
    """Boxes tiling the two half circles of a stadium at `radius` around (±h, 0)."""
    boxes = []
    for k in range(ARC_SEGMENTS):
        theta = math.pi * (k + 0.5) / ARC_SEGMENTS - math.pi / 2  # right end: −90°..90°
        for sign, angle in ((1, theta), (-1, theta + math.pi)):
            x = sign * h + radius * math.cos(angle)
            y = radius * math.sin(angle)
            boxes.append(Box(x, y, half_radial, half_tangential, angle))
    return boxes

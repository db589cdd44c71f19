"""One pybullet scene: walls, road, robots; synchronous moves, collisions, sensors, restart.

Each scene owns its own DIRECT client, so many scenes run side by side in one process
with no shared pybullet state. Poses are planar (x, y, yaw); pybullet is used for what it
is good at here: ray tests (distance sensors) and the reference camera (`camera=pybullet`;
the default `camera=raycast` renders the same images without it, many scenes at once).
Collisions are exact disc-versus-geometry tests on the arena (SPEC §2), independent of the
renderer.
"""

from __future__ import annotations

import contextlib
import math
from typing import Any, Final

import numpy as np

from mrbench.sim import kinematics, optics
from mrbench.sim.arena import Arena
from mrbench.sim.bullet import p
from mrbench.sim.camera import PybulletCamera
from mrbench.sim.raycast import RaycastCamera, others_of
from mrbench.sim.rules import CONTACTS, RESTART_TURNS

WALL: Final = "wall"
ROBOT: Final = "robot"
RAY_EPS: Final[float] = 1e-5  # rays start this far outside the robot's surface
BACKUP_STEP: Final[float] = 1e-3  # m: resolution of the restart's backing up
# The clockwise restart's turn is blocked where more than this share of the image's bottom row
# across the body's width shows a wall: a wall the body grazes, driving along it, covers 2 of
# the 16 columns; counting any one column as blocked turned 8 of the 2,448 restarts of
# tests/test_rules.py's every-heading check counterclockwise.
AHEAD_BLOCKED: Final[float] = 0.25


class Scene:
    """Robots named `agents` in one arena. Moves take actions; randomness comes from outside."""

    def __init__(
        self,
        arena: Arena,
        robots: Any,
        camera: Any,
        agents: list[str] | None = None,
    ) -> None:
        self.arena = arena
        self.agents = list(agents) if agents is not None else list(robots.agents)
        self.speeds = np.array([robots.agents[a] for a in self.agents], dtype=np.float64)
        self.radius = float(robots.diameter) / 2
        self.height = float(robots.height)
        self.table = kinematics.action_table(robots.actions)
        self.noise = (float(robots.noise.translation), float(robots.noise.rotation_deg))
        self.sensor_range = float(robots.sensors.range)
        count = int(robots.sensors.count)
        self.sensor_angles = kinematics.sensor_angles(count)  # from the heading, CCW
        self.backup = float(robots.restart.backup)
        self.rotate = math.radians(robots.restart.rotate_deg)
        self.turn = str(robots.restart.get("turn", RESTART_TURNS[0]))
        self.contact = str(robots.get("contact", CONTACTS[0]))
        self.poses = np.zeros((len(self.agents), 3))  # (N, 3) x, y, yaw
        # the last step's robot–robot contacts: (i, j, makers), i < j, makers ⊆ {i, j}
        self.contacts: list[tuple[int, int, tuple[int, ...]]] = []

        self.client = p.connect(p.DIRECT)
        road_ids, island_ids, self.robot_ids = self._build()
        values = camera.pixels
        self.road_value = int(values.road)
        self.island_value = int(values.island)
        self.robot_value = int(values.robot)
        lut = np.full(p.getNumBodies(physicsClientId=self.client) + 1, values.other, np.uint8)
        lut[np.asarray(road_ids) + 1] = values.road
        lut[np.asarray(self.robot_ids) + 1] = values.robot
        raw_lut = lut.copy()
        raw_lut[np.asarray(island_ids) + 1] = values.island
        self.camera: PybulletCamera | RaycastCamera
        if camera.backend == "raycast":
            self.camera = RaycastCamera(camera, arena, self.radius, self.height)
        else:
            self.camera = PybulletCamera(self.client, camera, self.radius, lut, raw_lut)
        self.ahead = optics.ahead_columns(camera, self.radius)  # bottom row: the floor next

    # --- construction --------------------------------------------------------------------

    def _body(self, shape: int, x: float, y: float, z: float, yaw: float = 0.0) -> int:
        orn = p.getQuaternionFromEuler([0, 0, yaw])
        return p.createMultiBody(0, shape, -1, [x, y, z], orn, physicsClientId=self.client)

    def _box(self, hx: float, hy: float, hz: float) -> int:
        return p.createCollisionShape(
            p.GEOM_BOX, halfExtents=[hx, hy, hz], physicsClientId=self.client
        )

    def _build(self) -> tuple[list[int], list[int], list[int]]:
        """Bodies: (road plates, the island's walls, robots)."""
        boxes, cylinders = self.arena.wall_shapes()
        h = self.arena.wall_height
        bx, by = self.arena.island
        island = []  # the island's walls: their centres lie inside it, the outer wall's outside
        for b in boxes:
            body = self._body(self._box(b.hx, b.hy, h / 2), b.x, b.y, h / 2, b.yaw)
            if abs(b.x) <= bx and abs(b.y) <= by:
                island.append(body)
        for c in cylinders:
            shape = p.createCollisionShape(
                p.GEOM_CYLINDER, radius=c.radius, height=h, physicsClientId=self.client
            )
            island.append(self._body(shape, c.x, c.y, h / 2))
        road = [
            self._body(self._box(b.hx, b.hy, 0.005), b.x, b.y, -0.005, b.yaw)
            for b in self.arena.road_plates()
        ]
        robot_shape = p.createCollisionShape(
            p.GEOM_CYLINDER, radius=self.radius, height=self.height, physicsClientId=self.client
        )
        robots = [self._body(robot_shape, 0, 0, -10 * self.height) for _ in self.agents]
        return road, island, robots

    def close(self) -> None:
        if self.client >= 0:
            p.disconnect(physicsClientId=self.client)
            self.client = -1

    def __del__(self) -> None:
        with contextlib.suppress(Exception):  # at interpreter shutdown pybullet may be gone
            self.close()

    # --- state ---------------------------------------------------------------------------

    def place(self, poses: np.ndarray) -> None:
        """Put every robot at a pose. (N, 3) x, y, yaw."""
        self.poses = np.array(poses, dtype=np.float64).reshape(len(self.agents), 3)
        for i in range(len(self.agents)):
            self._sync(i)

    def _sync(self, i: int) -> None:
        x, y, yaw = self.poses[i]
        p.resetBasePositionAndOrientation(
            self.robot_ids[i],
            [x, y, self.height / 2],
            p.getQuaternionFromEuler([0, 0, yaw]),
            physicsClientId=self.client,
        )

    def overlaps(self, xy: np.ndarray, skip: int) -> tuple[np.ndarray, np.ndarray]:
        """Whether discs at xy (M, 2) would overlap a wall, or a robot other than `skip`."""
        wall = self.arena.clearance(xy) < self.radius
        others = np.delete(self.poses[:, :2], skip, axis=0)  # (N-1, 2)
        gaps = np.linalg.norm(xy[:, None, :] - others[None], axis=-1)  # (M, N-1)
        robot = np.any(gaps < 2 * self.radius, axis=1)
        return wall, robot

    # --- one synchronous step ------------------------------------------------------------

    def step(self, actions: np.ndarray, rng: np.random.Generator | None) -> list[str | None]:
        """Move every robot at once, undo the moves that collide; the collision of each.

        A robot whose disc would overlap a wall collides with the wall. Two whose discs
        would overlap make a contact (`self.contacts`), charged by `robots.contact`: to
        both (`both`) or to the robot that moved into the other (`maker`, see `_makers`);
        a charged robot's move is undone. Undoing a move can put a robot back where another
        one just moved, so the check repeats until no new collision appears.
        """
        moves = kinematics.displacements(self.table, actions, self.speeds, rng, *self.noise)
        proposed = kinematics.apply(self.poses, moves)
        wall = self.arena.clearance(proposed[:, :2]) < self.radius  # (N,)
        hit: list[str | None] = [WALL if w else None for w in wall]
        events: dict[tuple[int, int], set[int]] = {}  # (i, j), i < j → who moved into whom
        while True:
            undone = np.array([h is not None for h in hit])  # (N,)
            final = np.where(undone[:, None], self.poses, proposed)
            gaps = np.linalg.norm(final[:, None, :2] - final[None, :, :2], axis=-1)
            np.fill_diagonal(gaps, np.inf)
            pairs = [
                (i, j)
                for i, j in zip(*np.nonzero(np.triu(gaps < 2 * self.radius)), strict=True)
                if not (undone[i] and undone[j])
            ]
            if not pairs:
                break
            for i, j in pairs:
                makers = self._makers(int(i), int(j), final, undone)
                events.setdefault((int(i), int(j)), set()).update(makers)
                charged = makers if self.contact == "maker" else (int(i), int(j))
                for k in charged:
                    if hit[k] is None:
                        hit[k] = ROBOT
        self.contacts = [(i, j, tuple(sorted(m))) for (i, j), m in sorted(events.items())]
        self.poses = final
        for i in range(len(self.agents)):
            self._sync(i)
        return hit

    def _makers(self, i: int, j: int, final: np.ndarray, undone: np.ndarray) -> tuple[int, ...]:
        """Who of touching robots i and j moved into the other, from the poses before and
        after the move: each whose move alone (the other where it stood) would touch it;
        where neither alone would, each whose move closed on the other."""
        before = self.poses[:, :2]
        pair = (i, j)
        alone = tuple(
            k
            for k, o in (pair, pair[::-1])
            if np.linalg.norm(final[k, :2] - before[o]) < 2 * self.radius and not undone[k]
        )
        if alone:
            return alone
        closing = tuple(
            k
            for k, o in (pair, pair[::-1])
            if not undone[k] and np.dot(final[k, :2] - before[k], before[o] - before[k]) > 0
        )
        return closing or tuple(k for k in pair if not undone[k])

    def restart(self, i: int) -> None:
        """SPEC §2 restart: back up to `backup` m (less if that would collide), then rotate
        (`robots.restart.turn`): `road`, `rotate_deg` toward the half of the robot's own
        image that shows more road; `clockwise`, see `_clockwise_turn`."""
        x, y, yaw = self.poses[i]
        distances = np.arange(0.0, self.backup + BACKUP_STEP / 2, BACKUP_STEP)
        xy = np.stack([x - distances * math.cos(yaw), y - distances * math.sin(yaw)], axis=1)
        wall, robot = self.overlaps(xy, skip=i)
        blocked = np.flatnonzero(wall | robot)
        last = blocked[0] - 1 if len(blocked) else len(distances) - 1
        self.poses[i, :2] = xy[max(last, 0)]
        self._sync(i)
        if self.turn == "clockwise":
            turn = self._clockwise_turn(i)
        else:
            image = self.camera.image(self.poses, i)  # (H, W) uint8
            half = image.shape[1] // 2
            left = np.count_nonzero(image[:, :half] == self.road_value)
            right = np.count_nonzero(image[:, image.shape[1] - half :] == self.road_value)
            turn = self.rotate if left > right else -self.rotate  # ties turn clockwise
        self.poses[i, 2] = kinematics.wrap_angle(yaw + turn)
        self._sync(i)

    def _clockwise_turn(self, i: int) -> float:
        """The rotation, a nonzero multiple of `rotate_deg` (the smallest on a tie), whose
        image would show the island's walls on its right half and none on its left, with the
        most road in its upper half: heading clockwise, the island lies to the right (§4.1).
        Where no rotation does, the one whose right half shows the most island more than its
        left. Never 0:
        §4.1's restart "rotates in clockwise or in counter-clockwise", and keeping the
        heading where the back-up is blocked repeats the same collision every step. A turn
        whose image's bottom row shows a wall where the body drives next (`self.ahead`,
        `AHEAD_BLOCKED`) comes last: without that, a robot wedged at the island's corner
        turned back and forth into it. A robot there is no wall (it drives on): counting
        robots too turned trained robots counterclockwise three times as often."""
        steps = max(2, round(2 * math.pi / self.rotate))
        turns = np.array([k * self.rotate for k in range(1, steps)])
        turns = np.where(turns > math.pi + 1e-9, turns - 2 * math.pi, turns)  # (T,) rad
        turns = turns[np.argsort(np.abs(turns) + 1e-6 * np.sign(turns), kind="stable")]  # cw first
        candidates = np.repeat(self.poses[None], len(turns), axis=0)  # (T, N, 3)
        candidates[:, i, 2] += turns
        raw = self.camera.raw_views(candidates, i)  # (T, H, W) uint8, four-valued
        island = raw == self.island_value  # (T, H, W) bool
        half = island.shape[2] // 2
        left, right = island[:, :, :half].sum((1, 2)), island[:, :, -half:].sum((1, 2))  # (T,)
        road = (raw[:, : raw.shape[1] // 2] == self.road_value).sum((1, 2))  # (T,) far road
        score = np.where((left == 0) & (right > 0), road, -1e9 + right - left)
        row = raw[:, -1, self.ahead]  # (T, columns) uint8
        wall = (row != self.road_value) & (row != self.robot_value)  # (T, columns) bool
        blocked = wall.mean(axis=1) > AHEAD_BLOCKED  # (T,)
        score = np.where(blocked, score - 1e12, score)
        return float(turns[int(np.argmax(score))])

    # --- sensing -------------------------------------------------------------------------

    def sensors(self) -> np.ndarray:
        """8 distance readings per robot, from its surface, clipped to the range. (N, 8) m."""
        n, k = len(self.agents), len(self.sensor_angles)
        angles = self.poses[:, 2:3] + self.sensor_angles[None]  # (N, K)
        unit = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=-1)
        centre = np.concatenate([self.poses[:, :2], np.full((n, 1), self.height / 2)], axis=1)
        start = centre[:, None] + unit * (self.radius + RAY_EPS)
        end = centre[:, None] + unit * (self.radius + self.sensor_range)
        hits = p.rayTestBatch(
            start.reshape(-1, 3).tolist(), end.reshape(-1, 3).tolist(), physicsClientId=self.client
        )
        fraction = np.array([h[2] if h[0] >= 0 else 1.0 for h in hits]).reshape(n, k)
        return RAY_EPS + fraction * (self.sensor_range - RAY_EPS)

    def images(self) -> np.ndarray:
        """Every robot's camera image. (N, H, W) uint8."""
        return self.camera.images(self.poses)


def images_of(scenes: list[Scene]) -> list[np.ndarray]:
    """Every robot's image in each scene, (N, H, W) uint8 each: the ray-cast camera renders
    all scenes in one call (an evaluation's train.eval_runs scenes step in lockstep)."""
    camera = scenes[0].camera if scenes else None
    same_size = len({len(w.agents) for w in scenes}) == 1
    if not (isinstance(camera, RaycastCamera) and same_size):  # scenes share one config
        return [w.images() for w in scenes]
    poses = np.stack([w.poses for w in scenes])  # (W, N, 3)
    others = others_of(poses)  # (W, N, N − 1, 2)
    n = poses.shape[1]
    images = camera.render(poses.reshape(-1, 3), others.reshape(len(scenes) * n, n - 1, 2))
    return list(images.reshape(len(scenes), n, *images.shape[1:]))  # W × (N, H, W) uint8

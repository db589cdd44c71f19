"""Distance sensors, synchronous moves, collisions and the restart, checked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mrbench.config import compose
from mrbench.sim.arena import Arena
from mrbench.sim.scene import Scene
from tests.conftest import NOISE_OFF

R = 0.11  # robot radius (m)


def test_sensor_readings_match_hand_geometry(scene_at) -> None:
    # fast_1 on the top straight's centre line heading +x; fast_2 0.6 m ahead.
    scene = scene_at([(-0.6, 0.6, 0.0), (0.0, 0.6, 0.0)], ["fast_1", "fast_2"])
    readings = scene.sensors()  # (2, 8) m, from each robot's surface, every 45° CCW
    diagonal = 0.4 * math.sqrt(2) - R  # to the outer wall (y = 1.0) or the island (y = 0.2)
    expected = [
        0.6 - 2 * R,  # 0°: fast_2's surface
        diagonal,  # 45°: outer wall
        0.4 - R,  # 90°: outer wall
        diagonal,  # 135°
        0.9 - R,  # 180°: the left wall at x = -1.5
        1.0,  # 225°: nothing within the 1 m range (the left wall is 1.27 m away)
        0.4 - R,  # 270°: the island
        diagonal,  # 315°: the island's top face
    ]
    np.testing.assert_allclose(readings[0], expected, atol=1e-3)
    assert readings[1][4] == pytest.approx(0.6 - 2 * R, abs=1e-3)  # fast_2 sees fast_1 behind


def test_oval_sensors_see_the_curved_wall() -> None:
    oval = compose([*NOISE_OFF, "arena=oval"])
    scene = Scene(Arena.from_config(oval.arena), oval.robots, oval.camera, ["slow"])
    try:
        scene.place(np.array([[1.1, 0.0, 0.0]]))  # the right apex of the centre line
        readings = scene.sensors()[0]
        # 45°: from (0.6, 0) relative to the arc's centre, |(0.6 + t c, t s)| = 1 gives
        # t² + 1.2 c t - 0.64 = 0 with c = cos 45°: t = 0.4813 m.
        t = (-1.2 * math.cos(math.pi / 4) + math.sqrt(0.72 + 2.56)) / 2
        assert readings[0] == pytest.approx(1.0 - 0.6 - R, abs=1e-3)  # outer arc
        assert readings[1] == pytest.approx(t - R, abs=1e-3)
        assert readings[4] == pytest.approx(0.6 - 0.2 - R, abs=1e-3)  # the island's end
    finally:
        scene.close()


def test_driving_into_a_wall_collides_where_the_disc_first_overlaps(scene_at) -> None:
    # Heading +y toward the outer wall at y = 1.0 from y = 0.6, 4.8 cm a step: the disc
    # overlaps once y + 0.11 > 1.0, i.e. at step 7 (y would be 0.936).
    scene = scene_at([(-0.6, 0.6, math.pi / 2)], ["fast_1"])
    for step in range(1, 7):
        assert scene.step(np.array([0]), None) == [None], step
        assert scene.poses[0, 1] == pytest.approx(0.6 + 0.048 * step)
    assert scene.step(np.array([0]), None) == ["wall"]
    assert scene.poses[0, 1] == pytest.approx(0.6 + 0.048 * 6)  # the move is undone
    assert scene.poses[0, 2] == pytest.approx(math.pi / 2)


def test_two_robots_driven_together_both_collide_with_a_robot(scene_at) -> None:
    # 0.6 m apart, closing 2 × 4.8 cm a step: gap 0.6 - 0.096 k < 0.22 first at k = 4.
    scene = scene_at([(-0.3, 0.6, 0.0), (0.3, 0.6, math.pi)], ["fast_1", "fast_2"])
    for _ in range(3):
        assert scene.step(np.array([0, 0]), None) == [None, None]
    assert scene.step(np.array([0, 0]), None) == ["robot", "robot"]
    gap = np.linalg.norm(scene.poses[0, :2] - scene.poses[1, :2])
    assert gap == pytest.approx(0.6 - 3 * 0.096)


def test_the_slow_robot_moves_half_as_far(scene_at) -> None:
    scene = scene_at([(-0.6, 0.6, 0.0), (-0.6, -0.6, math.pi)], ["slow", "fast_1"])
    scene.step(np.array([3, 3]), None)
    assert scene.poses[0, 0] + 0.6 == pytest.approx(0.0135)
    assert math.degrees(scene.poses[0, 2]) == pytest.approx(-2.6)
    assert scene.poses[1, 0] + 0.6 == pytest.approx(-0.027)


def test_an_undone_move_can_block_the_robot_behind(scene_at) -> None:
    # fast_2 hits the wall and goes back; fast_1 moves into where fast_2 now is again.
    scene = scene_at([(-0.6, 0.60, math.pi / 2), (-0.6, 0.85, math.pi / 2)], ["fast_1", "fast_2"])
    assert scene.step(np.array([0, 0]), None) == ["robot", "wall"]
    np.testing.assert_allclose(scene.poses[:, 1], [0.60, 0.85])


def test_restart_backs_up_and_turns_toward_the_road(first_at) -> None:
    scene = first_at([(-0.6, 0.888, math.pi / 2)], ["fast_1"])  # facing the outer wall
    scene.restart(0)
    _, y, yaw = scene.poses[0]
    assert y == pytest.approx(0.788, abs=1e-9)  # backed up the full 0.10 m
    # Facing +y at the top-left, the corridor runs away to the right (clockwise): the
    # right half of the image shows more road, so the robot turns 30° clockwise.
    assert math.degrees(yaw) == pytest.approx(90 - 30)


@pytest.mark.parametrize(("yaw", "turned"), [(60.0, 30.0), (120.0, 150.0)])
def test_restart_turns_toward_the_half_that_shows_more_road(
    first_at, yaw: float, turned: float
) -> None:
    # On the top straight facing 30° off the wall's normal: the corridor runs away on the
    # side the robot leans to, and that half of its image shows ~4x the road (measured:
    # 60 against 267 pixels at 60°, the mirror at 120°). Not the tie rule: reversed, it fails.
    scene = first_at([(0.0, 0.6, math.radians(yaw))], ["fast_1"])
    image = scene.camera.image(scene.poses, 0)
    half = image.shape[1] // 2
    left, right = (image[:, :half] == 255).sum(), (image[:, -half:] == 255).sum()
    assert (right > 2 * left) if yaw < 90 else (left > 2 * right)
    scene.restart(0)
    assert math.degrees(scene.poses[0, 2]) == pytest.approx(turned)


def test_restart_backs_up_less_when_something_is_behind(scene_at) -> None:
    scene = scene_at([(-0.6, 0.888, math.pi / 2), (-0.6, 0.888 - 0.22 - 0.05, 0.0)])
    scene.restart(0)
    gap = scene.poses[0, 1] - scene.poses[1, 1]
    assert 0.22 <= gap < 0.22 + 1e-3  # stopped within one millimetre of the robot behind


def test_restart_never_leaves_an_overlap(cfg, scene_at) -> None:
    rng = np.random.default_rng(0)
    scene = scene_at([tuple(pose) for pose in Arena.from_config(cfg.arena).start_poses()])
    restarts = 0
    for _ in range(600):
        hits = scene.step(rng.integers(0, 5, size=3), rng)
        for i, hit in enumerate(hits):
            if hit is not None:
                scene.restart(i)
                restarts += 1
        assert np.all(scene.arena.clearance(scene.poses[:, :2]) >= R)
        gaps = np.linalg.norm(scene.poses[:, None, :2] - scene.poses[None, :, :2], axis=-1)
        assert np.all(gaps[~np.eye(3, dtype=bool)] >= 2 * R)
    assert restarts > 20  # the random walk really collided

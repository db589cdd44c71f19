"""The ray-cast camera against the reference, pybullet's tiny renderer, pixel by pixel."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mrbench.config import compose
from mrbench.env.multi_robot import MultiRobotEnv
from mrbench.sim.arena import Arena
from mrbench.sim.raycast import RaycastCamera, others_of
from mrbench.sim.scene import Scene, images_of


def _scenes(arena: Arena, radius: float, n: int, robots: int, seed: int) -> list[np.ndarray]:
    """Random poses on the road, the discs clear of the walls and of each other."""
    rng = np.random.default_rng(seed)
    (ax, ay) = arena.outer
    scenes = []
    while len(scenes) < n:
        xy = rng.uniform([-ax, -ay], [ax, ay], (robots, 2))
        if np.any(arena.clearance(xy) <= radius):
            continue
        gaps = np.linalg.norm(xy[:, None] - xy[None], axis=-1) + np.eye(robots) * 9
        if gaps.min() <= 2 * radius:
            continue
        scenes.append(np.column_stack([xy, rng.uniform(-math.pi, math.pi, robots)]))
    return scenes


@pytest.mark.parametrize(("arena", "scenes"), [("ring", 300), ("oval", 100)])
def test_agrees_with_pybullet_on_random_scenes(arena: str, scenes: int) -> None:
    cfg = compose([f"arena={arena}", "camera=pybullet"])
    scene = Scene(Arena.from_config(cfg.arena), cfg.robots, cfg.camera)
    ray = RaycastCamera(cfg.camera, scene.arena, scene.radius, scene.height)
    try:
        same = total = 0
        kinds = set()
        for poses in _scenes(scene.arena, scene.radius, scenes, 3, seed=1):
            scene.place(poses)
            reference, cast = scene.images(), ray.images(poses)
            same += int(np.count_nonzero(reference == cast))
            total += reference.size
            kinds |= set(np.unique(cast).tolist())
    finally:
        scene.close()
    assert kinds == {0, 127, 255}  # the scenes show road, robots and walls
    assert same / total >= 0.995  # measured: ring 99.97 %, oval 99.92 %


def test_sampling_offsets_are_pybullets() -> None:
    """One pixel off loses the agreement (it is not luck)."""
    cfg = compose(["camera=pybullet"])
    scene = Scene(Arena.from_config(cfg.arena), cfg.robots, cfg.camera, ["slow"])
    ray = RaycastCamera(cfg.camera, scene.arena, scene.radius, scene.height)
    try:
        scene.place(np.array([[-0.6, 0.6, 0.0]]))  # down the top straight
        reference = scene.images()[0]
    finally:
        scene.close()
    cast = ray.images(np.array([[-0.6, 0.6, 0.0]]))[0]
    assert np.mean(cast == reference) >= 0.998
    shifted = np.roll(cast, 1, axis=0)
    assert np.mean(shifted == reference) < 0.97


def test_the_backend_is_a_config_choice_and_worlds_render_together() -> None:
    cfg = compose(["camera=raycast"])
    envs = [MultiRobotEnv(cfg, mode="test") for _ in range(3)]
    try:
        assert all(isinstance(env.scene.camera, RaycastCamera) for env in envs)
        for j, env in enumerate(envs):
            env.reset(seed=j)
        together = images_of([env.scene for env in envs])
        for env, images in zip(envs, together, strict=True):
            np.testing.assert_array_equal(images, env.scene.images())
    finally:
        for env in envs:
            env.close()


def test_a_lone_robot_sees_no_robot_and_absent_robots_are_nan() -> None:
    cfg = compose([])
    arena = Arena.from_config(cfg.arena)
    ray = RaycastCamera(cfg.camera, arena, cfg.robots.diameter / 2, cfg.robots.height)
    poses = np.array([[-0.6, 0.6, 0.0], [-0.1, 0.6, 0.0]])  # the second 0.5 m ahead
    with_robot = ray.images(poses)[0]
    assert np.any(with_robot == 127)
    absent = ray.render(poses[:1], np.full((1, 1, 2), np.nan))[0]
    alone = ray.images(poses[:1])[0]
    np.testing.assert_array_equal(absent, alone)
    assert not np.any(alone == 127)
    assert others_of(poses).shape == (2, 1, 2) and others_of(poses[:1]).shape == (1, 0, 2)


def test_a_camera_above_the_tops_is_refused_for_raycast_only() -> None:
    from mrbench.config import ConfigError

    with pytest.raises(ConfigError, match=r"camera\.mount_height.*camera=pybullet"):
        compose(["camera.mount_height=0.5"])
    assert compose(["camera=pybullet", "camera.mount_height=0.5"]).camera.mount_height == 0.5


@pytest.mark.parametrize("arena", ["ring", "oval"])
def test_culling_robots_outside_the_view_cone_changes_no_pixel(arena: str) -> None:
    """Only (image, robot) pairs some ray can meet are ray-cast: the same images as all."""
    cfg = compose([f"arena={arena}"])
    scene = Scene(Arena.from_config(cfg.arena), cfg.robots, cfg.camera)
    scene.close()
    ray = RaycastCamera(cfg.camera, scene.arena, scene.radius, scene.height)
    uncut = RaycastCamera(cfg.camera, scene.arena, scene.radius, scene.height)
    uncut.half_angle = uncut.reach = math.inf  # every pair
    poses = np.concatenate(_scenes(scene.arena, scene.radius, 200, 3, seed=2))  # (600, 3)
    others = np.concatenate([others_of(p) for p in np.split(poses, 200)])
    culled = ray.render(poses, others)
    np.testing.assert_array_equal(culled, uncut.render(poses, others))
    assert (culled == 127).any(axis=(1, 2)).mean() > 0.1  # robots are in view, not only culled

"""The three-valued camera, both backends: FOV conversion, what a robot sees, never itself."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest

from mrbench.config import compose
from mrbench.sim.arena import Arena
from mrbench.sim.optics import vertical_fov_deg
from mrbench.sim.scene import Scene
from tests.conftest import NOISE_OFF, scene_builder

ROAD, ROBOT, OTHER = 255, 127, 0
BACKENDS = pytest.mark.parametrize("backend", ["pybullet", "raycast"])


@pytest.fixture
def world_on(backend: str) -> Iterator:
    """Like `scene_at`, with the camera backend of the test's parameter."""
    build, made = scene_builder(compose([*NOISE_OFF, f"camera={backend}"]))
    yield build
    for scene in made:
        scene.close()


def test_horizontal_fov_converts_to_pybullets_vertical() -> None:
    # tan(v/2) = tan(60°) · 27/48  →  v = 88.507°
    assert vertical_fov_deg(120.0, 48, 27) == pytest.approx(88.5072, abs=1e-4)
    assert math.tan(math.radians(88.5072 / 2)) == pytest.approx(math.sqrt(3) * 27 / 48, abs=1e-5)
    assert vertical_fov_deg(90.0, 100, 100) == pytest.approx(90.0)


def _robot_columns_at(angle_deg: float, backend: str) -> np.ndarray:
    """Columns where a robot 1 m from the camera, `angle_deg` left of its axis, shows."""
    big = ["arena.outer_length=12", "arena.outer_width=12", f"camera={backend}"]
    cfg = compose([*NOISE_OFF, *big])
    scene = Scene(Arena.from_config(cfg.arena), cfg.robots, cfg.camera, ["slow", "fast_1"])
    try:
        observer = np.array([-3.0, -3.5, 0.0])
        eye = observer[:2] + np.array([scene.radius + cfg.camera.mount_gap, 0.0])  # facing +x
        a = math.radians(angle_deg)
        scene.place(np.array([observer, [eye[0] + math.cos(a), eye[1] + math.sin(a), 0.0]]))
        return np.flatnonzero(np.any(scene.images()[0] == ROBOT, axis=0))
    finally:
        scene.close()


@BACKENDS
def test_the_view_spans_120_degrees_horizontally(backend: str) -> None:
    # Pinhole, camera pitched 15°: a point at camera height and horizontal angle φ lands at
    # column 24 - 24 tan φ / (cos 15° tan 60°). A disc of radius 0.11 m at 1 m spans ±6.3°.
    def column(phi: float) -> float:
        return 24 - 24 * math.tan(math.radians(phi)) / (math.cos(math.radians(15)) * math.sqrt(3))

    seen = _robot_columns_at(50.0, backend)
    assert seen.min() == pytest.approx(column(56.3), abs=1.5)
    assert seen.max() == pytest.approx(column(43.7), abs=1.5)
    assert len(_robot_columns_at(-50.0, backend)) == len(seen)  # and mirrored on the right
    # Its near edge at 68.7°: outside a 120° view (it would show if 120° were taken as
    # pybullet's vertical fov, which makes the horizontal one 144°).
    assert len(_robot_columns_at(75.0, backend)) == 0


@BACKENDS
def test_straight_corridor_looks_symmetric(world_on) -> None:
    scene = world_on([(-0.6, 0.6, 0.0)], ["slow"])  # centre line, looking down the top straight
    image = scene.images()[0]  # (27, 48) uint8
    assert set(np.unique(image)) <= {ROAD, OTHER}
    # The tiny renderer samples column u at x = u: the axis of symmetry is column 24.
    near = image[12:, 1:]  # the near field; the far end of the straight turns right
    np.testing.assert_array_equal(near, near[:, ::-1])
    assert np.all(image[-3:, 20:28] == ROAD)  # road at the bottom centre
    assert np.all(image[10:16, :4] == OTHER) and np.all(image[10:16, -4:] == OTHER)  # walls
    assert np.all(image[:5] == OTHER)  # above the walls: black


@BACKENDS
def test_robot_ahead_is_grey_in_the_middle_columns(world_on) -> None:
    scene = world_on([(-0.6, 0.6, 0.0), (-0.1, 0.6, 0.0)], ["slow", "fast_1"])
    image = scene.images()[0]
    columns = np.flatnonzero(np.any(image == ROBOT, axis=0))
    assert len(columns) >= 4
    assert abs(columns.mean() - 24) <= 1.0
    assert set(np.unique(image)) == {ROAD, ROBOT, OTHER}


@BACKENDS
def test_a_robot_never_sees_its_own_body(world_on) -> None:
    scene = world_on([(0.0, 0.6, 0.0)], ["slow"])  # alone: any 127 pixel would be itself
    rng = np.random.default_rng(0)
    for _ in range(60):
        while True:
            x, y = rng.uniform([-1.4, -0.9], [1.4, 0.9])
            if scene.arena.clearance(np.array([x, y])) > scene.radius:
                break
        scene.place(np.array([[x, y, rng.uniform(-math.pi, math.pi)]]))
        assert not np.any(scene.images()[0] == ROBOT)

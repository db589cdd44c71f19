"""Every action of §3.2 moved by hand, for both speed factors, and the actuation noise."""

from __future__ import annotations

import math

import numpy as np
import pytest
from omegaconf import DictConfig

from mrbench.sim import kinematics

# (forward m, left m, rotation deg CCW) of a fast robot, §3.2.
BY_HAND = {
    0: (0.048, 0.0, 0.0),
    1: (0.032, 0.0, 0.0),
    2: (0.016, 0.0, 0.0),
    3: (0.027, 0.0012, -5.2),  # turn right: clockwise
    4: (0.027, -0.0012, 5.2),
}


@pytest.mark.parametrize("speed", [1.0, 0.5])
@pytest.mark.parametrize("action", sorted(BY_HAND))
@pytest.mark.parametrize("yaw_deg", [0.0, 90.0])
def test_every_action_moves_as_the_paper_says(
    cfg: DictConfig, speed: float, action: int, yaw_deg: float
) -> None:
    table = kinematics.action_table(cfg.robots.actions)
    moves = kinematics.displacements(table, np.array([action]), np.array([speed]))
    pose = np.array([[0.3, -0.2, math.radians(yaw_deg)]])
    out = kinematics.apply(pose, moves)[0]
    fwd, left, rot = (v * speed for v in BY_HAND[action])
    if yaw_deg == 0.0:
        dx, dy = fwd, left
    else:  # heading +y: forward is +y, left is -x
        dx, dy = -left, fwd
    assert out[0] - 0.3 == pytest.approx(dx, abs=1e-6)
    assert out[1] + 0.2 == pytest.approx(dy, abs=1e-6)
    assert math.degrees(out[2]) - yaw_deg == pytest.approx(rot, abs=1e-6)


def test_rotation_comes_after_translation(cfg: DictConfig) -> None:
    """Turn right from heading +x: the translation uses the old heading."""
    table = kinematics.action_table(cfg.robots.actions)
    out = kinematics.apply(np.zeros((1, 3)), kinematics.displacements(table, [3], [1.0]))[0]
    assert out[:2] == pytest.approx([0.027, 0.0012], abs=1e-12)


def test_noise_has_the_configured_spread(cfg: DictConfig) -> None:
    table = kinematics.action_table(cfg.robots.actions)
    rng = np.random.default_rng(0)
    n = 20_000
    moves = kinematics.displacements(table, np.full(n, 3), np.ones(n), rng, 0.03, 0.3)
    assert moves[:, 0].mean() == pytest.approx(0.027, rel=1e-3)
    assert moves[:, 0].std() == pytest.approx(0.03 * 0.027, rel=0.03)
    assert moves[:, 1].std() == pytest.approx(0.03 * 0.0012, rel=0.03)
    assert np.degrees(moves[:, 2]).std() == pytest.approx(0.3, rel=0.03)


def test_zero_noise_draws_nothing(cfg: DictConfig) -> None:
    table = kinematics.action_table(cfg.robots.actions)
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    kinematics.displacements(table, [0, 1], [1.0, 0.5], rng, 0.0, 0.0)
    assert rng.bit_generator.state == state

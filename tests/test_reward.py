"""The reward of §3.2, cases A–D and "otherwise"."""

from __future__ import annotations

import pytest
from omegaconf import DictConfig

from mrbench.env.reward import Rewards, is_far, reward


@pytest.mark.parametrize(
    ("action", "far", "collision", "expected"),
    [
        (0, True, None, 15),  # A: far, straight high
        (2, True, None, 5),  # B: far, straight low
        (1, True, None, 10),  # C: far, another action
        (3, True, None, 10),  # C
        (4, True, None, 10),  # C
        (0, True, "wall", -20),  # D
        (2, False, "robot", -20),  # D
        (0, False, None, 0),  # otherwise: near something, no collision
    ],
)
def test_cases(
    cfg: DictConfig, action: int, far: bool, collision: str | None, expected: int
) -> None:
    assert reward(action, far, collision, cfg.reward) == expected
    assert reward(action, far, collision, Rewards.from_config(cfg.reward)) == expected


def test_far_needs_every_sensor_at_the_threshold() -> None:
    assert is_far([0.15] * 8, 0.15)
    assert not is_far([1.0] * 7 + [0.149], 0.15)

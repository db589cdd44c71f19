"""The reward of §3.2 (cases A–D) as a pure function; its numbers live in conf/reward/."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Rewards:
    """conf/reward/'s numbers as plain floats: a DictConfig lookup costs ≈ 10 µs, and the
    environment reads them for every robot at every step."""

    far_distance: float
    far_by_action: tuple[float, ...]
    collision: float
    otherwise: float

    @classmethod
    def from_config(cls, cfg: Any) -> Rewards:
        return cls(
            float(cfg.far_distance),
            tuple(float(r) for r in cfg.far_by_action),
            float(cfg.collision),
            float(cfg.otherwise),
        )


def is_far(sensors: list[float] | tuple[float, ...], far_distance: float) -> bool:
    """SPEC §2: far away when every distance sensor reads at least `far_distance`."""
    return bool(min(sensors) >= far_distance)


def reward(action: int, far: bool, collision: str | None, cfg: Rewards | Any) -> float:
    """D on a collision; else A/B/C by action when far; else `otherwise`. `cfg`:
    `Rewards` or conf/reward/ itself."""
    if collision is not None:
        return float(cfg.collision)  # D
    if far:
        return float(cfg.far_by_action[action])  # A: action 0, B: action 2, C: the others
    return float(cfg.otherwise)

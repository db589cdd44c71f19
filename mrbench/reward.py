"""The reward of §3.2 (cases A–D) as a pure function; its numbers live in conf/reward/."""

from __future__ import annotations

from typing import Any


def is_far(sensors: list[float] | tuple[float, ...], far_distance: float) -> bool:
    """SPEC §2: far away when every distance sensor reads at least `far_distance`."""
    return bool(min(sensors) >= far_distance)


def reward(action: int, far: bool, collision: str | None, cfg: Any) -> float:
    """D on a collision; else A/B/C by action when far; else `otherwise`."""
    if collision is not None:
        return float(cfg.collision)  # D
    if far:
        return float(cfg.far_by_action[action])  # A: action 0, B: action 2, C: the others
    return float(cfg.otherwise)

"""The five actions of §3.2 as planar moves in the robot frame, with actuation noise.

Pure functions over arrays of robots so one call moves every robot of a step.
"""

from __future__ import annotations

import numpy as np


def action_table(actions: list[list[float]]) -> np.ndarray:
    """Config rows [forward m, left m, rotation deg CCW] → (A, 3) float64 in m, m, rad."""
    table = np.asarray(actions, dtype=np.float64).reshape(-1, 3).copy()
    table[:, 2] = np.deg2rad(table[:, 2])
    return table


def displacements(
    table: np.ndarray,
    actions: np.ndarray,
    speeds: np.ndarray,
    rng: np.random.Generator | None = None,
    translation_noise: float = 0.0,
    rotation_noise_deg: float = 0.0,
) -> np.ndarray:
    """Each robot's (forward, left, rotation) for this step. (N,) int, (N,) → (N, 3).

    The speed factor scales translation and rotation (SPEC §2, slow robot). Noise is
    Gaussian: σ = `translation_noise` × each translation component, σ = `rotation_noise_deg`
    added to every rotation (SPEC §2); it is skipped when both are 0 or no rng is given.
    """
    moves = table[np.asarray(actions, dtype=np.int64)] * np.asarray(speeds)[:, None]
    if rng is not None and (translation_noise > 0 or rotation_noise_deg > 0):
        noise = rng.standard_normal(moves.shape)
        moves[:, :2] += noise[:, :2] * translation_noise * moves[:, :2]
        moves[:, 2] += noise[:, 2] * np.deg2rad(rotation_noise_deg)
    return moves


def apply(poses: np.ndarray, moves: np.ndarray) -> np.ndarray:
    """Translate in the robot frame, then rotate (§3.2). (N, 3) x, y, yaw → (N, 3)."""
    cos, sin = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    out = poses.copy()
    out[:, 0] += cos * moves[:, 0] - sin * moves[:, 1]
    out[:, 1] += sin * moves[:, 0] + cos * moves[:, 1]
    out[:, 2] = wrap_angle(poses[:, 2] + moves[:, 2])
    return out


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Angles into [-π, π)."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def sensor_angles(count: int) -> np.ndarray:
    """The distance sensors' directions from the heading, counter-clockwise, evenly spaced.
    (count,) float64 rad."""
    return np.arange(count) * (2 * np.pi / count)

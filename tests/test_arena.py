"""Corridor geometry computed by hand (SPEC §2: ring 3.0 × 2.0 m, island 1.4 × 0.4 m)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mrbench.config import compose
from mrbench.sim.arena import Arena


@pytest.fixture(scope="module")
def ring() -> Arena:
    return Arena.from_config(compose().arena)


@pytest.fixture(scope="module")
def oval() -> Arena:
    return Arena.from_config(compose(["arena=oval"]).arena)


def test_ring_dimensions(ring: Arena) -> None:
    assert ring.corridor_width == pytest.approx(0.8)
    assert ring.length == pytest.approx(2 * (2.2 + 1.2))  # centre line 2.2 × 1.2 m
    assert ring.length / 0.048 == pytest.approx(141.67, abs=0.01)  # ~140 fast steps a lap


def test_oval_dimensions(oval: Arena) -> None:
    assert oval.corridor_width == pytest.approx(0.8)
    assert oval.length == pytest.approx(2 * 1.0 + 2 * math.pi * 0.6, abs=1e-4)


def test_ring_clearance(ring: Arena) -> None:
    points = np.array([[0.0, 0.6], [-1.1, 0.0], [1.4, 0.9], [0.0, 0.0], [0.8, 0.3], [2.0, 0.0]])
    expected = [0.4, 0.4, 0.1, -0.2, math.hypot(0.1, 0.1), -0.5]
    np.testing.assert_allclose(ring.clearance(points), expected, atol=1e-12)


def test_oval_clearance(oval: Arena) -> None:
    points = np.array(
        [[0.0, 0.6], [1.1, 0.0], [0.5 + 0.6 / math.sqrt(2), 0.6 / math.sqrt(2)], [0.0, 0.1]]
    )
    np.testing.assert_allclose(oval.clearance(points), [0.4, 0.4, 0.4, -0.1], atol=1e-12)


def test_arc_length_runs_clockwise_from_the_origin(ring: Arena) -> None:
    # s = 0 lies 0.5 m past the top straight's left end (-1.1, 0.6), i.e. at (-0.6, 0.6).
    points = np.array([[-0.6, 0.6], [0.0, 0.6], [1.1, 0.0], [0.0, -0.6], [-1.1, 0.0]])
    expected = [0.0, 0.6, 1.7 + 0.6, 1.7 + 1.2 + 1.1, 1.7 + 1.2 + 2.2 + 0.6]
    np.testing.assert_allclose(ring.arc_length(points), expected, atol=1e-12)
    # Off the line, a point takes the arc length of its nearest centre-line point.
    assert ring.arc_length(np.array([0.0, 0.9])) == pytest.approx(0.6)


def test_start_poses_are_thirds_heading_clockwise(ring: Arena, oval: Arena) -> None:
    for arena in (ring, oval):
        starts = arena.start_poses()
        s = arena.arc_length(starts[:, :2])
        np.testing.assert_allclose(s, [0, arena.length / 3, 2 * arena.length / 3], atol=1e-9)
        assert np.all(
            arena.clearance(starts[:, :2]) == pytest.approx(0.4, abs=1e-4)
        )  # arcs: 1e-5 chords
    np.testing.assert_allclose(ring.start_poses()[0], [-0.6, 0.6, 0.0], atol=1e-12)
    # Clockwise: on the right side of the ring the robot heads down (-y).
    x, _, yaw = ring.start_poses()[1]
    assert (x, yaw) == pytest.approx((1.1, -math.pi / 2))


def test_counterclockwise_starts_are_the_same_points_turned_half_round(ring: Arena) -> None:
    cw, ccw = ring.start_poses(), ring.start_poses("counterclockwise")
    np.testing.assert_array_equal(ccw[:, :2], cw[:, :2])
    # the right side of the ring: heading up (+y) instead of down; the top: −x instead of +x
    assert ccw[1, 2] == pytest.approx(math.pi / 2) and abs(ccw[0, 2]) == pytest.approx(math.pi)
    with pytest.raises(ValueError, match="one of"):
        ring.start_poses("sideways")


def test_walls_are_where_clearance_says(ring: Arena, oval: Arena) -> None:
    for arena in (ring, oval):
        boxes, cylinders = arena.wall_shapes()
        for b in boxes:  # a wall's centre is off the road
            assert arena.clearance(np.array([b.x, b.y])) < 0
        for c in cylinders:
            assert arena.clearance(np.array([c.x, c.y])) == pytest.approx(-c.radius)
        for plate in arena.road_plates():
            assert arena.clearance(np.array([plate.x, plate.y])) > 0

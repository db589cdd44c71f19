"""Verdict (b)'s pass counter on constructed poses in the default ring (3.0 × 2.0 m walls,
1.4 × 0.4 m island, centre line 2.2 × 1.2 m, 6.8 m long), where a robot's centre keeps
0.11 m (its radius) from every wall."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from mrbench.sim.arena import Arena
from mrbench.trial.metrics import Passes

CONF = "mrbench/conf/arena/"
SPEEDS = {"slow": 0.5, "fast_1": 1.0}
AHEAD = 0.22  # one robot diameter (robots.diameter)


def _arena(kind: str = "ring") -> Arena:
    return Arena.from_config(OmegaConf.load(f"{CONF}{kind}.yaml"))


def _loop(corners: list[tuple[float, float]], step: float = 0.01) -> np.ndarray:
    """A closed clockwise polyline through `corners`, sampled every `step` m. (P, 2)."""
    pts = []
    for a, b in zip(corners, corners[1:] + corners[:1], strict=True):
        a, b = np.array(a), np.array(b)
        n = max(int(np.ceil(np.hypot(*(b - a)) / step)), 1)
        pts.append(a + np.linspace(0, 1, n, endpoint=False)[:, None] * (b - a))
    return np.concatenate(pts)


def _ring_path(x: float, y: float) -> np.ndarray:
    """The rectangle of half extents (x, y) round the centre, clockwise from its top left."""
    return _loop([(-x, y), (x, y), (x, -y), (-x, -y)])


HUG_ISLAND = _ring_path(0.7 + 0.11, 0.2 + 0.11)  # as close to the island as a robot gets
HUG_OUTER = _ring_path(1.5 - 0.11, 1.0 - 0.11)  # as close to the outer wall


def _advance(arena: Arena, path: np.ndarray, position) -> np.ndarray:
    s = position(path)
    return arena.arc_step(s, np.roll(s, -1))  # (P,) m along the road from each point to the next


@pytest.mark.parametrize("path", [HUG_ISLAND, HUG_OUTER], ids=["island", "outer wall"])
def test_the_ray_position_goes_forward_at_every_step_round_the_road(path: np.ndarray) -> None:
    """Fails for the nearest-point projection (`arc_length`): it stands still over an
    outer corner's square and jumps at an inner corner, both measured here too."""
    arena = _arena()
    ray = _advance(arena, path, arena.ray_arc)
    assert (ray > 0).all()  # strictly monotone
    assert ray.max() < 2.5 * 0.01  # no jump: at most 2.5× the path's own 1 cm steps
    assert ray.sum() == pytest.approx(arena.length)  # one lap is one lap
    nearest = _advance(arena, path, arena.arc_length)
    if path is HUG_OUTER:
        assert (nearest == 0).sum() > 50  # 2 × 0.29 m per corner projected onto its vertex
    else:
        assert nearest.max() > 0.4  # a jump of 0.4 m (0.62 m at the island's 0.11 m offset)


def test_on_the_oval_too_the_ray_position_goes_forward_at_every_step() -> None:
    arena = _arena("oval")
    theta = np.linspace(np.pi, -np.pi, 800, endpoint=False)  # clockwise from the left
    spine = np.array(arena._straight * np.sign(np.cos(theta)))  # a path 0.11 m off the island
    radius = arena.island[1] + 0.11
    path = np.stack([spine + radius * np.cos(theta), radius * np.sin(theta)], axis=1)
    ray = _advance(arena, path, arena.ray_arc)
    assert (ray > 0).all() and ray.sum() == pytest.approx(arena.length)


def _infos(fast: tuple[float, float], slow: tuple[float, float], touched: bool = False) -> dict:
    return {
        "fast_1": {"pose": (*fast, 0.0), "touched": ("slow",) if touched else ()},
        "slow": {"pose": (*slow, 0.0), "touched": ("fast_1",) if touched else ()},
    }


def _drive(fast: np.ndarray, slow: np.ndarray, ends: str = "wall") -> Passes:
    """Both robots along their (T, 2) paths, then the run ends (`contact` between them or
    else by a wall or the step limit)."""
    counter = Passes(SPEEDS, _arena(), AHEAD)
    counter.reset(_infos(fast[0], slow[0]))
    for t in range(1, len(fast)):
        last = t == len(fast) - 1
        counter.update(_infos(fast[t], slow[t], touched=last and ends == "contact"))
    counter.close(_infos(fast[-1], slow[-1], touched=ends == "contact"))
    return counter


def _along(path: np.ndarray, start: int, steps: int, every: int) -> np.ndarray:
    return path[(start + every * np.arange(steps)) % len(path)]


def test_a_pass_inside_an_outer_corner_is_counted() -> None:
    """The slow robot stands deep in the top right corner; fast_1 drives past it on the
    inside and the run ends with both in the corner's outer square, where the projection
    puts every point on one vertex. Fails for a counter on `arc_length` (asserted below:
    it has the two level) and for one that counts only passes a robot diameter ahead."""
    arena = _arena()
    slow = np.repeat([(1.39, 0.89)], 40, axis=0)
    fast = np.stack([np.linspace(0.4, 1.25, 40), np.full(40, 0.65)], axis=1)
    assert _drive(fast, slow).total == 1
    ray = arena.ray_arc(np.array([fast[-1], slow[0]]))
    assert 0 < ray[0] - ray[1] < AHEAD  # ahead, by less than a diameter
    nearest = arena.arc_length(np.array([fast[-1], slow[0]]))
    assert nearest[0] == nearest[1]  # the projection: level, on the corner's vertex


def test_no_pass_is_counted_early_at_an_inner_corner() -> None:
    """fast_1 follows the slow robot 0.1 m behind (along the ray position) round the
    island's top right corner, keeping to the island while the slow robot keeps to the outer
    wall: never a pass. Fails for a counter on `arc_length`: its jump at the inner corner
    puts fast_1 ahead (asserted below)."""
    arena = _arena()
    corner = int(np.argmin(np.hypot(*(HUG_ISLAND - (0.81, 0.31)).T)))
    fast = _along(HUG_ISLAND, corner - 40, 80, 1)
    outer = arena.ray_arc(HUG_OUTER)
    gap = [np.argmin(np.abs(arena.arc_step(outer, s + 0.1))) for s in arena.ray_arc(fast)]
    slow = HUG_OUTER[gap]
    assert _drive(fast, slow).total == 0
    d = arena.arc_step(arena.arc_length(slow), arena.arc_length(fast))
    assert d.max() > 0.05  # the projection has fast_1 ahead


def test_a_crossing_counts_once_confirmed_and_not_when_it_falls_back_or_they_meet() -> None:
    top = 0.6  # along the top straight of the centre line, x grows clockwise
    slow = np.repeat([(0.0, top)], 40, axis=0)
    passing = np.stack([np.linspace(-0.2, 0.2, 40), np.full(40, top)], axis=1)
    assert _drive(passing, slow).total == 1  # 0.2 m behind to 0.2 m ahead, then the run ends
    short = passing[:25]  # 0.05 m ahead when the run ends
    assert _drive(short, slow[:25]).total == 1  # ended by a wall or the limit: a pass
    assert _drive(short, slow[:25], ends="contact").total == 0  # they ran into each other
    back = np.concatenate([passing[:25], passing[:25][::-1]])  # ahead by 0.05 m, then back
    assert _drive(back, np.repeat([(0.0, top)], 50, axis=0)).total == 0
    counter = Passes(SPEEDS, _arena(), AHEAD)  # they touch mid-crossing, and drive on
    on = np.stack([np.linspace(-0.2, 0.5, 40), np.full(40, top)], axis=1)
    counter.reset(_infos(on[0], slow[0]))
    for t in range(1, 40):  # 0.16 m ahead at the touch, 0.5 m at the end
        counter.update(_infos(on[t], slow[t], touched=t == 20))
    assert counter.total == 0
    jitter = np.stack([np.tile([-0.01, 0.01], 20), np.full(40, top)], axis=1)
    assert _drive(jitter, slow).total == 1  # to and fro across the slow robot: one (at the end)
    far = np.stack([np.linspace(-0.3, 0.6, 40), np.full(40, top)], axis=1)
    counter = Passes(SPEEDS, _arena(), AHEAD)
    counter.reset(_infos(far[0], slow[0]))
    hits = [counter.update(_infos(f, s)) for f, s in zip(far[1:], slow[1:], strict=True)]
    assert sum(hits) == 1 and np.argmax(hits) + 1 == int(np.argmax(far[:, 0] >= 0.22))


def test_a_head_on_crossing_is_no_pass() -> None:
    """The slow robot drives the other way: the two cross, neither overtakes."""
    top = 0.6
    fast = np.stack([np.linspace(-0.3, 0.3, 40), np.full(40, top)], axis=1)
    slow = np.stack([np.linspace(0.3, -0.3, 40), np.full(40, top)], axis=1)
    assert _drive(fast, slow).total == 0


def _archived(seeds: range) -> list:
    from mrbench.report.aggregate import load

    root = Path(__file__).resolve().parent.parent / "results" / "paper_world"
    if not root.is_dir():
        pytest.skip("nothing archived")
    return [t for t in load([root])["paper_world"].trials if t.seed in seeds]


def _same_counts(trials: list) -> None:
    from mrbench.report import passes, recount

    for trial in trials:
        for before in (None, 20_000):
            assert recount.last_traced(trial, before) == passes.last_traced(trial, before)


def test_compares_fast_recount_is_the_plans_recount() -> None:
    """`report/recount.py` (mrbench compare) counts what the plan's `report/passes.py`
    counts, run by run, on archived trials of both conditions; fails if its ray positions
    for a whole run are not the per-step ones, or its cache answers for another
    evaluation."""
    _same_counts(_archived(range(1)))


@pytest.mark.slow
def test_compares_fast_recount_is_the_plans_recount_on_every_archived_trial() -> None:
    _same_counts(_archived(range(10)))

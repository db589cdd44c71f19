"""Shared fixtures: composed configs with the noise off, and worlds placed by hand."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from omegaconf import DictConfig

from mrbench.config import compose
from mrbench.sim.arena import Arena
from mrbench.sim.world import World

NOISE_OFF = ["robots.noise.translation=0", "robots.noise.rotation_deg=0"]


@pytest.fixture(scope="session")
def cfg() -> DictConfig:
    """The default config (ring, paper robots) with actuation noise off."""
    return compose(NOISE_OFF)


def world_builder(cfg: DictConfig) -> tuple[Callable[..., World], list[World]]:
    """A function that builds worlds of `cfg` placed at given poses, and the list of them
    (for closing)."""
    made: list[World] = []

    def build(poses: list[tuple[float, float, float]], agents: list[str] | None = None) -> World:
        names = agents or list(cfg.robots.agents)[: len(poses)]
        world = World(Arena.from_config(cfg.arena), cfg.robots, cfg.camera, names)
        world.place(np.array(poses, dtype=np.float64))
        made.append(world)
        return world

    return build, made


@pytest.fixture
def world_at(cfg: DictConfig) -> Iterator:
    """Build a world of the named agents placed at the given poses; closed after the test."""
    build, made = world_builder(cfg)
    yield build
    for world in made:
        world.close()


@pytest.fixture(scope="session")
def tiny_runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A run store with the smoke experiment at tiny size (4 complete trials with traces),
    made once per test session; tests must not change it."""
    from tests.test_app import TINY, mrbench

    tmp = tmp_path_factory.mktemp("tiny")
    done = mrbench(tmp, "+experiment=smoke", *TINY)
    assert done.returncode == 0, done.stderr[-2000:]
    return tmp / "runs"

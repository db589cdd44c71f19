"""Shared fixtures: composed configs with the noise off, and pybullet scenes placed by hand."""

from __future__ import annotations

import contextlib
import fcntl
import os
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Final

import numpy as np
import pytest
from omegaconf import DictConfig

from mrbench.config import compose
from mrbench.sim.arena import Arena
from mrbench.sim.scene import Scene

NOISE_OFF = ["robots.noise.translation=0", "robots.noise.rotation_deg=0"]
TINY: Final = ["+experiment=tiny"]  # conf/experiment/tiny.yaml: seconds a trial; -m: 4 trials


def tiny(*overrides: str) -> DictConfig:
    """The tiny experiment's config (one trial: seed 0, no curriculum, unless overridden)."""
    return compose([*TINY, *overrides])


def command(*args: str | Path) -> subprocess.CompletedProcess:
    """`mrbench ARGS` in this process (typer's runner), with a subprocess's returncode,
    stdout and stderr: a second or two less than a new interpreter per call. An exception
    the command lets through is raised here, where a user would see its traceback."""
    from typer.testing import CliRunner

    from mrbench.cli import app

    done = CliRunner().invoke(app, [str(a) for a in args])
    if done.exception is not None and not isinstance(done.exception, SystemExit):
        raise done.exception
    return subprocess.CompletedProcess(list(args), done.exit_code, done.stdout, done.stderr)


def refused(tmp: Path, *args: str) -> subprocess.CompletedProcess:
    """`mrbench run ARGS` in this process, in tmp, trials into tmp/runs: for input the
    pre-check refuses before Hydra starts (input it lets through runs its trial here)."""
    with contextlib.chdir(tmp):
        return command("run", *args, f"run.dir={tmp / 'runs'}")


def mrbench(tmp: Path, *args: str, runs: Path | None = None) -> subprocess.CompletedProcess:
    """`mrbench run ARGS` in tmp (Hydra's outputs/ go there), trials into runs (tmp/runs)."""
    command = [sys.executable, "-m", "mrbench.cli", "run", *args, f"run.dir={runs or tmp / 'runs'}"]
    return subprocess.run(command, cwd=tmp, capture_output=True, text=True, check=False)


@pytest.fixture
def first_at() -> Iterator:
    """As `scene_at`, in the first world (`world=first`: the restart turns toward the road,
    a contact charges both robots), for the tests of its rules."""
    yield from _scenes(compose([*NOISE_OFF, "world=first"]))


@pytest.fixture(scope="session")
def cfg() -> DictConfig:
    """The default config (ring, paper robots) with actuation noise off."""
    return compose(NOISE_OFF)


def scene_builder(cfg: DictConfig) -> tuple[Callable[..., Scene], list[Scene]]:
    """A function that builds scenes of `cfg` placed at given poses, and the list of them
    (for closing)."""
    made: list[Scene] = []

    def build(poses: list[tuple[float, float, float]], agents: list[str] | None = None) -> Scene:
        names = agents or list(cfg.robots.agents)[: len(poses)]
        scene = Scene(Arena.from_config(cfg.arena), cfg.robots, cfg.camera, names)
        scene.place(np.array(poses, dtype=np.float64))
        made.append(scene)
        return scene

    return build, made


@pytest.fixture
def scene_at(cfg: DictConfig) -> Iterator:
    """Build a scene of the named agents placed at the given poses; closed after the test."""
    yield from _scenes(cfg)


def _scenes(cfg: DictConfig) -> Iterator:
    """`scene_builder`'s builder, and every scene it made closed afterwards."""
    build, made = scene_builder(cfg)
    yield build
    for scene in made:
        scene.close()


@pytest.fixture(scope="session")
def tiny_sweep(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """`mrbench run -m +experiment=tiny` (4 complete trials with traces), run once per test
    session in a folder of its own: that folder and the command's stdout. Tests must not
    change it. pytest-xdist's workers share one: the first builds it under a lock in
    their common temporary folder (the sweep takes both cores), the others read it."""
    shared = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        shared = shared.parent  # every worker's base folder sits in this one
    tmp = shared / "tiny-sweep"
    with open(shared / "tiny-sweep.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (tmp / "stdout.txt").is_file():
            tmp.mkdir(exist_ok=True)
            done = mrbench(tmp, "-m", *TINY)
            assert done.returncode == 0, done.stderr[-2000:]
            (tmp / "stdout.txt").write_text(done.stdout)
    return tmp, (tmp / "stdout.txt").read_text()


@pytest.fixture(scope="session")
def tiny_runs(tiny_sweep: tuple[Path, str]) -> Path:
    """The tiny sweep's run store (4 complete trials with traces); tests must not change it."""
    return tiny_sweep[0] / "runs"

"""Launching past one machine with Hydra's plugins (`make test-all` installs the extras)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from mrbench.store.runs import TrialFolder
from tests.conftest import TINY, mrbench

# Join the running head; the launcher sets an object-store size (only allowed for a head it
# starts) unless the key is there already, so it is given, as null.
RAY_HEAD = [
    "+hydra.launcher.ray.init.address=auto",
    "+hydra.launcher.ray.init.object_store_memory=null",
]


def _complete(runs: Path) -> list[Path]:
    folders = sorted(runs.glob("tiny/*/seed=*"))
    return [f for f in folders if TrialFolder(f).meta().get("status") == "complete"]


@pytest.mark.slow
def test_submitit_local_runs_a_sweep(tmp_path: Path) -> None:
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    result = mrbench(
        tmp_path,
        "-m",
        "seed=0,1",
        "curriculum=none",
        "hydra/launcher=submitit_local",
        "hydra.launcher.timeout_min=10",
        *TINY,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert len(_complete(tmp_path / "runs")) == 2


@pytest.mark.slow
def test_ray_runs_a_sweep_on_a_local_head(tmp_path: Path) -> None:
    pytest.importorskip("hydra_plugins.hydra_ray_launcher")
    ray = shutil.which("ray", path=str(Path(sys.executable).parent))
    assert ray, "the ray extra installs the `ray` command"
    # Ray >= 2.52 asks for a token on `ray start`; a head on loopback for one test needs none.
    os.environ["RAY_AUTH_MODE"] = "disabled"
    start = [ray, "start", "--head", "--num-cpus=2", "--include-dashboard=false"]
    subprocess.run([*start, "--disable-usage-stats"], check=True)
    try:
        result = mrbench(
            tmp_path, "-m", "seed=0,1", "curriculum=none", "hydra/launcher=ray", *RAY_HEAD, *TINY
        )
    finally:
        subprocess.run([ray, "stop", "--force"], check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    assert len(_complete(tmp_path / "runs")) == 2

"""`mrbench run` under input a hostile user types: one line, exit 2, nothing written, or a
trial marked for what happened to it; never a silent no-op or a silent retraining."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mrbench.store.runs import TrialFolder
from tests.conftest import TINY, mrbench


@pytest.mark.parametrize(
    ("override", "named"),
    [
        ("+foo=1", "foo: not a config key"),  # before: exit 0, a folder named after it
        ("robots.agents={}", "Hydra merges a dict into robots.agents"),  # before: no effect
        ("seed=-1", "seed=-1 is not allowed"),  # before: failed at run time
        ("seed=1e23", "seed=1e+23 is not allowed"),
        ("~agent.gamma", "agent.gamma: missing"),  # before: an omegaconf traceback
        ("~seed", "seed: missing"),
        ("train.steps=100000000000", "train.steps=100000000000 is not allowed: a size that fits"),
        ("agent.replay_capacity=10000000000", "agent.replay_capacity=10000000000"),
    ],
)
def test_bad_overrides_are_one_line_and_write_nothing(
    tmp_path: Path, override: str, named: str
) -> None:
    done = mrbench(tmp_path, *TINY, override)
    assert done.returncode == 2, done.stdout[-500:]
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], done.stderr
    assert not (tmp_path / "runs").exists()


def test_a_complete_trial_without_its_meta_is_not_trained_again(tmp_path: Path) -> None:
    assert mrbench(tmp_path, *TINY).returncode == 0
    (folder,) = (tmp_path / "runs" / "tiny").glob("*/seed=0")
    before = (folder / "eval.csv").read_bytes()
    (folder / "meta.json").unlink()
    done = mrbench(tmp_path, *TINY)
    assert done.returncode == 2 and "meta.json is missing" in done.stderr
    assert "run.fresh=true" in done.stderr
    assert (folder / "eval.csv").read_bytes() == before and not (folder / "meta.json").exists()


def test_an_error_before_the_loop_marks_the_trial_failed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from mrbench.job import execute
    from mrbench.trial import loop
    from tests.conftest import tiny

    def broken(cfg: object) -> None:
        raise MemoryError("no room for the schedule")

    monkeypatch.setattr(loop, "update_schedule", broken)
    cfg = tiny(f"run.dir={tmp_path / 'runs'}")
    result = execute(cfg, [])
    assert result["status"] == "failed" and "MemoryError" in result["error"]
    (folder,) = (tmp_path / "runs" / "tiny").glob("*/seed=0")
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["status"] == "failed" and "no room" in meta["error"]
    assert TrialFolder(folder).meta()["status"] == "failed"  # not "running", not resumable

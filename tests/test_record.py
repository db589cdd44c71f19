"""Recordings: written by every trial, readable by rerun, laid out by `mrbench view`."""

from __future__ import annotations

import subprocess
import sys
from collections import Counter
from pathlib import Path

import pandas as pd
import pytest
from rerun.chunk import RrdReader

from mrbench.view.record import rerun_command
from tests.conftest import TINY, mrbench


def rows_per_entity(path: Path) -> Counter:
    rows: Counter = Counter()
    for chunk in RrdReader(path).stream():
        rows[str(chunk.entity_path)] += chunk.num_rows
    return rows


@pytest.fixture(scope="module")
def trial(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("record")
    result = mrbench(tmp, *TINY, "run.record_every=5")
    assert result.returncode == 0, result.stderr[-2000:]
    (folder,) = (tmp / "runs" / "tiny").glob("*/seed=0")
    return folder


def test_the_recording_verifies_and_holds_the_tree(trial: Path) -> None:
    recording = trial / "recording.rrd"
    verify = subprocess.run(
        [rerun_command(), "rrd", "verify", str(recording)], capture_output=True, check=False
    )
    assert verify.returncode == 0, verify.stderr
    rows = rows_per_entity(recording)
    assert rows["/world/arena/walls"] == 1  # static, once
    for agent in ("slow", "fast_1", "fast_2"):
        # every 5th of 40 steps, and where the stage starts (step 0)
        assert rows[f"/world/robots/{agent}/camera"] == 40 // 5 + 1
        for part in ("body", "heading", "sensors"):
            assert rows[f"/world/robots/{agent}/{part}"] == 40 // 5 + 1
    assert rows["/metrics/wall"] == 4  # one per 10-step window
    evals = pd.read_csv(trial / "eval.csv")
    for k in (0, 1):  # 2 evaluations, both traced (first, middle, last)
        for j in (0, 1):
            steps = int(evals.query("eval == @k and run == @j")["steps"].iloc[0])
            assert rows[f"/eval/{k}/run_{j}/robots/slow/camera"] == steps + 1
    assert not (trial / "recording.parts").exists()


def test_view_save_writes_one_file_with_the_blueprint(trial: Path, tmp_path: Path) -> None:
    out = tmp_path / "view.rrd"
    proc = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "view", str(trial), "--save", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    reader = RrdReader(out)
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    verify = subprocess.run(
        [rerun_command(), "rrd", "verify", str(out)], capture_output=True, check=False
    )
    assert verify.returncode == 0


def test_view_of_a_folder_without_a_recording_is_a_clear_error(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "view", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and "not a trial folder" in proc.stderr
    # a trial folder run with run.record_every=0: said so, not "is it a trial folder?"
    (tmp_path / "config.yaml").write_text("robots: {agents: {slow: 0.5}}\n")
    (tmp_path / "meta.json").write_text('{"status": "complete"}')
    (tmp_path / ".lock").touch()  # it ran here (an archived copy has no lock file)
    (tmp_path / "overrides.yaml").write_text("- run.record_every=0\n")
    proc = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "view", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and "run.record_every=0" in proc.stderr


def test_the_layout_opens_on_the_training_timeline_with_a_test_run_tab(trial: Path) -> None:
    from mrbench.view.record import blueprint, longest_traced_run

    run = longest_traced_run(trial)
    assert run is not None and run.startswith("eval/")
    layout = blueprint(["slow", "fast_1", "fast_2"], run)
    assert layout.time_panel.timeline == "step"  # where the robots, cameras and plots are
    assert type(layout.root_container).__name__ == "Tabs"

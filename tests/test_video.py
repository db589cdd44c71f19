"""`mrbench video`: a traced test run as an mp4 whose frames match the trace."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from mrbench.view.traces import load_run
from mrbench.view.video import Painter


def _trial(runs: Path) -> Path:
    (folder,) = runs.glob("tiny/*curriculum=slow_first*/seed=0")
    return folder


def test_the_video_has_a_frame_per_traced_step_and_the_painters_size(
    tiny_runs: Path, tmp_path: Path
) -> None:
    folder = _trial(tiny_runs)
    out = tmp_path / "run.mp4"
    command = [sys.executable, "-m", "mrbench.cli", "video", str(folder), "-o", str(out)]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    test = load_run(folder)  # the defaults: the last traced evaluation, its longest run
    steps = np.load(folder / "trajectories" / f"eval-{test.evaluation:04d}.npz")["steps"]
    assert test.run == int(np.argmax(steps)) and len(test.poses) == steps.max() + 1
    video = cv2.VideoCapture(str(out))
    frames = int(video.get(cv2.CAP_PROP_FRAME_COUNT))
    size = (int(video.get(cv2.CAP_PROP_FRAME_WIDTH)), int(video.get(cv2.CAP_PROP_FRAME_HEIGHT)))
    assert frames == len(test.poses) and size == Painter(test).size
    assert f"{frames} frames" in done.stdout


def test_a_decoded_frame_shows_each_robot_where_the_trace_puts_it(
    tiny_runs: Path, tmp_path: Path
) -> None:
    folder = _trial(tiny_runs)
    test = load_run(folder, run=0)
    painter = Painter(test)
    from mrbench.view.video import write_video

    write_video(test, tmp_path / "run.mp4")
    video = cv2.VideoCapture(str(tmp_path / "run.mp4"))
    t = len(test.poses) // 2
    video.set(cv2.CAP_PROP_POS_FRAMES, t)
    ok, frame = video.read()
    assert ok
    for i, (x, y, yaw) in enumerate(test.poses[t]):
        # a point half a radius behind the centre: inside the body, clear of the heading line
        back = np.array([x, y]) - 0.5 * painter.radius * np.array([np.cos(yaw), np.sin(yaw)])
        col, row = np.round(painter.px(back)).astype(int)
        patch = frame[row - 1 : row + 2, col - 1 : col + 2].reshape(-1, 3).astype(float)
        assert np.abs(patch.mean(axis=0) - painter.colour(i)).max() < 40, test.agents[i]


def test_a_bad_evaluation_or_run_is_one_line_naming_the_option(tiny_runs: Path) -> None:
    folder = _trial(tiny_runs)
    for args, option in ((["--eval", "999"], "--eval 999"), (["--run", "50"], "--run 50")):
        command = [sys.executable, "-m", "mrbench.cli", "video", str(folder), *args]
        done = subprocess.run(command, capture_output=True, text=True, check=False)
        assert done.returncode == 2 and done.stderr.startswith(f"mrbench: error: {option}")
        assert len(done.stderr.strip().splitlines()) == 1


def test_a_folder_that_is_not_there_is_named_so(tmp_path: Path) -> None:
    # must catch: "no traced evaluation" for a path that does not exist at all
    from mrbench.config import ConfigError

    with pytest.raises(ConfigError, match="nope: no such folder"):
        load_run(tmp_path / "nope")

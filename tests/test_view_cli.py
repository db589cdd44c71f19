"""`mrbench view`'s refusals, one line each with what to do (the viewer itself: test_viewer)."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
from pathlib import Path


def _view(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "mrbench.cli", "view", *args]
    return subprocess.run(command, capture_output=True, text=True, env=env, check=False)


def _one_line(done: subprocess.CompletedProcess, said: str) -> None:
    assert done.returncode == 2, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and said in done.stderr, done.stderr


def _trial(runs: Path) -> Path:
    (folder,) = runs.glob("tiny/curriculum=none/seed=0")
    return folder


def test_without_a_display_it_says_to_use_web_or_save(tiny_runs: Path) -> None:
    """Fails where the native viewer is started anyway (winit's error, exit 1)."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    _one_line(_view(str(_trial(tiny_runs)), env=env), "add --web to serve the viewer")


def test_a_taken_port_is_named_before_any_url_is_printed(tiny_runs: Path) -> None:
    """Fails where the URL is printed first and rerun's "Address already in use" follows."""
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        done = _view(str(_trial(tiny_runs)), "--web", "--port", str(port))
    _one_line(done, f"--port={port}: the address 127.0.0.1:{port} is in use")
    assert "http://" not in done.stderr


def test_a_deleted_recording_is_not_called_an_empty_one(tiny_runs: Path, tmp_path: Path) -> None:
    """The trial recorded (record_every=10): its recording.rrd is gone, not "run.record_every=0"."""
    folder = tmp_path / "seed=0"
    shutil.copytree(_trial(tiny_runs), folder)
    (folder / "recording.rrd").unlink()
    _one_line(_view(str(folder)), "its recording.rrd is gone")

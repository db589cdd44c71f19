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


def test_a_port_a_viewer_left_a_moment_ago_is_free_and_a_listened_one_is_not() -> None:
    """The server side of a closed connection waits in TIME_WAIT on the port; rerun binds
    it regardless. Fails with a probe that does not reuse the address (a second
    `mrbench view --web` right after the first was refused)."""
    from mrbench.view.viewer import free

    with socket.socket() as server:
        server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        server.bind(("127.0.0.1", 0))
        server.listen()
        port = server.getsockname()[1]
        assert not free("127.0.0.1", port)
        client = socket.create_connection(("127.0.0.1", port))
        accepted, _ = server.accept()
        accepted.close()  # the server closes first: its side of the port waits in TIME_WAIT
        client.close()
    assert free("127.0.0.1", port)

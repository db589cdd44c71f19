"""`mrbench view`: a trial's recording in the rerun viewer, laid out for it, on this
machine's display, served to a browser, or merged with its layout into one .rrd.

Bad input raises ConfigError before rerun is imported, and a web viewer that stops by itself
ViewerError: one line each, which the CLI prints before it exits 2.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
from pathlib import Path
from urllib.parse import quote

import yaml

from mrbench.errors import ConfigError
from mrbench.store.runs import RECORDING, TrialFolder


class ViewerError(RuntimeError):
    """The web viewer stopped by itself; the message is one line with its last output."""


def _interrupted(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


def free(host: str, port: int) -> bool:
    """Whether a TCP server could listen on host:port now. The probe reuses the address,
    as servers do: a port whose last connections wait out TIME_WAIT (a viewer stopped a
    moment ago) is free, one with a listener is not."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((host, port))
        except OSError:
            return False
    return True


def why_no_recording(run_dir: Path) -> str:
    """Why a trial folder holds no recording.rrd, from what it does hold."""
    if (run_dir / "recording.parts").is_dir():
        if TrialFolder(run_dir).live():
            return "the trial is still running; its recording is put together when it completes"
        return (
            "the trial stopped before it finished, and its recording is put together when it "
            "completes (`mrbench run` with the same overrides resumes it)"
        )
    try:
        status = json.loads((run_dir / "meta.json").read_text()).get("status")
    except (OSError, ValueError):
        return "the trial has not started"
    if status != "complete":
        return f"the trial is {status}"
    if not (run_dir / ".lock").exists():  # trained elsewhere: `mrbench archive` copied it
        return (
            "an archived trial: the archive keeps no recording (`mrbench video` draws its "
            "traced test runs)"
        )
    overrides = run_dir / "overrides.yaml"
    given = yaml.safe_load(overrides.read_text()) if overrides.is_file() else []
    if any(str(o).replace(" ", "") == "run.record_every=0" for o in given or []):
        return "its run recorded nothing (run.record_every=0)"
    return (
        "the trial recorded, and its recording.rrd is gone (removed or not copied): "
        "`mrbench run` with the same overrides and run.fresh=true records it again"
    )


def _checked(run_dir: Path, port: int, web_port: int) -> tuple[Path, list[str]]:
    """The trial's recording and its robots, or a ConfigError saying what is wrong."""
    config = run_dir / "config.yaml"
    if not config.is_file():
        raise ConfigError(
            f"RUN_DIR {run_dir}: no config.yaml (not a trial folder of `mrbench run`)"
        )
    for name, value in (("--port", port), ("--web-port", web_port)):
        if not 1 <= value <= 65535:
            raise ConfigError(f"{name}={value} is not allowed: a TCP port in [1, 65535]")
    recording = run_dir / RECORDING
    if not recording.is_file():
        raise ConfigError(f"RUN_DIR {run_dir}: no {RECORDING}: {why_no_recording(run_dir)}")
    return recording, list(yaml.safe_load(config.read_text())["robots"]["agents"])


def show(run_dir: Path, web: bool, save: Path | None, host: str, port: int, web_port: int) -> int:
    """Open the trial's recording (`save`: write it and its layout to one .rrd instead);
    the viewer's exit code (0 when stopped by Ctrl-C or SIGTERM)."""
    recording, agents = _checked(run_dir, port, web_port)
    from mrbench.view.record import (  # rerun: only now
        disable_analytics,
        longest_traced_run,
        rerun_command,
        save_blueprint,
    )

    with tempfile.TemporaryDirectory() as tmp:
        layout = save_blueprint(Path(tmp) / "mrbench.rbl", agents, longest_traced_run(run_dir))
        if save is not None:
            if save.suffix != ".rrd":
                raise ConfigError(f"--save {save}: must end in .rrd")
            save.parent.mkdir(parents=True, exist_ok=True)
            command = [rerun_command(), "rrd", "merge", str(recording), str(layout)]
            subprocess.run([*command, "-o", str(save)], check=True, capture_output=True)
            print(save)
            return 0
        disable_analytics()
        if not web:
            if sys.platform == "linux" and not (
                os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
            ):
                raise ConfigError(
                    "no display (DISPLAY and WAYLAND_DISPLAY are unset): add --web to serve "
                    "the viewer to a browser, or --save FILE.rrd to open it elsewhere"
                )
            # loopback only: rerun's own default is every interface
            native = [rerun_command(), "--bind", "127.0.0.1", "--port", str(port)]
            return subprocess.run([*native, str(recording), str(layout)]).returncode
        for name, value in (("--port", port), ("--web-port", web_port)):
            if not free(host, value):
                raise ConfigError(
                    f"{name}={value}: the address {host}:{value} is in use (another viewer?); "
                    f"choose another with {name}"
                )
        command = [rerun_command(), "--web-viewer", "--bind", host, "--port", str(port)]
        command += ["--web-viewer-port", str(web_port), str(recording), str(layout)]
        return _serve(command, host, port, web_port, Path(tmp) / "rerun.log")


def _serve(command: list[str], host: str, port: int, web_port: int, log: Path) -> int:
    """Run the web viewer until it stops or is stopped, saying where to point a browser."""
    shown = "localhost" if host in ("127.0.0.1", "0.0.0.0", "::") else host
    source = quote(f"rerun+http://{shown}:{port}/proxy", safe="")
    print(
        f"mrbench: the recording is at http://{shown}:{web_port}/?url={source} "
        f"(listening on {host}; Ctrl-C stops it)",
        file=sys.stderr,
        flush=True,
    )
    with open(log, "w") as out:
        # its own process group: rerun's Python launcher starts the viewer as a child
        viewer = subprocess.Popen(command, stdout=out, stderr=out, start_new_session=True)
        signal.signal(signal.SIGTERM, _interrupted)  # stopped either way: the viewer too
        try:
            code = viewer.wait()
        except KeyboardInterrupt:
            os.killpg(viewer.pid, signal.SIGTERM)
            viewer.wait(timeout=30)
            return 0
    if code:
        tail = log.read_text().strip().splitlines()[-1:] or ["(no output)"]
        raise ViewerError(f"the rerun viewer stopped (exit {code}): {tail[0]}")
    return 0

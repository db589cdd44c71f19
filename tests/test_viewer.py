"""What a user sees in the viewer (slow): the native viewer's first frame rendered under
Xvfb (Debian's xvfb and mesa-vulkan-drivers, WGPU_BACKEND=vulkan), and the printed web
viewer URL answering on loopback."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from mrbench.store.runs import RECORDING
from mrbench.view.palette import robot_rgb
from mrbench.view.record import longest_traced_run, rerun_command, save_blueprint

pytestmark = pytest.mark.slow


def _trial(runs: Path) -> Path:
    (folder,) = runs.glob("tiny/*curriculum=none*/seed=0")
    return folder


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs Debian's xvfb")
def test_the_layouts_first_frame_draws_the_robots_and_their_cameras(
    tiny_runs: Path, tmp_path: Path
) -> None:
    import cv2

    folder = _trial(tiny_runs)
    layout = save_blueprint(tmp_path / "layout.rbl", ["slow", "fast_1", "fast_2"])
    assert longest_traced_run(folder) is not None
    shot = tmp_path / "shot.png"
    command = ["xvfb-run", "-a", "-s", "-screen 0 1400x900x24", rerun_command()]
    command += [str(folder / RECORDING), str(layout), "--window-size", "1400x900"]
    command += ["--screenshot-to", str(shot)]
    env = os.environ | {"WGPU_BACKEND": "vulkan"}
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0 and shot.is_file(), done.stderr[-2000:]
    image = cv2.imread(str(shot))[..., ::-1].astype(int)  # RGB
    width = image.shape[1]
    arena, side = image[:, : int(width * 0.66)], image[:, int(width * 0.66) :]
    for i in range(3):  # every robot's body is drawn in the arena view
        close = np.abs(arena - np.array(robot_rgb(i))).max(axis=2) < 30
        assert close.sum() > 50, f"robot {i} not drawn (see {shot}; rerun: {done.stderr[-500:]})"
    # the camera views show images: road pixels (255) fill part of the side column
    white = (side.min(axis=2) > 245).sum()
    assert white > 0.02 * side.shape[0] * side.shape[1], f"no camera images (see {shot})"


def test_view_web_prints_one_url_that_serves_the_viewer_on_loopback(tiny_runs: Path) -> None:
    folder = _trial(tiny_runs)
    command = [sys.executable, "-m", "mrbench.cli", "view", str(folder), "--web"]
    command += ["--port", "9886", "--web-port", "9096"]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stderr.readline()
        (url,) = re.findall(r"http://\S+", line)
        assert "?url=rerun%2Bhttp%3A%2F%2Flocalhost%3A9886%2Fproxy" in url
        deadline, page = time.monotonic() + 90, ""
        while time.monotonic() < deadline and not page:
            try:
                page = urllib.request.urlopen(url, timeout=5).read().decode()
            except OSError:
                time.sleep(1)
        assert "<html" in page.lower()
        listening = subprocess.run(["ss", "-ltn"], capture_output=True, text=True).stdout
        assert "127.0.0.1:9096" in listening and "0.0.0.0:9096" not in listening
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    # stopping mrbench stops rerun's servers too
    time.sleep(1)
    listening = subprocess.run(["ss", "-ltn"], capture_output=True, text=True).stdout
    assert ":9096" not in listening and ":9886" not in listening


@pytest.mark.skipif(shutil.which("chromedriver") is None, reason="needs Debian's chromium-driver")
def test_the_printed_url_loads_the_web_viewer_in_headless_chromium(
    tiny_runs: Path, tmp_path: Path
) -> None:
    """The printed URL opens the viewer with the recording drawn: each robot's colour
    covers its disc in the arena view. Chromium has no GPU here, and since version 144 it
    gives WebGL its software rasterizer (SwiftShader) only when asked
    (`--enable-unsafe-swiftshader`); without it the page stays on rerun's loading logo."""
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.common.by import By

    folder = _trial(tiny_runs)
    command = [sys.executable, "-m", "mrbench.cli", "view", str(folder), "--web"]
    command += ["--port", "9887", "--web-port", "9097"]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    options = webdriver.ChromeOptions()
    for flag in (
        "--headless",
        "--no-sandbox",
        "--enable-unsafe-swiftshader",
        "--use-angle=swiftshader",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'chromium'}",
        "--window-size=1400,900",
    ):
        options.add_argument(flag)
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    browser = None
    try:
        (url,) = re.findall(r"http://\S+", proc.stderr.readline())
        time.sleep(5)  # the servers come up
        service = webdriver.ChromeService(executable_path=shutil.which("chromedriver"))
        browser = webdriver.Chrome(options=options, service=service)
        browser.set_page_load_timeout(120)
        browser.get(url)
        shot, drawn = tmp_path / "web.png", {}
        deadline = time.monotonic() + 240  # measured: drawn 42 s after the page was asked for
        while time.monotonic() < deadline:
            time.sleep(5)
            if not browser.find_elements(By.TAG_NAME, "canvas"):
                continue
            browser.save_screenshot(str(shot))
            drawn = _colour_pixels(shot)
            if min(drawn.values()) >= 200:
                break
        assert drawn and min(drawn.values()) >= 200, f"robots not drawn: {drawn} ({shot})"
    finally:
        if browser is not None:
            browser.quit()
        proc.terminate()
        proc.wait(timeout=30)


def _colour_pixels(png: Path) -> dict[int, int]:
    """How many pixels of the screenshot show each robot's colour (within 10 per channel)."""
    import cv2

    image = cv2.imread(str(png))[:, :, ::-1].astype(np.int16)  # (H, W, 3) RGB
    return {i: int((np.abs(image - robot_rgb(i)).max(axis=-1) <= 10).sum()) for i in range(3)}


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs Debian's xvfb")
def test_the_native_viewer_listens_on_loopback_only(tiny_runs: Path) -> None:
    """rerun's native viewer binds its gRPC port to 0.0.0.0 unless told; `mrbench view`
    tells it 127.0.0.1."""
    command = ["xvfb-run", "-a", sys.executable, "-m", "mrbench.cli", "view"]
    command += [str(_trial(tiny_runs)), "--port", "9887"]
    env = os.environ | {"WGPU_BACKEND": "vulkan"}
    proc = subprocess.Popen(command, env=env, start_new_session=True)
    try:
        deadline, listening = time.monotonic() + 120, ""
        while time.monotonic() < deadline and ":9887" not in listening:
            time.sleep(1)
            listening = subprocess.run(["ss", "-ltn"], capture_output=True, text=True).stdout
        assert "127.0.0.1:9887" in listening and "0.0.0.0:9887" not in listening, listening
    finally:
        os.killpg(proc.pid, 15)
        proc.wait(timeout=30)

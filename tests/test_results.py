"""The committed paper trials (results/) rebuild the committed report byte for byte."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tests.test_archive import files

ROOT = Path(__file__).resolve().parent.parent


# slow: every committed report rebuilt (minutes); test_archive.py rebuilds a small archive's
# report byte for byte in the default run
@pytest.mark.slow
@pytest.mark.skipif(not (ROOT / "results" / "curriculum").is_dir(), reason="nothing archived")
def test_the_committed_report_is_rebuilt_from_the_archive(tmp_path: Path) -> None:
    command = [sys.executable, "-m", "mrbench.cli", "report", str(ROOT / "results")]
    done = subprocess.run(
        [*command, "--out", str(tmp_path)], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr[-2000:]
    experiments = sorted(p.name for p in (ROOT / "results").iterdir() if p.is_dir())
    assert "curriculum" in experiments  # the first world's paper experiment
    for name in experiments:  # and each later one (the screen of the world's readings, …)
        assert files(tmp_path / name) == files(ROOT / "reports" / name), name


def test_the_archive_holds_no_checkpoint_or_recording() -> None:
    found = [
        p
        for p in (ROOT / "results").rglob("*")
        if p.suffix == ".rrd" or (p.suffix == ".pt" and p.name != "final.pt")
    ]
    assert not found

"""Stamps the source's git commit into the built package (mrbench/BUILD_COMMIT), so a
trial run from an installed wheel records what code it ran (mrbench/store/runs.py)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent


def _git(*args: str) -> str:
    try:
        done = subprocess.run(["git", *args], cwd=HERE, capture_output=True, text=True)
    except OSError:  # no git on the build machine
        return ""
    return done.stdout.strip() if done.returncode == 0 else ""


class BuildPyWithCommit(build_py):
    def run(self) -> None:
        super().run()
        commit = _git("rev-parse", "HEAD")
        stamp = {"commit": commit or None, "dirty": bool(_git("status", "--porcelain"))}
        target = Path(self.build_lib) / "mrbench" / "BUILD_COMMIT"
        target.write_text(json.dumps(stamp if commit else {"commit": None, "dirty": None}))


setup(cmdclass={"build_py": BuildPyWithCommit})

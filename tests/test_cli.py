"""`mrbench` as a user types it: the arena picture, and bad input as one line with exit 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mrbench.bench.measure import CLI_COMMANDS, CLI_REFUSALS
from mrbench.cli import app

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_help_lists_every_command() -> None:
    result = CliRunner().invoke(app, ["--help"])
    assert result.exit_code == 0
    assert "arena" in result.output


@pytest.mark.parametrize("overrides", [[], ["arena=oval", "robots=equal"], ["arena=oval"]])
def test_arena_draws_every_option(tmp_path: Path, overrides: list[str]) -> None:
    out = tmp_path / "a.png"
    result = CliRunner().invoke(app, ["arena", "--out", str(out), *overrides])
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == PNG_MAGIC
    assert out.stat().st_size > 10_000


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["arena=hexagon"], "arena: unknown option 'hexagon'"),
        (["arena.island_width=1.9"], "arena.island_width"),
        (["arena.nope=1"], "arena.nope"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(
    tmp_path: Path, args: list[str], named: str
) -> None:
    out = tmp_path / "a.png"
    proc = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "arena", "--out", str(out), *args],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr
    assert not out.exists()


def test_help_refusals_and_ls_load_no_heavy_library(tmp_path: Path) -> None:
    """What answers at once must not import torch, the simulator, rerun or matplotlib
    (their import alone takes seconds); the bench times these same commands. One
    interpreter answers them in turn, and the first command that loads one is named."""
    code = (
        "import json, sys; from typer.testing import CliRunner; from mrbench.cli import app\n"
        "for args in json.loads(sys.argv[1]):\n"
        "    r = CliRunner().invoke(app, args)\n"
        "    print(json.dumps([args, r.exit_code, sorted(m for m in ('torch', 'pybullet', "
        "'rerun', 'matplotlib', 'cv2') if m in sys.modules)]))"
    )
    (tmp_path / "runs").mkdir()  # `ls` lists an empty store
    commands = [list(a) for a in CLI_COMMANDS]
    proc = subprocess.run(
        [sys.executable, "-c", code, json.dumps(commands)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    answers = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith("[[")]
    assert [args for args, _, _ in answers] == commands, proc.stderr[-2000:]
    for args, code_, heavy in answers:
        assert heavy == [], (args, heavy)
        assert code_ == (2 if tuple(args) in CLI_REFUSALS else 0), args
    assert [p.name for p in tmp_path.iterdir()] == ["runs"]  # nothing written

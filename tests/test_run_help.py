"""`mrbench run --help` fills in Hydra's help template itself (mrbench/run_help.py): the
same text as Hydra's own `app_help`, which it must never drift from."""

from __future__ import annotations

import subprocess
import sys

import pytest

from mrbench.run.help import run_help

HYDRAS_HELP = "import sys; from mrbench.run.app import main; sys.argv[0] = 'mrbench run'; main()"


def hydras_help(*args: str) -> str:
    """What `@hydra.main` prints for `--help`, through Hydra's own `app_help`."""
    done = subprocess.run(
        [sys.executable, "-c", HYDRAS_HELP, *args], capture_output=True, text=True, check=True
    )
    return done.stdout


@pytest.mark.parametrize(
    "args",
    [["--help"], ["arena=oval", "agent.gamma=0.9", "--help"], ["--help", "--resolve"]],
)
def test_run_help_is_hydras_own_text(args: list[str]) -> None:
    ours = run_help(args)
    assert ours is not None and ours + "\n" == hydras_help(*args)


def test_the_cli_prints_it_with_only_pickable_options() -> None:
    cli = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "run", "--help"], capture_output=True, text=True
    )
    assert cli.returncode == 0 and cli.stdout == f"{run_help(['--help'])}\n"
    assert "robots: equal, paper" in cli.stdout and "_body" not in cli.stdout


def test_a_template_that_lists_hydras_groups_is_left_to_hydra() -> None:
    args = ["hydra.help.template=groups: $APP_CONFIG_GROUPS", "--help"]
    assert run_help(args) is None
    cli = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "run", *args], capture_output=True, text=True
    )
    assert cli.returncode == 0 and cli.stdout == hydras_help(*args)
    assert "arena: oval, ring" in cli.stdout


def test_only_help_is_answered_here() -> None:
    assert run_help([]) is None and run_help(["--cfg", "job"]) is None
    assert run_help(["--hydra-help"]) is None


def test_a_sweeps_help_shows_its_first_job() -> None:
    text = run_help(["-m", "seed=3,1", "--help"])
    assert text is not None and "\nseed: 3\n" in text

"""The parts of Hydra that are not its public API, in one place: the argument parser
`@hydra.main` reads a command line with, its basic sweeper's expansion of a sweep into jobs,
and the help text of its flags. They are tested against hydra-core 1.3 (pyproject.toml pins
`<1.4`); a Hydra that moves them fails here, at import, not deep inside a run.
"""

from __future__ import annotations

import argparse
from typing import Any

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra._internal.hydra import Hydra
from hydra._internal.utils import get_args_parser


def args_parser() -> argparse.ArgumentParser:
    """The parser `@hydra.main` reads its command line with (its flags, then overrides)."""
    return get_args_parser()


def sweep_jobs(overrides: list[Any]) -> list[list[str]]:
    """Each job's override strings, as Hydra's basic sweeper expands parsed `overrides`
    (`OverridesParser.parse_overrides`) of a sweep (`a=1,2 b=x,y`: four jobs)."""
    (jobs,) = BasicSweeper.split_arguments(overrides, None)
    return jobs


def flags_help(parser: argparse.ArgumentParser) -> str:
    """The `== Flags ==` part of Hydra's help (its `FLAGS_HELP` template variable)."""
    return Hydra.format_args_help(parser)

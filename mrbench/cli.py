"""The `mrbench` command line: a typer app with one line of help per command."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from mrbench.config import ConfigError

app = typer.Typer(
    help="mrbench: three camera-driven DQN robots in a ring corridor, with and without curriculum.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def fail(message: str) -> typer.Exit:
    """Bad input: one line on stderr, exit code 2, no traceback."""
    typer.echo(f"mrbench: error: {message}", err=True)
    return typer.Exit(code=2)


@app.callback()
def main() -> None:
    """mrbench: three camera-driven DQN robots in a ring corridor, with and without curriculum."""


@app.command()
def arena(
    overrides: Annotated[
        list[str] | None, typer.Argument(help="Hydra overrides, e.g. arena=oval robots=equal")
    ] = None,
    out: Annotated[Path, typer.Option(help="picture to write (.png, .svg, .pdf)")] = Path(
        "reports/arena.png"
    ),
    seed: Annotated[int, typer.Option(help="seed of the start-point draw and jitter")] = 0,
) -> None:
    """Draw the world: arena, robots, sensor rays and each robot's camera image."""
    from mrbench.draw import draw_arena
    from mrbench.env import make_env

    try:
        env = make_env(overrides)
    except ConfigError as err:
        raise fail(str(err)) from None
    try:
        path = draw_arena(env, seed, out)
    except ValueError as err:  # matplotlib: an extension it cannot write
        raise fail(f"--out {out}: {err}") from None
    finally:
        env.close()
    typer.echo(str(path))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())

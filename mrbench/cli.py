"""The `mrbench` command line: a typer app with one line of help per command."""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path
from typing import Annotated

import typer

from mrbench.errors import ConfigError

app = typer.Typer(
    help="mrbench: three camera-driven DQN robots in a ring corridor, with and without curriculum.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},  # `run` passes -h to Hydra
)


def fail(message: str) -> typer.Exit:
    """Bad input: one line on stderr, exit code 2, no traceback."""
    typer.echo(f"mrbench: error: {message}", err=True)
    return typer.Exit(code=2)


@app.callback()
def main() -> None:
    """mrbench: three camera-driven DQN robots in a ring corridor, with and without curriculum."""


@app.command(
    context_settings={
        "allow_extra_args": True,
        "ignore_unknown_options": True,
        "help_option_names": [],
    },
    add_help_option=False,
)
def run(ctx: typer.Context) -> None:
    """Run trials with Hydra: `+experiment=paper_world` is the paper; any Hydra flag works."""
    from mrbench.run.precheck import check_args, hydra_order
    from mrbench.store.runs import ConfigMismatch

    args = list(ctx.args)
    try:
        check_args(args)
    except (ConfigError, ConfigMismatch) as err:
        raise fail(str(err)) from None
    from mrbench.run.help import run_help

    text = run_help(args)  # --help: Hydra's text without Hydra's listing of its own groups
    if text is not None:
        print(text)
        return
    from mrbench.run.app import main as hydra_main  # torch, the simulator: only to run trials
    from mrbench.run.stop import COMMAND_PID, stop_with_the_workers

    sys.argv = ["mrbench run", *hydra_order(args)]
    os.environ[COMMAND_PID] = str(os.getpid())  # a trial in another process is a worker's
    signal.signal(signal.SIGTERM, stop_with_the_workers)
    hydra_main()


@app.command(name="ls")
def list_runs(
    runs_dir: Annotated[Path, typer.Argument(help="the run store to list")] = Path("runs"),
) -> None:
    """List every trial under RUNS_DIR: status, steps, last evaluation, age."""
    from mrbench.run.progress import format_table
    from mrbench.store.runs import list_trials

    if not runs_dir.is_dir():
        raise fail(f"RUNS_DIR {runs_dir}: no such folder")
    rows = list_trials(runs_dir)
    if not rows:
        typer.echo(f"no trials under {runs_dir}")
        return
    header = ("trial", "status", "steps", "last eval (mean test steps)", "age")
    typer.echo(format_table(header, rows))


@app.command()
def report(
    runs_dirs: Annotated[
        list[Path] | None, typer.Argument(help="run stores or experiment folders (default: runs)")
    ] = None,
    out: Annotated[
        Path, typer.Option(help="where the report goes, one folder per experiment")
    ] = Path("reports"),
    set_: Annotated[
        list[str] | None,
        typer.Option(
            "--set", help="a report setting KEY=VALUE (conf/report/paper.yaml), e.g. alpha=0.1"
        ),
    ] = None,
) -> None:
    """Regenerate the paper's figures and a summary with statistics from run folders."""
    from mrbench.report.aggregate import ReportError, load

    if out.exists() and not out.is_dir():
        raise fail(f"--out {out}: a file, not a folder")
    from mrbench.report.settings import configure

    try:
        configure(set_ or [])
    except ConfigError as err:
        raise fail(str(err)) from None
    try:
        experiments = load(runs_dirs or [Path("runs")])
    except ReportError as err:
        raise fail(str(err)) from None
    from mrbench.report.build import report as write_report  # matplotlib: only now
    from mrbench.report.settings import settings

    for name, exp in sorted(experiments.items()):
        if not exp.conditions:
            typer.echo(f"{name}: no complete trial, skipped", err=True)
            continue
        first_world = experiments.get(settings().paper_experiments[0])  # a screen's baseline
        for path in write_report(exp, out / name, first_world, experiments):
            typer.echo(str(path))


@app.command(name="compare")
def compare_stores(
    mine: Annotated[Path, typer.Argument(help="your experiment's folder, e.g. runs/paper_world")],
    ref: Annotated[Path, typer.Argument(help="the reference, e.g. results/paper_world")],
    out: Annotated[
        Path | None,
        typer.Option(
            help="a folder for summary.md (the table, its rules) and Fig. 6 and 9 overlaid"
        ),
    ] = None,
    pair: Annotated[
        list[str] | None,
        typer.Option(
            help="MINE_CONDITION:REF_CONDITION: compare two conditions of other names, e.g. "
            "'curriculum=none,train.steps=40000:curriculum=none' (repeatable); by default "
            "by name, then by curriculum"
        ),
    ] = None,
    steps: Annotated[
        int | None,
        typer.Option(
            min=1,
            help="compare the first STEPS environment steps, leaving out trials short of "
            "them; by default the steps every trial of a pair covers",
        ),
    ] = None,
) -> None:
    """Does MINE agree with REF? One line per measure: agrees, differs or too few seeds to
    tell; exit code 1 where something differs. Reads the tables (and, for (b) in stores
    without a `passes` column, the traced poses); trials still running are compared on the
    steps they have."""
    from mrbench.report.compare import (
        DIFFERS,
        CompareError,
        compare,
        markdown,
        overlays,
        terminal,
    )

    for side, path in (("MINE", mine), ("REF", ref)):
        if not path.is_dir():
            raise fail(f"{side} {path}: no such folder")
    if out is not None and out.exists() and not out.is_dir():
        raise fail(f"--out {out}: a file, not a folder")
    explicit = {}
    for item in pair or []:
        m, colon, r = item.rpartition(":")
        if not colon or not m or not r or m in explicit:
            raise fail(
                f"--pair {item}: MINE_CONDITION:REF_CONDITION, once per MINE condition, "
                "e.g. --pair 'curriculum=none,train.steps=40000:curriculum=none'"
            )
        explicit[m] = r
    try:
        result = compare(mine, ref, explicit, steps)
    except CompareError as err:
        raise fail(str(err)) from None
    for line in terminal(result):
        typer.echo(line)
    if out is not None:
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise fail(f"--out {out}: cannot be made ({err.strerror})") from None
        (out / "summary.md").write_text("\n".join(markdown(result, mine, ref)))
        overlays(result, out)
        typer.echo(f"the table and its rules: {out / 'summary.md'}; figures: {out}/*.png")
    raise typer.Exit(1 if any(r.word == DIFFERS for r in result.rows) else 0)


@app.command(name="archive")
def archive_trials(
    runs_dir: Annotated[Path, typer.Argument(help="a run store or experiment folder")],
    dest: Annotated[Path, typer.Argument(help="the archive (committed), e.g. results")],
    replace: Annotated[
        bool, typer.Option(help="overwrite trials already archived with other contents")
    ] = False,
) -> None:
    """Copy each complete trial's small files (tables, config, meta, traces) into DEST."""
    from mrbench.store.archive import archive

    try:
        rows = archive(runs_dir, dest, replace)
    except ConfigError as err:
        raise fail(str(err)) from None
    for name, what in rows:
        typer.echo(f"{name}: {what}")


@app.command()
def retest(
    runs_dir: Annotated[Path, typer.Argument(help="a run store or experiment folder")],
    overrides: Annotated[
        list[str] | None,
        typer.Argument(help="test.* overrides, e.g. test.heading=counterclockwise"),
    ] = None,
    evals: Annotated[int, typer.Option(help="evaluations (of train.eval_runs test runs)")] = 10,
) -> None:
    """Test each complete trial's final networks again under OVERRIDES, into retest/."""
    from mrbench.retest import NetworksError, retest_config, trained_trials, write_retest
    from mrbench.retest import retest as run_retest

    overrides = overrides or []
    failed = []
    try:
        folders, without = trained_trials(runs_dir)
        for folder in folders:  # every refusal of an override before any file is written
            retest_config(folder, overrides)
        for folder in without:
            typer.echo(f"mrbench: skipped {folder}: no checkpoints/final.pt", err=True)
        for folder in folders:
            try:
                table = run_retest(folder, overrides, evals)
            except NetworksError as err:  # the others are retested all the same
                typer.echo(f"mrbench: error: {err}", err=True)
                failed.append(folder)
                continue
            path = write_retest(folder, overrides, table)
            mean = table["steps"].mean()
            typer.echo(f"{path}: {len(table)} test runs, mean {mean:.1f} steps")
    except ConfigError as err:
        raise fail(str(err)) from None
    if failed:
        typer.echo(f"mrbench: {len(failed)} of {len(folders)} trials not retested", err=True)
        raise typer.Exit(1)


@app.command()
def view(
    run_dir: Annotated[
        Path, typer.Argument(help="a trial folder (runs/<experiment>/<condition>/seed=<k>)")
    ],
    web: Annotated[
        bool, typer.Option(help="serve the web viewer (for a machine without a display)")
    ] = False,
    save: Annotated[
        Path | None, typer.Option(help="write recording and blueprint to one .rrd instead")
    ] = None,
    host: Annotated[
        str, typer.Option(help="--web: the address to listen on (0.0.0.0: the network too)")
    ] = "127.0.0.1",
    port: Annotated[
        int, typer.Option(help="the viewer's gRPC port (a viewer already on it shows the trial)")
    ] = 9876,
    web_port: Annotated[int, typer.Option(help="--web: the web viewer's (HTTP) port")] = 9090,
) -> None:
    """Open a trial's recording in the rerun viewer, laid out for it (analytics off)."""
    from mrbench.view.viewer import ViewerError, show

    try:
        code = show(run_dir, web, save, host, port, web_port)
    except (ConfigError, ViewerError) as err:
        raise fail(str(err)) from None
    if code:
        raise typer.Exit(code)


@app.command()
def video(
    run_dir: Annotated[Path, typer.Argument(help="a trial folder with trajectories/")],
    evaluation: Annotated[
        int | None, typer.Option("--eval", help="traced evaluation (default: the last)")
    ] = None,
    run: Annotated[
        int | None, typer.Option("--run", help="test run of it (default: the longest)")
    ] = None,
    out: Annotated[Path, typer.Option("-o", "--out", help="the .mp4 to write")] = Path(
        "test_run.mp4"
    ),
    still: Annotated[
        Path | None, typer.Option(help="also write the middle frame as this .png")
    ] = None,
) -> None:
    """Write a traced test run as an mp4: arena, robots, trails, cameras, collisions."""
    from mrbench.view.traces import load_run

    if out.suffix != ".mp4":
        raise fail(f"--out {out}: must end in .mp4")
    try:
        test = load_run(run_dir, evaluation, run)
        from mrbench.view.video import write_video  # OpenCV, the camera: only now

        frames = write_video(test, out, still)
    except ConfigError as err:
        raise fail(str(err)) from None
    typer.echo(f"{out}: evaluation {test.evaluation}, test run {test.run}, {frames} frames")


@app.command()
def bench(
    overrides: Annotated[
        list[str] | None,
        typer.Argument(help="Hydra overrides of the measured config, e.g. device=cuda"),
    ] = None,
    json_out: Annotated[
        Path | None, typer.Option("--json", help="also write the results as JSON")
    ] = None,
    steps: Annotated[int, typer.Option(help="steps of each short trial")] = 150,
    archive: Annotated[
        Path,
        typer.Option(help="archived trials (mrbench archive): their test-run lengths and times"),
    ] = Path("results"),
) -> None:
    """Measure update, acting, evaluation, camera, short trials; project the paper's cost."""
    import json

    from mrbench.config import compose

    try:
        compose(overrides or [])  # refused before torch and the simulator load
        from mrbench.bench.measure import bench as run_bench
        from mrbench.bench.table import table

        results = run_bench(steps, overrides or [], archive)
    except ConfigError as err:
        raise fail(str(err)) from None
    typer.echo(table(results))
    if json_out is not None:
        json_out.parent.mkdir(parents=True, exist_ok=True)
        json_out.write_text(json.dumps(results, indent=2, sort_keys=True) + "\n")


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
    from mrbench.config import compose

    try:
        cfg = compose(overrides or [])  # refused before torch, the simulator and matplotlib
        from mrbench.env.multi_robot import MultiRobotEnv
        from mrbench.view.draw import draw_arena

        env = MultiRobotEnv(cfg)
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

"""One experiment's report folder, whole or not at all: its figures, the video of its
longest late test run and its documents, written into a temporary folder beside it and then
moved in."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Final

from mrbench.machine.procs import alive
from mrbench.report import confirm, figures, fresh_seeds, summary, worlds
from mrbench.report.aggregate import Experiment
from mrbench.report.settings import settings


def _clear_stopped(out: Path) -> None:
    """Remove the temporary folders of reports into `out` that were stopped half way (their
    process is gone); a report still running keeps its own."""
    for left in out.parent.glob(f".{out.name}.*.tmp"):
        pid = left.name[len(out.name) + 2 :].split(".")[0]
        if left.is_dir() and pid.isdigit() and not alive(int(pid)):
            shutil.rmtree(left, ignore_errors=True)


def _video(exp: Experiment, out: Path) -> dict[str, str]:
    """The longest late test run as longest_test_run.mp4 (mrbench video), and where from."""
    from mrbench.view.traces import load_run
    from mrbench.view.video import write_video

    longest = figures.pick_runs(exp)[2]
    if longest is None:
        return {}
    trial, k, j = longest[:3]
    write_video(
        load_run(trial.path, k, j), out / "longest_test_run.mp4", out / "longest_test_run.png"
    )
    return {
        "video of the longest late test run ([longest_test_run.mp4](longest_test_run.mp4))": (
            f"{trial.name}, evaluation {k}, test run {j}; "
            f"`mrbench video RUNS_DIR/{trial.name} --eval {k} --run {j}`"
        )
    }


# the names of the files a report writes (fig6_collisions.png, .svg, .csv, …); any other
# file in its folder is the user's and stays
OWN_STEMS: Final = frozenset(
    (
        "fig6_collisions",
        "fig9_curriculum",
        "overtakes",
        "trajectory",
        "longest_test_run",
        "worlds",
        "summary",
        "plan_tests",
        fresh_seeds.NAME,
        "fig6_compare",
        "fig9_compare",
    )
)


def _draw_and_write(
    exp: Experiment,
    tmp: Path,
    first_world: Experiment | None,
    others: dict[str, Experiment] | None,
) -> None:
    """The figures and summary.md of one experiment into `tmp`."""
    without = exp.without_curriculum()
    if without is not None:
        figures.fig6(exp, without, tmp)
    figures.fig9(exp, tmp)
    over = figures.overtakes(exp, tmp)
    chosen = figures.trajectories(exp, tmp)
    chosen |= _video(exp, tmp)
    if beside := worlds.beside(exp, others or {}):
        worlds.figure(beside, tmp)
    summary.write(exp, tmp, over, chosen, first_world, others)


def report(
    exp: Experiment,
    out: Path,
    first_world: Experiment | None = None,
    others: dict[str, Experiment] | None = None,
) -> list[Path]:
    """Every file of one experiment's report into `out`, whole or not at all: written into
    a temporary folder beside it, then moved in; `first_world`, the first paper
    experiment's trials, is the baseline a screen of the world's readings is set against;
    `others`, every experiment loaded, where the paper's comparison in another world is
    looked up."""
    out.parent.mkdir(parents=True, exist_ok=True)
    _clear_stopped(out)
    tmp = Path(
        tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.{os.getpid()}.", suffix=".tmp")
    )
    try:
        planned = exp.name == confirm.plan().experiment
        done, total = confirm.complete(exp) if planned else (0, 0)
        if planned and done < total:  # the plan's stopping rule: no look at its seeds before
            summary.waiting(exp, tmp, done, total)
        else:
            _draw_and_write(exp, tmp, first_world, others)
        if planned or exp.name in settings().paper_experiments:
            confirm.write(exp, tmp)
        if planned:
            fresh_seeds.write(exp, others or {}, tmp)
        out.mkdir(exist_ok=True)
        made = {path.name for path in tmp.iterdir()}
        for path in out.iterdir():  # an earlier report's figure this one no longer draws
            if path.is_file() and path.stem in OWN_STEMS and path.name not in made:
                path.unlink()
        for path in sorted(tmp.iterdir()):
            os.replace(path, out / path.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return sorted(out.iterdir())

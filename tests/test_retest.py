"""`mrbench retest`: a finished trial's final networks tested again, under its own test
protocol (which reproduces its last evaluation) or a changed one."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

from mrbench.errors import ConfigError
from mrbench.retest import retest, retest_config
from mrbench.store.runs import retest_name
from tests.conftest import command as cli


@pytest.fixture
def store(tiny_runs: Path, tmp_path: Path) -> Path:
    """A copy of the tiny sweep's run store (retest writes into its trial folders)."""
    shutil.copytree(tiny_runs, tmp_path / "runs")
    return tmp_path / "runs"


def test_a_retest_as_run_reproduces_the_last_evaluation(tiny_runs: Path) -> None:
    """The final networks are the last evaluation's and test run j of evaluation k draws
    from (k, j) alone, so retesting evaluation k = last gives its rows back exactly."""
    for condition in ("none", "slow_first"):
        folder = tiny_runs / "tiny" / f"curriculum={condition}" / "seed=0"
        evals = pd.read_csv(folder / "eval.csv")
        last = int(evals["eval"].max())
        table = retest(folder, [], last + 1)
        assert sorted(table["eval"].unique()) == list(range(last + 1))
        mine = table[table["eval"] == last].reset_index(drop=True)
        theirs = evals[evals["eval"] == last].reset_index(drop=True)[mine.columns]
        theirs = theirs.astype({"ended_by": object, "partner": object})  # all-empty: float
        theirs = theirs.fillna({"ended_by": "", "partner": ""})  # a CSV's "" reads as NaN
        pd.testing.assert_frame_equal(mine, theirs, check_dtype=False)


def test_counterclockwise_retests_drive_against_s(store: Path) -> None:
    done = cli("retest", store, "test.heading=counterclockwise", "--evals", "1")
    assert done.returncode == 0, done.stderr
    tables = sorted(store.rglob("retest/test.heading=counterclockwise.csv"))
    assert len(tables) == 4 and done.stdout.count("test runs, mean") == 4
    for path in tables:
        table = pd.read_csv(path)
        distances = table.filter(like="distance_")
        assert len(table) == 2 and (distances.to_numpy() < 0).all()  # 2 runs, all backwards
    # the archive keeps the retests and the final networks, no other checkpoint
    assert cli("archive", store, store.parent / "results").returncode == 0
    kept = sorted((store.parent / "results").rglob("retest/*.csv"))
    assert [p.relative_to(store.parent / "results") for p in kept] == [
        p.relative_to(store) for p in tables
    ]
    networks = list((store.parent / "results").rglob("*.pt"))
    assert len(networks) == 4 and {p.name for p in networks} == {"final.pt"}


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["test.heading=up"], "test.heading='up' is not allowed"),
        (["agent.gamma=0.5"], "only test.KEY=VALUE"),
        (["test.max_steps=0"], "test.max_steps"),
        (["--evals", "0"], "--evals=0 is not allowed"),
    ],
)
def test_bad_retests_are_refused_before_anything_is_written(
    store: Path, args: list[str], named: str
) -> None:
    done = cli("retest", store, *args)
    assert done.returncode == 2 and named in done.stderr
    assert "Traceback" not in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert not list(store.rglob("retest"))


def test_a_store_without_networks_is_refused(tiny_runs: Path, tmp_path: Path) -> None:
    archived = cli("archive", tiny_runs, tmp_path / "results")
    assert archived.returncode == 0, archived.stderr
    for networks in (tmp_path / "results").rglob("final.pt"):
        networks.unlink()  # as in the first world's archive, which predates them
    for where, named in (
        (tmp_path / "results", "checkpoints/final.pt"),
        (tmp_path / "no", "no such"),
    ):
        done = cli("retest", where)
        assert done.returncode == 2 and named in done.stderr, done.stderr
    folder = tiny_runs / "tiny" / "curriculum=none" / "seed=0"
    with pytest.raises(ConfigError, match=r"only test\.KEY=VALUE"):
        retest_config(folder, ["test.nope=1"])


def test_retest_names() -> None:
    assert retest_name([]) == "as-run"
    assert retest_name(["test.max_steps=9", "test.heading=counterclockwise"]) == (
        "test.heading=counterclockwise,test.max_steps=9"
    )


def test_the_report_pairs_each_trial_on_the_evaluations_both_retests_ran(store: Path) -> None:
    """`pair` compares as run and the retest over their shared evaluations only, and the
    summary gets the section once a trial has both."""
    from mrbench.report.aggregate import load
    from mrbench.report.retests import pair
    from mrbench.report.summary import _retest_section

    folder = store / "tiny" / "curriculum=none" / "seed=0"
    assert cli("retest", folder, "--evals", "2").returncode == 0
    assert cli("retest", folder, "test.heading=counterclockwise", "--evals", "1").returncode == 0
    exp = load([store])["tiny"]
    trial = next(t for t in exp.conditions["curriculum=none"].trials if t.seed == 0)
    base, other = trial.retests["as-run"], trial.retests["test.heading=counterclockwise"]
    assert sorted(base["eval"].unique()) == [0, 1] and list(other["eval"].unique()) == [0]
    assert pair(trial, "test.heading=counterclockwise") == (
        base.loc[base["eval"] == 0, "steps"].mean(),
        other["steps"].mean(),
    )
    assert pair(trial, "test.max_steps=9") is None
    section = "\n".join(_retest_section(exp))
    assert "### The final networks tested again (`mrbench retest`)" in section
    assert "Per trial, `as run → test.heading=counterclockwise`" in section


def test_matched_takes_the_heading_each_trial_drove_at_the_end_of_training() -> None:
    """A trial whose robots all drove against s late in training is scored counterclockwise;
    one that drove along s, or mixed, as run."""
    from mrbench.report.aggregate import Condition, Experiment, TrialData
    from mrbench.report.retests import HEADING, matched

    def trial(seed: int, slow: float, fast: float, as_run: float, ccw: float) -> TrialData:
        train = pd.DataFrame({"progress_slow": [slow] * 6, "progress_fast": [fast] * 6})
        retests = {
            "as-run": pd.DataFrame({"eval": [0, 0, 1], "steps": [as_run, as_run, 0.0]}),
            HEADING: pd.DataFrame({"eval": [0, 0], "steps": [ccw, ccw]}),  # eval 1 not run
        }
        config = {"robots": {"agents": {"slow": 0.5, "fast": 1.0}}}
        return TrialData(Path(), "e", "c", seed, {}, config, train, pd.DataFrame(), retests)

    trials = [
        trial(0, -0.01, -0.02, 80, 300),
        trial(1, 0.01, 0.02, 250, 60),
        trial(2, 0.01, -0.02, 90, 70),
    ]
    exp = Experiment("e", {"c": Condition("c", trials)})
    assert matched(exp) == {"c": {0: 300.0, 1: 250.0, 2: 90.0}}


def test_bad_networks_name_their_trial_and_the_others_are_retested(store: Path) -> None:
    """A truncated, a foreign (another trial's config: other robots) and a garbage
    final.pt each get one line naming the trial; a missing one is said to be skipped; the
    fourth trial is retested, and the command exits 1. Fails on a plain torch.load (a
    traceback, and no trial retested)."""
    import torch

    folders = sorted(store.glob("tiny/*/seed=*"))
    assert len(folders) == 4
    truncated, foreign, garbage, good = (f / "checkpoints" / "final.pt" for f in folders)
    truncated.write_bytes(truncated.read_bytes()[:100])
    torch.save({"someone": {"weight": torch.zeros(2)}}, foreign)
    garbage.write_bytes(b"not a checkpoint at all")
    done = cli("retest", store, "--evals", "1")
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr[-2000:]
    for path in (truncated, foreign, garbage):
        assert f"{path.parent.parent}: checkpoints/final.pt is not this trial's" in done.stderr
    assert "3 of 4 trials not retested" in done.stderr
    assert [p.name for p in (good.parent.parent / "retest").glob("*.csv")] == ["as-run.csv"]
    good.unlink()
    again = cli("retest", store, "--evals", "1")
    assert f"skipped {good.parent.parent}: no checkpoints/final.pt" in again.stderr


def test_a_committed_archive_is_not_retested_in_place() -> None:
    """retest writes retest/ into each trial folder: into results/ that would change the
    committed archive. Fails if the committed trials are retested (minutes, and files)."""
    archive = Path(__file__).resolve().parent.parent / "results" / "paper_world"
    if not archive.is_dir():
        pytest.skip("nothing archived")
    done = cli("retest", archive)
    assert done.returncode == 2 and "is committed to git (an archive)" in done.stderr
    assert "mrbench archive" in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert not list(archive.glob("*/seed=*/retest/as-run.csv"))

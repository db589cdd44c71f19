"""`mrbench run` as users type it: experiments, the run store, resume, locks, bad input."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from rerun.chunk import RrdReader

from mrbench.config import compose, group_options
from mrbench.run.precheck import expand
from mrbench.store.runs import TrialFolder
from tests.conftest import TINY, mrbench, refused, tiny


def csvs(folder: Path) -> tuple[bytes, bytes]:
    return (folder / "train.csv").read_bytes(), (folder / "eval.csv").read_bytes()


@pytest.mark.parametrize("experiment", group_options("experiment"))
def test_every_experiment_composes_for_each_of_its_jobs(experiment: str) -> None:
    jobs = expand([f"+experiment={experiment}"], multirun=True)  # tiny sweeps only with -m
    # seeds × conditions, and the folder the trials go to
    paper = {"none", "slow_first"}
    expected = {
        "curriculum": (20, paper, "curriculum"),
        "variants": (10, {"slow_first_best", "slow_first_eps"}, "curriculum"),
        "paper_world": (20, paper, "paper_world"),
        "screen": (15, {"none"}, "screen"),  # 5 seeds × 3 readings of the world
        "budget": (10, {"none"}, "paper_world"),  # beside the paper's conditions
        "confirm_none": (10, {"none"}, "confirm"),  # the plan's seeds 10-19
        "confirm_curriculum": (10, {"slow_first"}, "confirm"),
        "selfcheck": (4, paper, "paper_world"),  # the first steps of the paper's trials
    }.get(experiment, (4, paper, experiment))
    # every job (a condition's later seeds are copies of its first: test_config.py)
    conditions, folders = set(), set()
    for job in jobs:
        cfg = compose(job)
        folders.add(cfg.run.experiment)
        conditions.add(cfg.curriculum.name)
        assert [o for o in job if o.startswith("seed=")] == [f"seed={cfg.seed}"]
    assert (len(jobs), conditions, folders) == (expected[0], expected[1], {expected[2]})


def test_the_paper_experiment_is_the_papers_sizes() -> None:
    cfg = compose(["+experiment=curriculum", "seed=3", "curriculum=slow_first"])
    assert cfg.train.steps == 30_000 and cfg.agent.replay_capacity == 100_000
    assert [s.steps for s in cfg.curriculum.stages][:2] == [10_000, 6_000]


def test_a_sweep_runs_every_trial(tiny_sweep: tuple[Path, str], tmp_path: Path) -> None:
    store, stdout = tiny_sweep[0] / "runs", tiny_sweep[1]  # `mrbench run -m +experiment=tiny`
    folders = sorted((store / "tiny").glob("*/seed=*"))
    assert len(folders) == 4
    for folder in folders:
        meta = TrialFolder(folder).meta()
        assert meta["status"] == "complete" and meta["steps_done"] == meta["steps_total"]
        assert {p.name for p in folder.iterdir()} >= {
            "config.yaml",
            "overrides.yaml",
            "meta.json",
            "train.csv",
            "eval.csv",
            "checkpoints",
        }
        assert [p.name for p in (folder / "checkpoints").iterdir()] == ["final.pt"]
    assert stdout.count("complete") == 4


@pytest.mark.slow  # a second sweep; one complete trial's skip is tested in-process below
def test_a_second_run_of_a_sweep_trains_nothing(
    tiny_sweep: tuple[Path, str], tmp_path: Path
) -> None:
    store = tiny_sweep[0] / "runs"
    folders = sorted((store / "tiny").glob("*/seed=*"))
    before = {f: csvs(f) for f in folders}
    second = mrbench(tmp_path, "-m", *TINY, runs=store)
    assert second.returncode == 0 and second.stdout.count("skipped") == 4
    assert {f: csvs(f) for f in folders} == before


@pytest.mark.slow  # 3 trials; test_trial.py resumes in-process by default
def test_a_killed_trial_resumes_bit_identically(tmp_path: Path) -> None:
    args = [*TINY, "train.steps=160", "curriculum=slow_first", "curriculum.scale=0.003"]
    whole = mrbench(tmp_path, *args, runs=tmp_path / "whole")
    assert whole.returncode == 0, whole.stderr[-2000:]
    (reference,) = (tmp_path / "whole" / "tiny").glob("*/seed=0")

    runs = tmp_path / "killed"
    command = [sys.executable, "-m", "mrbench.cli", "run", *args, f"run.dir={runs}"]
    proc = subprocess.Popen(
        command, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not list(
        runs.glob("tiny/*/seed=0/checkpoints/ckpt-*0050.pt")
    ):
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    (folder,) = runs.glob("tiny/*/seed=0")
    assert TrialFolder(folder).meta()["status"] == "running"  # killed mid-run
    listed = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "ls", str(runs)], capture_output=True, text=True
    )
    step = TrialFolder(folder).resume_step()
    assert step >= 50 and f"interrupted (resumes at step {step:,})" in listed.stdout
    resumed = mrbench(tmp_path, *args, runs=runs)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    meta = TrialFolder(folder).meta()
    assert meta["status"] == "complete" and meta["resumed"]
    assert csvs(folder) == csvs(reference)
    # The recording, too, is the uninterrupted one's, not two halves.
    assert recording_content(folder / "recording.rrd") == recording_content(
        reference / "recording.rrd"
    )


def recording_content(path: Path) -> dict[str, list[str]]:
    """Every logged row per entity, without row ids and wall-clock times (chunking is timing)."""
    rows: dict[str, list[str]] = {}
    for chunk in RrdReader(path).stream():
        batch = chunk.to_record_batch()
        keep = [n for n in batch.schema.names if n not in ("rerun.controls.RowId", "log_time")]
        for row in batch.select(keep).to_pylist():
            rows.setdefault(str(chunk.entity_path), []).append(
                json.dumps(row, sort_keys=True, default=str)
            )
    return {entity: sorted(values) for entity, values in rows.items()}


def test_a_corrupt_checkpoint_falls_back_to_the_one_before(tmp_path: Path) -> None:
    folder = TrialFolder(tmp_path / "trial")
    folder.save_checkpoint({"env_step": 10}, 10)
    newest = folder.save_checkpoint({"env_step": 20}, 20)
    newest.write_bytes(newest.read_bytes()[:50])  # truncated
    warnings: list[str] = []
    assert folder.load_checkpoint(warn=warnings.append)["env_step"] == 10
    assert str(newest) in warnings[0]


def test_a_locked_folder_is_reported_busy_and_left_alone(tmp_path: Path) -> None:
    cfg = tiny(f"run.dir={tmp_path / 'runs'}")
    from mrbench.store.runs import trial_dir

    folder = TrialFolder(trial_dir(cfg, TINY))
    with folder.lock():
        result = mrbench(tmp_path, *TINY)
    assert result.returncode == 3  # a trial that could not run is not a success
    assert "busy" in result.stdout
    assert {p.name for p in folder.path.iterdir()} == {".lock"}


@pytest.fixture
def store(tiny_runs: Path, tmp_path: Path) -> Path:
    """A copy of the tiny sweep's run store in tmp_path/runs, where `mrbench run` of TINY
    (seed 0, no curriculum) finds its trial complete."""
    shutil.copytree(tiny_runs, tmp_path / "runs")
    return tmp_path / "runs"


def test_a_folder_of_another_config_is_refused(store: Path, tmp_path: Path) -> None:
    (folder,) = (store / "tiny").glob("curriculum=none/seed=0")
    stored = folder / "config.yaml"
    stored.write_text(stored.read_text().replace("gamma: 0.95", "gamma: 0.9"))
    before = csvs(folder)
    result = mrbench(tmp_path, *TINY)
    assert result.returncode == 2
    (line,) = result.stderr.strip().splitlines()
    assert "agent.gamma" in line and "run.fresh=true" in line
    assert csvs(folder) == before
    from mrbench.run.job import execute

    again = execute(tiny("run.fresh=true", f"run.dir={store}"), [])  # the way out it names
    assert again["status"] == "complete" and "gamma: 0.95" in stored.read_text()
    assert csvs(folder) == before  # the same trial again: same seed, same config


def test_a_trial_stored_before_the_variant_keys_still_resumes_and_pools(
    store: Path, tmp_path: Path
) -> None:
    """Seeds 0–4 of the paper experiment were stored before curriculum.hand_over and each
    stage's restart_epsilon existed: their defaults keep what those trials computed."""
    from mrbench.report.aggregate import load

    for stored in (store / "tiny").glob("curriculum=*/seed=0/config.yaml"):
        lines = stored.read_text().splitlines(keepends=True)
        old = [x for x in lines if "hand_over:" not in x and "restart_epsilon:" not in x]
        assert len(old) < len(lines)
        stored.write_text("".join(old))
    from mrbench.run.job import execute

    before = csvs(store / "tiny" / "curriculum=none" / "seed=0")
    result = execute(tiny(f"run.dir={store}"), [])  # seed 0, no curriculum: complete
    assert result["status"] == "skipped", result
    assert csvs(store / "tiny" / "curriculum=none" / "seed=0") == before
    (experiment,) = load([store]).values()
    assert all(len(c.trials) == 2 for c in experiment.conditions.values())  # seeds 0 and 1
    assert not experiment.excluded


def test_a_trial_whose_network_does_not_fit_fails_as_a_result_not_an_exception(
    tmp_path: Path,
) -> None:
    """The fast half of the failing sweep below: a trial's own failure comes back as its
    result, so the sweep's next job runs. Fails where the error escapes `execute`."""
    from mrbench.run.job import execute

    cfg = tiny("agent.network.kernel=30", f"run.dir={tmp_path / 'runs'}")
    result = execute(cfg, ["agent.network.kernel=30"])
    assert result["status"] == "failed" and result["error"]
    (folder,) = (tmp_path / "runs" / "tiny").glob("*/seed=0")
    assert TrialFolder(folder).meta()["status"] == "failed"


@pytest.mark.slow
def test_a_failing_trial_does_not_stop_the_sweep(tmp_path: Path) -> None:
    # a 30 × 30 kernel does not fit a 27 × 48 image: that trial fails as it builds its network
    result = mrbench(
        tmp_path, "-m", "agent.network.kernel=8,30", *TINY, "seed=0", "curriculum=none"
    )
    assert result.returncode == 1
    # the table keys trials whose names are long (here, under pytest's tmp folder) as #k
    # and spells them out below it: read each trial's status through its key
    keyed = [line.split() for line in result.stdout.splitlines() if line.startswith("#")]
    rows, legend = keyed[: len(keyed) // 2], keyed[len(keyed) // 2 :]  # the table, then names
    names = {key: name for key, name in legend}
    status = {names[row[0]]: row[1] for row in rows}
    assert [v for k, v in status.items() if "kernel=30" in k] == ["failed"]
    assert [v for k, v in status.items() if "kernel=8" in k] == ["complete"]
    (failed,) = (tmp_path / "runs" / "tiny").glob("*kernel=30*/seed=0")
    meta = TrialFolder(failed).meta()
    assert meta["status"] == "failed" and meta["error"]


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["arena=hexagon"], "arena: unknown option 'hexagon'"),
        (["agent.nope=1"], "agent.nope"),
        (["agent.gamma=1.5"], "agent.gamma"),
        (["reward.profit_sharing.beta=-0.1"], "reward.profit_sharing.beta"),
        (["train.steps=0"], "train.steps"),
        (["seed=1.5"], "seed"),
        (["robots=equal", "curriculum=slow_first"], "unknown robot 'slow'"),
        (["-m", "seed=0,1", "agent.gamma=2"], "agent.gamma"),
        (["+experiment=paper"], "experiment: unknown option 'paper'"),
        (["agent.replay_capacity=3"], "agent.replay_capacity=3"),  # below batch_size=4
        (["--cfgg", "job"], "unknown option --cfgg"),
        (["curriculum=slow_first", "curriculum.scale=-1"], "curriculum.scale=-1"),
        *([] if torch.cuda.is_available() else [(["device=cuda"], "device='cuda'")]),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_under_runs(
    tmp_path: Path, args: list[str], named: str
) -> None:
    result = refused(tmp_path, *TINY, *args)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], result.stderr
    assert not (tmp_path / "runs").exists() and not (tmp_path / "outputs").exists()


@pytest.mark.slow  # 3 trials; test_trial.py checks same seed → same tables in-process
def test_same_seed_same_metrics_across_launchers_and_a_reused_worker(tmp_path: Path) -> None:
    # joblib with one worker runs both seeds in the same process, one after the other.
    joblib = mrbench(
        tmp_path,
        "-m",
        "seed=3,4",
        "curriculum=none",
        "hydra.launcher.n_jobs=1",
        *TINY,
        runs=tmp_path / "j",
    )
    basic = mrbench(tmp_path, "seed=4", "hydra/launcher=basic", *TINY, runs=tmp_path / "b")
    assert joblib.returncode == 0 and basic.returncode == 0, joblib.stderr[-2000:]
    (a,) = (tmp_path / "j" / "tiny").glob("*/seed=4")
    (b,) = (tmp_path / "b" / "tiny").glob("*/seed=4")
    assert csvs(a) == csvs(b)


def _start_and_wait_for_a_checkpoint(tmp_path: Path, runs: Path) -> subprocess.Popen:
    # long enough never to finish before the test signals it: 400 steps once ran to the end
    # first (≈ 30 steps/s on an idle core, 13 s after the first checkpoint)
    args = [*TINY, "train.steps=20000"]
    command = [sys.executable, "-m", "mrbench.cli", "run", *args, f"run.dir={runs}"]
    proc = subprocess.Popen(
        command, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not list(runs.glob("tiny/*/seed=0/checkpoints/ckpt-*")):
        time.sleep(0.02)
    return proc


def test_sigterm_marks_the_trial_interrupted_and_ls_tells_live_from_dead(tmp_path: Path) -> None:
    runs = tmp_path / "runs"
    proc = _start_and_wait_for_a_checkpoint(tmp_path, runs)
    (folder,) = runs.glob("tiny/*/seed=0")
    ls = [sys.executable, "-m", "mrbench.cli", "ls", str(runs)]
    try:
        live = subprocess.run(ls, capture_output=True, text=True).stdout
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=60) != 0
    finally:
        proc.kill()
    assert "running" in live and "interrupted" not in live  # its lock was held
    assert TrialFolder(folder).meta()["status"] == "interrupted"
    dead = subprocess.run(ls, capture_output=True, text=True).stdout
    assert f"interrupted (resumes at step {TrialFolder(folder).resume_step():,})" in dead


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _checkpointed(runs: Path) -> set[Path]:
    """The trial folders that have written a checkpoint."""
    return {p.parent.parent for p in runs.glob("tiny/*/*/checkpoints/ckpt-*")}


@pytest.mark.slow  # a sweep's workers; one trial's SIGTERM is tested below by default
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads processes from /proc")
def test_sigterm_to_a_sweep_stops_its_running_trials_and_leaves_no_worker_training(
    tmp_path: Path,
) -> None:
    # `kill PID` of `mrbench run -m`: its joblib workers once trained on, orphaned, and one
    # then took the sweep's next trial
    runs = tmp_path / "runs"
    command = [sys.executable, "-m", "mrbench.cli", "run", "-m", *TINY, "train.steps=20000"]
    proc = subprocess.Popen(
        [*command, f"run.dir={runs}"],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and len(_checkpointed(runs)) < 2:
            time.sleep(0.05)  # both trials running: one trial's two checkpoints are not enough
        proc.send_signal(signal.SIGTERM)  # to the command alone, not to its group
        assert proc.wait(timeout=60) == 130
    finally:
        proc.kill()
    metas = [TrialFolder(f.parent).meta() for f in runs.glob("tiny/*/*/meta.json")]
    assert len(metas) == 2 and {m["status"] for m in metas} == {"interrupted"}
    pids = {m["pid"] for m in metas}
    assert len(pids) == 2 and not [pid for pid in pids if _alive(pid)]  # both workers gone


def _signalled_at(
    monkeypatch: pytest.MonkeyPatch, where: str, step: int, in_a_finalizer: bool = False
) -> None:
    """SIGTERM to this process in `Progress.update` at `step` (during the step), or in
    `Evaluator.run` at its `step`-th call; `in_a_finalizer`: from a `__del__`, where an
    exception the handler raises is dropped (rerun's RecordingStream flushes in one)."""
    from mrbench.run.progress import Progress
    from mrbench.run.stop import COMMAND_PID
    from mrbench.trial.evaluate import Evaluator

    monkeypatch.delenv(COMMAND_PID, raising=False)  # this process is the command, no worker

    class SignalledInItsFinalizer:
        def __del__(self) -> None:
            os.kill(os.getpid(), signal.SIGTERM)
            for _ in range(1000):  # a backward jump, where CPython runs a pending handler
                pass

    def signal_now() -> None:
        if in_a_finalizer:
            SignalledInItsFinalizer()  # dropped at once: its finalizer runs here
        else:
            os.kill(os.getpid(), signal.SIGTERM)

    cls, name = (Progress, "update") if where == "step" else (Evaluator, "run")
    original, calls = getattr(cls, name), []

    def patched(self: object, *args: object, **kwargs: object) -> object:
        calls.append(1)
        if (args[0] if where == "step" else len(calls)) == step:
            signal_now()
        return original(self, *args, **kwargs)

    monkeypatch.setattr(cls, name, patched)


def test_a_sigterm_stops_the_trial_at_its_steps_end_with_a_checkpoint_it_resumes_from(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capfd: pytest.CaptureFixture
) -> None:
    # must catch: no checkpoint on the signal (the resume starts at the last periodic one,
    # step 10), a checkpoint without the window so far (the resumed train.csv differs),
    # and a handler that raises mid-step into a finalizer that drops it (the trial trains on)
    from mrbench.run.job import execute

    def run(where: str) -> dict:
        return execute(compose([*TINY, f"run.dir={tmp_path / where}"]), [])

    whole = run("whole")
    _signalled_at(monkeypatch, "step", 15, in_a_finalizer=True)
    dropped: list[type[BaseException]] = []
    monkeypatch.setattr(sys, "unraisablehook", lambda u: dropped.append(u.exc_type))
    with pytest.raises(KeyboardInterrupt):
        run("stopped")
    assert dropped == []  # noted, not raised inside the step
    (folder,) = (tmp_path / "stopped").glob("tiny/*/seed=0")
    assert TrialFolder(folder).meta()["status"] == "interrupted"
    assert TrialFolder(folder).resume_step() == 15  # not 10: a checkpoint of the step
    assert "stopped by signal 15 at step 15; checkpoint written in" in capfd.readouterr().err
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # put back
    monkeypatch.undo()
    resumed = run("stopped")
    assert resumed["status"] == "complete", resumed
    assert csvs(folder) == csvs(Path(whole["trial"]))


def test_a_sigterm_during_an_evaluation_stops_it_at_once_even_if_a_finalizer_drops_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # an evaluation is in the state only once it has ended: it stops at once, and resumes
    # from the checkpoint before it; a lost exception stops the trial at the step's end
    from mrbench.run.job import execute

    for finalizer in (False, True):
        with monkeypatch.context() as patch:
            _signalled_at(patch, "evaluation", 2, in_a_finalizer=finalizer)  # at step 40
            patch.setattr(sys, "unraisablehook", lambda u: None)
            with pytest.raises(KeyboardInterrupt):
                execute(compose([*TINY, f"run.dir={tmp_path / str(finalizer)}"]), [])
        (folder,) = (tmp_path / str(finalizer)).glob("tiny/*/seed=0")
        assert TrialFolder(folder).meta()["status"] == "interrupted"
        # at once: the checkpoint of step 30; dropped: the evaluation ends, then step 40's
        assert TrialFolder(folder).resume_step() == (40 if finalizer else 30)


def test_a_complete_trial_with_an_unreadable_meta_is_refused_not_retrained(
    store: Path, tmp_path: Path
) -> None:
    (folder,) = (store / "tiny").glob("curriculum=none/seed=0")
    before = csvs(folder)
    (folder / "meta.json").write_text('{"status": "compl')  # truncated
    result = mrbench(tmp_path, *TINY)
    assert result.returncode == 2
    (line,) = result.stderr.strip().splitlines()
    assert str(folder / "meta.json") in line and "cannot be read" in line
    assert csvs(folder) == before
    listed = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "ls", str(tmp_path / "runs")],
        capture_output=True,
        text=True,
    )
    assert "unreadable meta.json" in listed.stdout


def test_hydras_output_folder_is_named_by_the_commands_process() -> None:
    # must catch: ${pid:} dropped from hydra.run.dir or hydra.sweep.dir, so two commands
    # started in the same second share one folder (the two-process case below, slow)
    import os

    from omegaconf import OmegaConf

    cfg = compose([], hydra=True)
    for key in ("hydra.run.dir", "hydra.sweep.dir"):
        folder = OmegaConf.select(cfg, key)
        assert folder.endswith(f"_{os.getpid()}"), (key, folder)


@pytest.mark.slow
def test_two_commands_never_share_hydras_output_folder(tmp_path: Path) -> None:
    first, second = (
        subprocess.Popen(
            [sys.executable, "-m", "mrbench.cli", "run", *TINY, f"run.dir={tmp_path / r}"],
            cwd=tmp_path,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for r in ("a", "b")
    )
    assert first.wait(timeout=300) == 0 and second.wait(timeout=300) == 0
    assert len(list((tmp_path / "outputs" / "tiny").iterdir())) == 2


def test_an_unusable_run_dir_is_one_line_and_nothing_is_written(tmp_path: Path) -> None:
    result = mrbench(tmp_path, *TINY, runs=Path("/proc/nope"))
    assert result.returncode == 2
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("mrbench: error: run.dir=/proc/nope")
    assert not (tmp_path / "outputs").exists()


def _my_own_curriculum(tmp_path: Path) -> str:
    """A config folder of the user's own holding one option, `curriculum=my_own`."""
    mine = tmp_path / "myconf" / "curriculum"
    mine.mkdir(parents=True)
    (mine / "my_own.yaml").write_text(
        "name: my_own\nscale: 1.0\nhand_over: last\n"
        "stages:\n  - {name: all, steps: null, present: null, learning: null}\n"
    )
    return str(tmp_path / "myconf")


def test_a_users_own_option_file_is_found_in_a_folder_of_their_own(tmp_path: Path) -> None:
    """`--config-dir` and `hydra.searchpath` as every command composes them, in this process
    (the whole command, trials and all, is the slow test below). Fails if the user's folder
    is not searched, a sweep's jobs lose it, or an option outside it is accepted."""
    from typer.testing import CliRunner

    from mrbench.cli import app
    from mrbench.config import ConfigError
    from mrbench.run.precheck import check_args

    conf, runs = _my_own_curriculum(tmp_path), f"run.dir={tmp_path / 'runs'}"
    both = ["-m", *TINY, "--config-dir", conf, "curriculum=my_own,none", "seed=2", runs]
    assert check_args(both) == 2
    assert check_args([*TINY, f"hydra.searchpath=[file://{conf}]", "curriculum=my_own", runs]) == 1
    cfg = compose([*TINY, f"hydra.searchpath=[{conf}]", "curriculum=my_own"])
    assert cfg.curriculum.name == "my_own"
    arena = [f"hydra.searchpath=[{conf}]", "curriculum=my_own", "--out", str(tmp_path / "a.png")]
    assert CliRunner().invoke(app, ["arena", *arena]).exit_code == 0
    with pytest.raises(ConfigError, match="unknown option 'my_own'"):
        check_args([*TINY, "curriculum=my_own", runs])


@pytest.mark.slow
def test_a_users_own_option_file_runs_from_config_dir_or_searchpath(tmp_path: Path) -> None:
    """A curriculum of the user's own, in a folder of their own: `--config-dir` (run, sweeps
    too) and `hydra.searchpath` (every command that composes)."""
    conf = _my_own_curriculum(tmp_path)
    done = mrbench(tmp_path, *TINY, "--config-dir", conf, "curriculum=my_own")
    assert done.returncode == 0, done.stderr[-1500:]
    done = mrbench(tmp_path, "-m", *TINY, "--config-dir", conf, "curriculum=my_own", "seed=1")
    assert done.returncode == 0, done.stderr[-1500:]
    folders = sorted(p.parent.name for p in (tmp_path / "runs" / "tiny").glob("*/seed=1"))
    assert folders == ["curriculum=my_own"]
    # a sweep over the user's option and a packaged one composes both (checked, not run)
    from mrbench.run.precheck import check_args

    both = ["-m", *TINY, "--config-dir", conf, "curriculum=my_own,none", "seed=2"]
    assert check_args([*both, f"run.dir={tmp_path / 'runs'}"]) == 2
    done = mrbench(tmp_path, *TINY, f"hydra.searchpath=[file://{conf}]", "curriculum=my_own")
    assert done.returncode == 0 and "skipped" in done.stdout  # the same trial, already done
    command = [sys.executable, "-m", "mrbench.cli", "arena", f"hydra.searchpath=[{conf}]"]
    arena = subprocess.run(
        [*command, "curriculum=my_own", "--out", str(tmp_path / "a.png")],
        capture_output=True,
        text=True,
    )
    assert arena.returncode == 0, arena.stderr
    # without the folder the option is unknown, and says which are known
    done = mrbench(tmp_path, *TINY, "curriculum=my_own")
    assert done.returncode == 2 and "unknown option 'my_own'" in done.stderr


def test_a_trial_stopped_at_a_step_resumes_to_the_uninterrupted_trial(tmp_path: Path) -> None:
    """`run.stop_at` (the self-check's stop): a checkpoint at that step even between
    `run.checkpoint_every`, status `stopped`, a second run with it trains nothing, and a run
    without it ends as the uninterrupted trial. Fails if the stop skips its checkpoint (the
    resume would start at step 0 and the tables still match, so the step is asserted), or
    if a second run trains on."""
    from mrbench.config import ConfigError
    from mrbench.run.job import execute

    def run(where: str, *more: str) -> tuple[dict, Path]:
        cfg = compose([*TINY, "run.checkpoint_every=30", f"run.dir={tmp_path / where}", *more])
        result = execute(cfg, [])
        return result, Path(result["trial"])

    whole, reference = run("whole")
    assert whole["status"] == "complete", whole
    first, folder = run("stopped", "run.stop_at=20")
    assert first["status"] == "stopped" and "run.stop_at" in first["error"], first
    meta = TrialFolder(folder).meta()
    assert (meta["status"], meta["steps_done"], TrialFolder(folder).resume_step()) == (
        "stopped",
        20,
        20,
    )
    stopped = csvs(folder)
    assert run("stopped", "run.stop_at=20")[0]["status"] == "skipped"
    assert csvs(folder) == stopped
    on, _ = run("stopped")
    assert on["status"] == "complete", on
    assert csvs(folder) == csvs(reference)
    with pytest.raises(ConfigError, match=r"run\.stop_at=15 is not allowed: .*train\.window=10"):
        compose([*TINY, "run.stop_at=15"])

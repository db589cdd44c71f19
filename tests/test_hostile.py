"""`mrbench run` under input a hostile user types: one line, exit 2, nothing written, or a
trial marked for what happened to it; never a silent no-op or a silent retraining."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from mrbench.store.runs import TrialFolder
from tests.conftest import TINY, mrbench, refused


@pytest.mark.parametrize(
    ("override", "named"),
    [
        ("+foo=1", "foo: not a config key"),  # before: exit 0, a folder named after it
        ("robots.agents={}", "Hydra merges a dict into robots.agents"),  # before: no effect
        ("seed=-1", "seed=-1 is not allowed"),  # before: failed at run time
        ("seed=1e23", "seed=1e+23 is not allowed"),
        ("~agent.gamma", "agent.gamma: missing"),  # before: an omegaconf traceback
        ("~seed", "seed: missing"),
        ("train.steps=100000000000", "train.steps=100000000000 is not allowed: a size that fits"),
        ("agent.replay_capacity=10000000000", "agent.replay_capacity=10000000000"),
        ("robots.restart.rotate_deg=-30", "robots.restart.rotate_deg=-30"),
    ],
)
def test_bad_overrides_are_one_line_and_write_nothing(
    tmp_path: Path, override: str, named: str
) -> None:
    done = refused(tmp_path, *TINY, override)
    assert done.returncode == 2, done.stdout[-500:]
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], done.stderr
    assert not (tmp_path / "runs").exists()


def test_a_complete_trial_without_its_meta_is_not_trained_again(
    tiny_runs: Path, tmp_path: Path
) -> None:
    import shutil

    shutil.copytree(tiny_runs, tmp_path / "runs")  # TINY's trial (seed 0, none) among them
    (folder,) = (tmp_path / "runs" / "tiny").glob("curriculum=none/seed=0")
    before = (folder / "eval.csv").read_bytes()
    (folder / "meta.json").unlink()
    done = mrbench(tmp_path, *TINY)
    assert done.returncode == 2 and "meta.json is missing" in done.stderr
    assert "run.fresh=true" in done.stderr
    assert (folder / "eval.csv").read_bytes() == before and not (folder / "meta.json").exists()


def test_an_error_before_the_loop_marks_the_trial_failed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from mrbench.run.job import execute
    from mrbench.trial import loop
    from tests.conftest import tiny

    def broken(cfg: object) -> None:
        raise MemoryError("no room for the schedule")

    monkeypatch.setattr(loop, "update_schedule", broken)
    cfg = tiny(f"run.dir={tmp_path / 'runs'}")
    result = execute(cfg, [])
    assert result["status"] == "failed" and "MemoryError" in result["error"]
    (folder,) = (tmp_path / "runs" / "tiny").glob("*/seed=0")
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["status"] == "failed" and "no room" in meta["error"]
    assert TrialFolder(folder).meta()["status"] == "failed"  # not "running", not resumable


def _cut(path: Path, how: str) -> None:
    data = path.read_bytes()
    lines = data.splitlines(keepends=True)
    if how == "mid-line":
        path.write_bytes(data[: len(data) - len(lines[-1]) // 2 - 1])
    elif how == "line end":
        path.write_bytes(b"".join(lines[:-1]))
    elif how == "last evaluation":  # every row of it, at a line end: the table looks whole
        last = lines[-1].split(b",")[0]
        path.write_bytes(b"".join(line for line in lines if line.split(b",")[0] != last))
    else:  # header only
        path.write_bytes(lines[0])


@pytest.mark.parametrize(
    ("table", "how"),
    [
        ("eval.csv", "mid-line"),
        ("eval.csv", "line end"),
        ("eval.csv", "header"),
        ("eval.csv", "last evaluation"),
        ("train.csv", "mid-line"),
        ("train.csv", "line end"),
    ],
)
def test_a_cut_table_leaves_its_trial_out_by_name(
    tiny_runs: Path, tmp_path: Path, table: str, how: str
) -> None:
    import shutil

    from mrbench.report.aggregate import load

    runs = tmp_path / "runs"
    shutil.copytree(tiny_runs, runs)
    (folder,) = runs.glob("tiny/curriculum=none/seed=0")
    _cut(folder / table, how)
    exp = load([runs])["tiny"]
    assert [why[:15] for trial, why in exp.excluded if trial == str(folder)] == ["unusable tables"]
    assert "curriculum=none" in exp.conditions, exp.excluded  # the other seed stays pooled
    assert exp.conditions["curriculum=none"].seeds == [1]


def test_a_report_with_a_cut_table_names_the_trial_it_leaves_out(
    tiny_runs: Path, tmp_path: Path
) -> None:
    # the whole command on the cut that once ended in a KeyError (pick_runs): eval.csv
    # without its last evaluation, cut at a line end so the table looks whole
    import shutil

    runs = tmp_path / "runs"
    shutil.copytree(tiny_runs, runs)
    (folder,) = runs.glob("tiny/curriculum=none/seed=0")
    _cut(folder / "eval.csv", "last evaluation")
    done = _cli("report", runs, "--out", tmp_path / "out")  # raises where it once did
    assert done.returncode == 0, done.stderr[-1500:]
    summary = (tmp_path / "out" / "tiny" / "summary.md").read_text()
    assert f"excluded `{folder}`: unusable tables" in summary, summary[:800]
    assert "curriculum=none` (without curriculum): 1 complete, seeds 1" in summary


def test_a_report_onto_a_file_is_refused(tiny_runs: Path, tmp_path: Path) -> None:
    (tmp_path / "out").write_text("mine\n")
    done = _cli("report", tiny_runs, "--out", tmp_path / "out")
    assert done.returncode == 2 and "a file, not a folder" in done.stderr
    assert (tmp_path / "out").read_text() == "mine\n"


def test_a_report_that_fails_writes_nothing(
    tiny_runs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from mrbench.report import figures
    from mrbench.report.aggregate import load
    from mrbench.report.build import report

    def broken(*args: object) -> None:
        raise RuntimeError("the overtakes figure failed")

    monkeypatch.setattr(figures, "overtakes", broken)  # after Fig. 6 and Fig. 9 are drawn
    with pytest.raises(RuntimeError):
        report(load([tiny_runs])["tiny"], tmp_path / "out" / "tiny")
    assert [p.name for p in (tmp_path / "out").iterdir()] == []  # no figure, no temp folder


def _cli(*args: str | Path, cwd: Path | None = None):
    """The command in this process, or with `cwd` in a process of its own started there."""
    import subprocess
    import sys

    from tests.conftest import command

    if cwd is None:
        return command(*args)
    command_line = [sys.executable, "-m", "mrbench.cli", *map(str, args)]
    return subprocess.run(command_line, cwd=cwd, capture_output=True, text=True, check=False)


@pytest.mark.parametrize("command", ["ls", "report", "archive", "view", "video", "retest"])
def test_every_subcommand_takes_h_for_help(command: str) -> None:
    done = _cli(command, "-h")
    assert done.returncode == 0 and f" {command} [OPTIONS]" in done.stdout, done.stderr


def test_view_says_why_a_folder_has_no_recording(tiny_runs: Path, tmp_path: Path) -> None:
    import shutil

    results = tmp_path / "results"
    assert _cli("archive", tiny_runs, results).returncode == 0
    (archived,) = results.glob("tiny/curriculum=none/seed=0")
    done = _cli("view", archived)
    assert done.returncode == 2 and "an archived trial" in done.stderr
    stopped = tmp_path / "stopped"
    shutil.copytree(archived, stopped)
    (stopped / "recording.parts").mkdir()
    meta = json.loads((stopped / "meta.json").read_text()) | {"status": "interrupted"}
    (stopped / "meta.json").write_text(json.dumps(meta))
    done = _cli("view", stopped)
    assert done.returncode == 2 and "stopped before it finished" in done.stderr
    assert "record_every" not in done.stderr
    done = _cli("view", archived, "--web", "--port", "99999")
    assert done.returncode == 2 and "--port=99999 is not allowed" in done.stderr


def test_a_half_written_checkpoint_is_cleared_on_the_next_run(
    tiny_runs: Path, tmp_path: Path
) -> None:
    folder = tmp_path / "runs" / "tiny" / "curriculum=none" / "seed=0"
    shutil.copytree(tiny_runs / "tiny" / "curriculum=none" / "seed=0", folder)
    left = folder / "checkpoints" / ".ckpt-000100.pt.x1y2.tmp"
    left.write_bytes(b"half a checkpoint")
    done = mrbench(tmp_path, *TINY, "curriculum=none")  # complete: skipped, its leftovers go
    assert done.returncode == 0 and "skipped" in done.stdout, done.stderr[-800:]
    assert not left.exists()


def test_a_trial_in_a_log_file_prints_plain_progress_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mrbench.run.job import execute
    from tests.conftest import tiny

    cfg = tiny("run.progress_every=0.000001", f"run.dir={tmp_path / 'runs'}")
    assert execute(cfg, [])["status"] == "complete"
    stderr = capsys.readouterr().err  # not a terminal here, as in a log file
    lines = [line for line in stderr.splitlines() if " steps (" in line and "ETA" in line]
    assert len(lines) >= 5 and "\r" not in stderr, stderr[-800:]


def test_device_cuda_without_a_driver_is_refused_without_torch(tmp_path: Path) -> None:
    if any(Path(d).exists() for d in ("/proc/driver/nvidia", "/dev/nvidiactl", "/dev/dxg")):
        pytest.skip("this machine has an NVIDIA driver")
    import subprocess
    import sys

    code = (
        "import sys; from mrbench.config import compose, ConfigError\n"
        "try: compose(['device=cuda'])\n"
        "except ConfigError as e: print(e, 'torch' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "no NVIDIA driver on this machine) False" in done.stdout, done.stderr


def test_a_run_dir_that_cannot_hold_folders_names_why(tmp_path: Path) -> None:
    done = mrbench(tmp_path, *TINY, runs=Path("/proc/nope"))
    assert done.returncode == 2 and "no folder can be made in /proc" in done.stderr


def test_the_clockwise_restart_needs_a_turn_to_step_by(tmp_path: Path) -> None:
    done = mrbench(tmp_path, *TINY, "world=clockwise", "robots.restart.rotate_deg=0")
    assert done.returncode == 2 and "the clockwise restart steps by it" in done.stderr


def test_an_empty_run_dir_is_refused(tmp_path: Path) -> None:
    done = _cli("run", *TINY, "run.dir=", cwd=tmp_path)  # before: trained into the cwd
    assert done.returncode == 2 and "run.dir='' is not allowed" in done.stderr
    assert list(tmp_path.iterdir()) == []


def test_report_settings_can_be_set_and_bad_ones_are_refused(
    tiny_runs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from typer.testing import CliRunner

    from mrbench.cli import app
    from mrbench.report import settings

    monkeypatch.setattr(settings, "_OVERRIDES", [()])  # this process's settings come back after

    def report(out: Path, item: str):  # in this process; test_cli runs refusals in their own
        return CliRunner().invoke(app, ["report", str(tiny_runs), "--out", str(out), "--set", item])

    done = report(tmp_path / "a", "alpha=0.2")
    assert done.exit_code == 0, done.output[-800:]
    assert "- `alpha`: 0.2" in (tmp_path / "a" / "tiny" / "summary.md").read_text()
    for item, named in (
        ("nope=1", "not a report setting"),
        ("alpha=x", "float expected"),
        ("final_evals=0", "final_evals=0 is not allowed"),
    ):
        done = report(tmp_path / "b", item)
        assert done.exit_code == 2 and named in done.stderr, (item, done.stderr)
        assert len(done.stderr.strip().splitlines()) == 1
        assert not (tmp_path / "b").exists()
        assert settings.settings().alpha == 0.2  # a refused --set leaves the last settings


@pytest.mark.parametrize(
    ("arg", "said"),
    [
        ("run.dir=/tmp/ラン_ü", """quote it: 'run.dir="/tmp/ラン_ü"'"""),
        ("run.dir=/tmp/a=b", """quote it: 'run.dir="/tmp/a=b"'"""),
        ("hydra.searchpath=[file:///nope]", "hydra.searchpath: file:///nope: no such folder"),
        ("hydra.searchpath=[/nope]", "hydra.searchpath: /nope: no such folder"),
        ("hydra.searchpath=[pkg://nope.conf]", "pkg://nope.conf: no such package"),
        ("hydra.searchpath=[pkg://mrbench.conf]", "pkg://mrbench.conf: no such package"),
        ("hydra.searchpath=[s3://bucket]", "allowed: file://FOLDER or pkg://PACKAGE"),
    ],
)
def test_an_override_hydra_misreads_is_refused_saying_what_to_type(arg: str, said: str) -> None:
    """Hydra's lexer message ("LexerNoViableAltException") or its warning for a missing
    search path (it trains with the defaults) become one line that names the fix."""
    from mrbench.config import ConfigError
    from mrbench.run.precheck import check_args

    with pytest.raises(ConfigError) as err:
        check_args(["+experiment=tiny", arg])
    assert said in str(err.value)

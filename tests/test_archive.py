"""`mrbench archive`: a committed copy of complete trials that `mrbench report` reads as
it reads runs/, byte for byte, with the final networks but no resumable checkpoint or
recording; it never deletes a file."""

from __future__ import annotations

import shutil
from pathlib import Path

from typer.testing import CliRunner

from mrbench.cli import app
from mrbench.store.runs import TrialFolder
from tests.conftest import command as cli


def files(folder: Path) -> dict[str, bytes]:
    """Every file under folder by relative path; summary.md without its git line."""
    out = {}
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        data = path.read_bytes()
        if path.name == "summary.md":
            data = b"\n".join(x for x in data.split(b"\n") if not x.startswith(b"- git:"))
        out[str(path.relative_to(folder))] = data
    return out


def test_the_archive_holds_the_small_files_and_reports_byte_identically(
    tiny_runs: Path, tmp_path: Path
) -> None:
    runs = tiny_runs
    archived = cli("archive", runs, tmp_path / "results")
    assert archived.returncode == 0, archived.stderr
    assert archived.stdout.count("archived") == 4
    trials = sorted((tmp_path / "results" / "tiny").glob("*/seed=*"))
    assert len(trials) == 4
    for trial in trials:
        names = {p.name for p in trial.iterdir()}
        assert names == {
            "config.yaml",
            "overrides.yaml",
            "meta.json",
            "train.csv",
            "eval.csv",
            "trajectories",
            "checkpoints",
        }
        assert list((trial / "trajectories").glob("eval-*.npz"))
        assert [p.name for p in (trial / "checkpoints").iterdir()] == ["final.pt"]
    # the same report from the archive as from the run store (in this process: the
    # archive's own command is what runs in a process of its own here)
    for store, out in ((runs, "a"), (tmp_path / "results", "b")):
        done = CliRunner().invoke(app, ["report", str(store), "--out", str(tmp_path / out)])
        assert done.exit_code == 0, done.output
    a, b = files(tmp_path / "a"), files(tmp_path / "b")
    assert a.keys() == b.keys() and "tiny/fig9_curriculum.png" in a
    assert a == b
    # archiving again changes nothing
    again = cli("archive", runs, tmp_path / "results")
    assert again.returncode == 0 and again.stdout.count("unchanged") == 4


def test_an_archived_trial_with_other_contents_is_refused_unless_replaced(
    tiny_runs: Path, tmp_path: Path
) -> None:
    runs = tiny_runs
    assert cli("archive", runs, tmp_path / "results").returncode == 0
    (trial,) = (tmp_path / "results" / "tiny").glob("*curriculum=none*/seed=0")
    (trial / "eval.csv").write_text("eval\n")
    refused = cli("archive", runs, tmp_path / "results")
    assert refused.returncode == 2 and "--replace" in refused.stderr
    assert "Traceback" not in refused.stderr and (trial / "eval.csv").read_text() == "eval\n"
    replaced = cli("archive", runs, tmp_path / "results", "--replace")
    assert replaced.returncode == 0
    source = runs / trial.relative_to(tmp_path / "results") / "eval.csv"
    assert (trial / "eval.csv").read_bytes() == source.read_bytes()


def test_incomplete_trials_stay_out_and_an_empty_store_is_an_error(
    tiny_runs: Path, tmp_path: Path
) -> None:
    runs = tmp_path / "runs"  # a copy: the other tests read the shared store meanwhile
    shutil.copytree(tiny_runs, runs)
    (folder,) = runs.glob("tiny/*curriculum=none*/seed=1")
    TrialFolder(folder).write_meta(status="interrupted")
    out = cli("archive", runs, tmp_path / "results")
    assert out.returncode == 0
    name = folder.relative_to(runs)
    assert f"{name}: not complete, left out" in out.stdout
    assert not (tmp_path / "results" / name).exists()
    (tmp_path / "empty").mkdir()
    empty = cli("archive", tmp_path / "empty", tmp_path / "results2")
    assert empty.returncode == 2 and "no complete trial" in empty.stderr
    assert not (tmp_path / "results2").exists()


def test_the_archive_refuses_its_own_run_store_and_a_file(tiny_runs: Path, tmp_path: Path) -> None:
    before = files(tiny_runs)
    for dest in (tiny_runs, tiny_runs / "inside", tiny_runs.parent):
        done = cli("archive", tiny_runs, dest, "--replace")
        assert done.returncode == 2 and "one inside the other" in done.stderr, dest
        assert "Traceback" not in done.stderr
    (tmp_path / "file").write_text("x")
    done = cli("archive", tiny_runs, tmp_path / "file")
    assert done.returncode == 2 and "a file, not a folder" in done.stderr
    assert files(tiny_runs) == before  # nothing deleted, nothing added


def test_replace_overwrites_only_what_it_copies_and_keeps_the_rest(
    tiny_runs: Path, tmp_path: Path
) -> None:
    results = tmp_path / "results"
    assert cli("archive", tiny_runs, results).returncode == 0
    (trial,) = (results / "tiny").glob("*curriculum=none*/seed=0")
    (trial / "eval.csv").write_text("eval\n")
    (trial / "retest").mkdir(exist_ok=True)
    (trial / "retest" / "mine.csv").write_text("a\n")
    (trial / "NOTE.md").write_text("kept\n")
    done = cli("archive", tiny_runs, results, "--replace")
    assert done.returncode == 0, done.stderr
    assert "replaced eval.csv" in done.stdout and "kept 2 only in the archive" in done.stdout
    assert (trial / "NOTE.md").read_text() == "kept\n"
    assert (trial / "retest" / "mine.csv").read_text() == "a\n"
    assert (trial / "final.pt").exists() is False and (trial / "checkpoints" / "final.pt").is_file()


def test_starting_a_trial_over_removes_what_it_wrote_and_nothing_else(tmp_path: Path) -> None:
    """`run.fresh=true` clears the folder for a new trial: fails if it removes the user's
    own files (notes, plots) or leaves any file a trial or `mrbench retest` wrote."""
    from mrbench.store.runs import TrialFolder

    folder = tmp_path / "exp" / "curriculum=none" / "seed=0"
    written = [
        "config.yaml",
        "overrides.yaml",
        "meta.json",
        "train.csv",
        "eval.csv",
        "recording.rrd",
        "checkpoints/step-000100.pt",
        "checkpoints/final.pt",
        "trajectories/eval-0000.npz",
        "recording.parts/part-000000100.rrd",
        "retest/heading.csv",
        ".train.csv.abc.tmp",
    ]
    mine = ["notes.txt", "plots/a.png", "checkpoints/my_copy.bin", ".lock"]
    for name in written + mine:
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(name)
    TrialFolder(folder).clear()
    left = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    assert left == sorted(mine)
    assert not (folder / "trajectories").exists() and (folder / "checkpoints").is_dir()

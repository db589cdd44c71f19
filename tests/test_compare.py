"""`mrbench compare` on stores built from the archive's tables (small files only, so (b)'s
recount from traced poses is left out): the same store, scores shifted, fewer seeds,
another world under the same name, and bad input."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from mrbench.report import compare

ROOT = Path(__file__).resolve().parent.parent
ARCHIVE = ROOT / "results" / "paper_world"
pytestmark = pytest.mark.skipif(not ARCHIVE.is_dir(), reason="nothing archived")


def _store(tmp: Path, name: str, seeds: range = range(10), shift: float = 0.0) -> Path:
    """results/paper_world's tables for `seeds`; with curriculum, test-run steps + `shift`."""
    for folder in sorted(ARCHIVE.glob("*/seed=*")):
        if int(folder.name.split("=")[1]) not in seeds:
            continue
        to = tmp / name / "paper_world" / folder.parent.name / folder.name
        to.mkdir(parents=True)
        for f in ("config.yaml", "meta.json", "overrides.yaml", "train.csv", "eval.csv"):
            shutil.copy(folder / f, to / f)
        if shift and "slow_first" in folder.parent.name:
            evals = pd.read_csv(to / "eval.csv")
            evals["steps"] = evals["steps"] + shift
            evals.to_csv(to / "eval.csv", index=False)
    return tmp / name / "paper_world"


def _words(result: compare.Comparison, condition: str) -> dict[str, str]:
    return {r.measure: r.word for r in result.rows if r.condition == condition}


def _cli(*args: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "mrbench.cli", "compare", *args]
    return subprocess.run(command, capture_output=True, text=True, check=False)


def test_a_store_agrees_with_itself_and_its_tables_are_identical(tmp_path: Path) -> None:
    """Fails if the rule can never say agrees at n = 10 (a margin narrower than the
    difference's interval of two equal samples), or if the exact check compares nothing."""
    store = _store(tmp_path, "a")
    result = compare.compare(store, store)
    assert {r.word for r in result.rows} == {compare.AGREES}
    assert len(result.exact) == 20
    assert all(why.startswith("identical for the first ") for _, why in result.exact)
    assert "identical for the first 40,000 steps" in dict(result.exact).values()  # curriculum


def test_shifted_scores_differ_and_fewer_seeds_cannot_tell(tmp_path: Path) -> None:
    """The curriculum's test runs 150 steps longer everywhere: its score measures differ,
    the untouched condition and the training measures agree. Two seeds of an identical
    store are too few to tell: agrees must not come from a small n."""
    ref = _store(tmp_path, "ref")
    shifted = compare.compare(_store(tmp_path, "shifted", shift=150.0), ref)
    cur = _words(shifted, "curriculum=slow_first")
    assert cur["(c) final score"] == compare.DIFFERS
    assert cur["(c) mean test-run steps over the three-robot evaluations"] == compare.DIFFERS
    assert cur["(a) walls per window, first third"] == compare.AGREES
    assert set(_words(shifted, "curriculum=none").values()) == {compare.AGREES}
    assert any("differs" in line for line in compare.terminal(shifted))
    few = compare.compare(_store(tmp_path, "few", seeds=range(2)), ref)
    assert {r.word for r in few.rows} == {compare.TOO_FEW}


def test_another_world_under_the_same_name_is_refused(tmp_path: Path) -> None:
    mine = _store(tmp_path, "mine")
    for config in mine.glob("*/seed=*/config.yaml"):
        data = yaml.safe_load(config.read_text())
        data["robots"]["restart"]["turn"] = "road"
        config.write_text(yaml.safe_dump(data))
    with pytest.raises(compare.CompareError, match=r"robots\.restart\.turn"):
        compare.compare(mine, _store(tmp_path, "ref"))


def test_the_command_exits_by_what_it_found_and_refuses_bad_input(tmp_path: Path) -> None:
    ref, shifted = _store(tmp_path, "ref", range(4)), _store(tmp_path, "s", range(4), 400.0)
    assert _cli(str(ref), str(ref)).returncode == 0
    out = tmp_path / "out"
    done = _cli(str(shifted), str(ref), "--out", str(out))
    assert done.returncode == 1
    assert {p.name for p in out.iterdir()} == {"summary.md", "fig9_compare.png", "fig6_compare.png"}
    (tmp_path / "empty").mkdir()
    (tmp_path / "file").write_text("")
    for args in (
        [str(tmp_path / "nope"), str(ref)],
        [str(tmp_path / "empty"), str(ref)],
        [str(ref), str(ref), "--out", str(tmp_path / "file")],
    ):
        bad = _cli(*args)
        assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1, bad.stderr
        assert "Traceback" not in bad.stderr
    assert not (tmp_path / "file").read_text()

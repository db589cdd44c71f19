"""`mrbench compare` on stores built from the archive's tables (small files only, so (b)'s
recount from traced poses is left out): the same store, scores shifted, fewer seeds,
another world under the same name, and bad input."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner, Result

from mrbench.cli import app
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


def _cli(*args: str) -> Result:
    """`mrbench compare ARGS` in this process (in a process of its own: test_cli.py's refusals)."""
    return CliRunner().invoke(app, ["compare", *args])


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
    assert cur["stage all_learning: mean test-run steps"] == compare.DIFFERS  # the stage table
    assert cur["stage slow_alone: slow ended by wall %"] == compare.AGREES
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
    assert _cli(str(ref), str(ref)).exit_code == 0
    out = tmp_path / "out"
    done = _cli(str(shifted), str(ref), "--out", str(out))
    assert done.exit_code == 1
    assert {p.name for p in out.iterdir()} == {"summary.md", "fig9_compare.png", "fig6_compare.png"}
    (tmp_path / "empty").mkdir()
    (tmp_path / "file").write_text("")
    for args in (
        [str(tmp_path / "nope"), str(ref)],
        [str(tmp_path / "empty"), str(ref)],
        [str(ref), str(ref), "--out", str(tmp_path / "file")],
        [str(ref), str(ref), "--out", "/proc/mrbench-cannot"],  # found after the comparison
    ):
        bad = _cli(*args)
        assert bad.exit_code == 2 and len(bad.stderr.strip().splitlines()) == 1, bad.stderr
        assert isinstance(bad.exception, SystemExit)  # refused, not raised
    assert not (tmp_path / "file").read_text()


def _cut(store: Path, condition: str, steps: int) -> None:
    """The condition's trials as if still running at `steps`: tables cut, status running."""
    for folder in store.glob(f"{condition}/seed=*"):
        for name in ("train.csv", "eval.csv"):
            table = pd.read_csv(folder / name)
            table[table["env_step"] <= steps].to_csv(folder / name, index=False)
        meta = json.loads((folder / "meta.json").read_text())
        meta |= {"status": "running", "steps_done": steps}
        (folder / "meta.json").write_text(json.dumps(meta))


def test_a_partial_store_is_compared_on_the_steps_it_covers(tmp_path: Path) -> None:
    """MINE's no-curriculum trials still running at 10,000 steps: REF is cut to them, they
    agree, the tables are identical for those steps, and the plan's verdicts are not read
    from a running store. Fails if the running trials are left out (the store loads as
    complete trials only) or REF is compared whole (its last third differs from MINE's)."""
    mine = _store(tmp_path, "mine")
    _cut(mine, "curriculum=none", 10_000)
    result = compare.compare(mine, _store(tmp_path, "ref"))
    none = _words(result, "curriculum=none")
    assert set(none.values()) == {compare.AGREES}, none
    assert any("first 10,000 environment steps" in n for n in result.notes)
    assert any("still running or stopped: seed 0" in n for n in result.notes)
    assert any("complete stores only: MINE has 10 trials" in n for n in result.notes)
    assert not result.verdicts
    exact = dict(result.exact)
    assert exact["paper_world/curriculum=none/seed=3"] == "identical for the first 10,000 steps"
    # --steps: only trials that reach it; none of MINE's does
    with pytest.raises(compare.CompareError, match="no trial of MINE reaches 20,000"):
        compare.compare(mine, _store(tmp_path, "ref2"), steps=20_000)


def test_conditions_of_other_names_pair_by_curriculum_or_as_told(tmp_path: Path) -> None:
    """The plan's `curriculum=none,train.steps=40000` reads as `curriculum=none` (its only
    no-curriculum condition), with a note; `--pair` pairs by hand and names what exists
    when it does not. Fails if conditions pair by name only (nothing shared: refused)."""
    mine = _store(tmp_path, "mine", range(3))
    (mine / "curriculum=none").rename(mine / "curriculum=none,train.steps=40000")
    ref = _store(tmp_path, "ref", range(3))
    result = compare.compare(mine, ref)
    assert {p.name for p in result.pairs} == {
        "curriculum=none (MINE: curriculum=none,train.steps=40000)",
        "curriculum=slow_first",
    }
    assert any("the only condition of curriculum none" in n for n in result.notes)
    # two no-curriculum conditions: which one is REF's is the user's to say
    shutil.copytree(mine / "curriculum=none,train.steps=40000", mine / "curriculum=none,b=1")
    two = compare.compare(mine, ref)
    assert {p.name for p in two.pairs} == {"curriculum=slow_first"}
    by_hand = _cli(str(mine), str(ref), "--pair", "curriculum=none,b=1:curriculum=none")
    assert by_hand.exit_code == 0, by_hand.stderr
    assert "curriculum=none (MINE: curriculum=none,b=1)" in by_hand.stdout
    assert "(--pair)" in by_hand.stdout
    other = _cli(str(mine), str(ref), "--pair", "curriculum=slow_first:curriculum=none")
    assert other.exit_code == 2 and "differ in curriculum.name" in other.stderr
    wrong = _cli(str(mine), str(ref), "--pair", "curriculum=nope:curriculum=none")
    assert wrong.exit_code == 2 and "MINE has curriculum=none,b=1" in wrong.stderr


def test_a_store_without_the_papers_conditions_is_refused(tmp_path: Path) -> None:
    stores = [_store(tmp_path, n) for n in ("mine", "ref")]
    for store in stores:
        for config in store.glob("*/seed=*/config.yaml"):
            data = yaml.safe_load(config.read_text())
            data["curriculum"]["name"] = "fast_first"
            config.write_text(yaml.safe_dump(data))
    done = _cli(*map(str, stores))
    assert done.exit_code == 2 and "no condition of the paper's curricula" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_the_row_by_row_check_says_why_or_where(tmp_path: Path) -> None:
    """Another commit is still compared row by row (the learning code may be the same) and
    says so; another CPU class cannot be identical; a changed cell is named by row and
    column. Fails if a commit blocks the check, or the CPU class is not read."""
    from dataclasses import replace

    from mrbench.report.aggregate import load

    (trial,) = (
        load([_store(tmp_path, "one", seeds=range(1))])["paper_world"]
        .conditions["curriculum=none"]
        .trials
    )
    other = replace(trial, meta=trial.meta | {"git": {"commit": "0" * 40}})
    said = compare.exact(other, trial)
    assert said.startswith("identical for the first 30,000 steps (commits 0000000 and ")
    cpu = replace(trial, meta=trial.meta | {"cpu": {"avx2": True, "model": "elsewhere"}})
    assert compare.exact(cpu, trial) == "cannot be identical: another CPU class"
    evals = trial.evals.copy()
    evals.loc[7, "steps"] += 1
    assert compare.exact(replace(trial, evals=evals), trial).startswith(
        "evals: first difference at row 7, column `steps`"
    )

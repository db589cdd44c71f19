"""The confirmatory report's comparison of its seeds with the exploratory ones
(report/fresh_seeds.py), on stores built from the archive's tables: written into the
confirmatory experiment's report only, against the experiment of its own world."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from mrbench.report import build, fresh_seeds
from mrbench.report.aggregate import load
from mrbench.report.build import report

ROOT = Path(__file__).resolve().parent.parent
ARCHIVE = ROOT / "results"
pytestmark = pytest.mark.skipif(not (ARCHIVE / "paper_world").is_dir(), reason="nothing archived")
TABLES = ("config.yaml", "meta.json", "overrides.yaml", "train.csv", "eval.csv")


def _copy(world: str, to: Path, seeds: range, rename: dict[str, str] | None = None) -> None:
    for folder in sorted((ARCHIVE / world).glob("*/seed=*")):
        if int(folder.name.split("=")[1]) not in seeds:
            continue
        condition = (rename or {}).get(folder.parent.name, folder.parent.name)
        (to / condition / folder.name).mkdir(parents=True)
        for name in TABLES:
            shutil.copy(folder / name, to / condition / folder.name / name)


def test_the_confirmatory_report_compares_its_seeds_with_its_worlds_exploratory_ones(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # must catch: the comparison read before all of the plan's trials are in, left out of
    # the confirmatory report, written into every report, or made against the first
    # world's experiment (another world: refused)
    from mrbench.report import confirm

    results = tmp_path / "results"
    plan_none = {"curriculum=none": "curriculum=none,train.steps=40000"}
    _copy("paper_world", results / "confirm", range(3), plan_none)
    _copy("paper_world", results / "paper_world", range(3))
    _copy("curriculum", results / "curriculum", range(3))
    found = load([results])
    # seeds 0-2, none of the plan's 10-19: nothing is compared
    (tmp_path / "early").mkdir()
    (early,) = fresh_seeds.write(found["confirm"], found, tmp_path / "early")
    assert "Not compared yet: 0 of the plan's 20 trials are complete." in early.read_text()
    assert "| curriculum=slow_first |" not in early.read_text()
    report(found["confirm"], tmp_path / "early_report", others=found)
    made = {p.name for p in (tmp_path / "early_report").iterdir()}
    assert made == {"summary.md", "plan_tests.md", "against_exploratory.md"}  # no figure
    assert (
        "0 of 20 complete. Nothing on them"
        in (tmp_path / "early_report" / "summary.md").read_text()
    )
    monkeypatch.setattr(confirm, "complete", lambda exp: (20, 20))  # as if all were in
    report(found["confirm"], tmp_path / "out" / "confirm", others=found)
    summary_md = (tmp_path / "out" / "confirm" / "summary.md").read_text()
    assert "**The confirmatory verdicts are in plan_tests.md**" in summary_md  # not its own
    text = (tmp_path / "out" / "confirm" / "against_exploratory.md").read_text()
    assert "# `confirm`, the confirmatory seeds, against the exploratory seeds" in text
    assert "`confirm` against `paper_world`" not in text  # compare's own title is replaced
    assert "MINE: `confirm`, seeds 0, 1, 2; REF: `paper_world`, seeds 0, 1, 2." in text
    assert "| curriculum=none (MINE: curriculum=none,train.steps=40000) |" in text
    assert "| curriculum=slow_first |" in text
    assert "| **differs** |" not in text  # the same tables on both sides
    assert (tmp_path / "out" / "confirm" / "fig9_compare.png").stat().st_size > 0
    # pooled: 3 + 3 trials per condition, the plan's no-curriculum ones cut to 30,000 steps
    assert "(n = none 6, slow_first 6)" in text
    assert "P(curriculum learns faster) = " in text and "n = 6 vs 6" in text
    # the exploratory world's report, its figures and summary.md left out (test_report.py)
    monkeypatch.setattr(build, "_draw_and_write", lambda *args: None)
    report(found["paper_world"], tmp_path / "out" / "paper_world", others=found)
    assert (tmp_path / "out" / "paper_world" / "plan_tests.md").exists()
    assert not (tmp_path / "out" / "paper_world" / "against_exploratory.md").exists()
    # beside the first world only: nothing to compare with, and it says why
    alone = {"confirm": found["confirm"], "curriculum": found["curriculum"]}
    (tmp_path / "alone").mkdir()
    (written,) = fresh_seeds.write(found["confirm"], alone, tmp_path / "alone")
    text = written.read_text()
    assert "Not compared: curriculum: condition" in text and "another world" in text

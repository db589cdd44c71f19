"""The README's results at a glance quote the committed reports: a number left there from an
older report, or mistyped, matches no committed report (summary.md, plan_tests.md) and fails."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NUMBER = r"[+\-−]?\d+(?:\.\d+)?"
INTERVAL = re.compile(rf"({NUMBER}) \[({NUMBER}), ({NUMBER})\]")  # 201.0 [165.7, 245.0]
BAND = re.compile(r"(\d+\.\d+)[^()\d]*\(lower band (\d+\.\d+)\)")  # 0.88 … (lower band 0.53)
CHANCE = re.compile(r"P\(curriculum (?:learns faster|> no curriculum|higher)\) = (\d\.\d+)")


def value(s: str) -> str:
    """A number as printed, signs written one way: `−2.4`, `-2.4` → `-2.4`; `+9.6` → `9.6`."""
    return str(float(s.replace("−", "-")))


def quoted(text: str) -> set[tuple[str, ...]]:
    """Every interval, lower band and P(curriculum …) in text."""
    out = {("interval", *map(value, m)) for m in INTERVAL.findall(text)}
    out |= {("band", *map(value, m)) for m in BAND.findall(text)}
    return out | {("chance", value(m)) for m in CHANCE.findall(text)}


def glance() -> str:
    """The README's section "Results at a glance", up to the next heading."""
    readme = (ROOT / "README.md").read_text()
    assert "## Results at a glance" in readme, "the README lost its section Results at a glance"
    return readme.split("## Results at a glance", 1)[1].split("\n## ", 1)[0]


def test_the_readmes_results_are_quoted_from_a_committed_report() -> None:
    section = glance()
    found = quoted(section)
    assert len(found) >= 7  # (a)'s and (b)'s intervals in both worlds, (c)'s P
    reports = set().union(*(quoted(p.read_text()) for p in ROOT.glob("reports/*/*.md")))
    assert not sorted(found - reports)


def test_the_readmes_mutation_count_is_the_recorded_one() -> None:
    """`make mutate` rewrites reports/dev/mutations.json; a README left at an older count
    (or a count of caught that is not every mutation) fails."""
    import json

    recorded = json.loads((ROOT / "reports/dev/mutations.json").read_text())
    said = re.findall(r"mutations\.json`: all (\d+) caught", (ROOT / "README.md").read_text())
    assert said == [str(recorded["of"])] and recorded["caught"] == recorded["of"]

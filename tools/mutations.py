"""Named mutations of the world, the learner, the trial loop, the metrics and the verdicts:
each one small wrong change, applied to a copy of the tree, against the tests that should
notice it, read from tools/mutations.yaml. `make mutate` runs them all and writes
reports/dev/mutations.json.

A mutation survives when its tests still pass: either a test is missing, or the change
does not change behaviour (an equivalent mutant); its `equivalent` field says why.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent


DATA = ROOT / "tools" / "mutations.yaml"
OUT = ROOT / "reports" / "dev" / "mutations.json"


@dataclass(frozen=True)
class Mutation:
    name: str
    path: str  # relative to the repository
    old: str  # must occur exactly once
    new: str
    tests: tuple[str, ...]  # pytest node ids or files that should fail
    equivalent: str | None = None  # why it cannot change behaviour, where judged so


def load(path: Path = DATA) -> list[Mutation]:
    """The mutations of the data file, names unique."""
    rows = yaml.safe_load(path.read_text())
    found = [Mutation(**(r | {"tests": tuple(r["tests"])})) for r in rows]
    names = [m.name for m in found]
    if len(set(names)) != len(names):
        raise SystemExit(f"{path}: a mutation name occurs twice")
    return found


def stale(m: Mutation) -> str | None:
    """Why the mutation no longer applies to the tree (its line gone or doubled), or None."""
    target = ROOT / m.path
    if not target.is_file():
        return f"{m.path}: no such file"
    count = target.read_text().count(m.old)
    return None if count == 1 else f"{m.path}: the line to change occurs {count} times, not once"


def digest(m: Mutation) -> str:
    """The hash of the target file and of the test files that should catch the change: a
    row of mutations.json holds for these contents only (a test moved behind `slow` or
    rewritten makes its rows run again)."""
    files = [m.path, *sorted({t.split("::")[0] for t in m.tests})]
    h = hashlib.sha256()
    for name in files:
        h.update(name.encode() + b"\0" + (ROOT / name).read_bytes())
    return h.hexdigest()[:16]


# The copy itself must pass: the same harness with no change at all, on these tests.
CONTROL = Mutation(
    "control: no change",
    "mrbench/learn/dqn.py",
    "        return self.learn_steps > self.warmup",
    "        return self.learn_steps > self.warmup",
    ("tests/test_rules.py", "tests/test_config.py", "tests/test_dqn.py"),
)


def run_one(m: Mutation, python: str) -> dict[str, object]:
    """Apply `m` to a copy of mrbench/ and tests/ (results/ linked in), run its tests
    there, restore nothing (the copy goes); caught when the tests fail."""
    with tempfile.TemporaryDirectory(prefix="mrbench-mutant-") as tmp:
        for part in ("mrbench", "tests", "pyproject.toml"):
            src = ROOT / part
            if src.is_dir():  # no bytecode caches: the mutant's own source is what runs
                shutil.copytree(src, Path(tmp) / part, ignore=shutil.ignore_patterns("__pycache__"))
            else:
                shutil.copy(src, Path(tmp) / part)
        if (ROOT / "results").is_dir():  # the archive the report's tests read, never write
            (Path(tmp) / "results").symlink_to(ROOT / "results")
        target = Path(tmp) / m.path
        text = target.read_text()
        if text.count(m.old) != 1:
            return {
                "name": m.name,
                "status": "stale",
                "why": f"{m.path}: the line to change is gone",
            }
        target.write_text(text.replace(m.old, m.new))
        env = os.environ | {"PYTHONPATH": tmp}
        started = time.monotonic()
        done = subprocess.run(
            [python, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *m.tests],
            cwd=tmp,
            env=env,
            capture_output=True,
            text=True,
        )
        caught = done.returncode != 0
        return {
            "name": m.name,
            "status": "caught" if caught else ("equivalent" if m.equivalent else "survived"),
            "tests": list(m.tests),
            "seconds": round(time.monotonic() - started, 1),
            "file": digest(m),
        }


def main() -> int:
    """`python tools/mutations.py [WORD]`: every mutation, or those whose name has WORD. A
    partial run keeps the last run's rows of the others only where their target file and
    tests are unchanged since (`digest`), and runs the rest again: no row outlives its code. A
    mutation whose line is gone fails the run before any is tried."""
    only = sys.argv[1] if len(sys.argv) > 1 else None
    mutations = load()
    gone = [(m.name, why) for m in mutations if (why := stale(m))]
    if gone:
        for name, why in gone:
            print(f"stale: {name}: {why}", file=sys.stderr)
        print(f"{len(gone)} stale mutation(s) in {DATA.name}: fix or remove them", file=sys.stderr)
        return 2
    control = run_one(CONTROL, sys.executable)
    if control["status"] == "caught":
        print("the unchanged copy fails its tests: no score", file=sys.stderr)
        return 2
    kept: dict[str, dict] = {}
    if only is not None and OUT.is_file():
        kept = {r["name"]: r for r in json.loads(OUT.read_text())["mutations"]}
    rows = []
    for m in mutations:
        row = kept.get(m.name)
        if only is not None and only not in m.name and row and row.get("file") == digest(m):
            rows.append(row)  # the last run's, on the same file
            continue
        row = run_one(m, sys.executable)
        print(f"{row['status']:>10}  {m.name}", flush=True)
        rows.append(row)
    caught = sum(r["status"] == "caught" for r in rows)
    judged = sum(r["status"] in ("caught", "equivalent") for r in rows)
    score = {
        "caught": caught,
        "of": len(rows),
        "caught_or_equivalent": judged,
        "control": control,
        "mutations": rows,
    }
    OUT.write_text(json.dumps(score, indent=2) + "\n")
    print(f"{caught} of {len(rows)} caught ({judged} with the equivalent ones)")
    return 0 if judged == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())

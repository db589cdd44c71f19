"""Named mutations of the world, the learner, the trial loop, the metrics and the verdicts:
each one small wrong change, applied to a copy of the tree, against the tests that should
notice it. `make mutate` runs them all and writes reports/dev/mutations.json.

A mutation survives when its tests still pass: either a test is missing, or the change
does not change behaviour (an equivalent mutant); `EQUIVALENT` names those judged so, why.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutation:
    name: str
    path: str  # relative to the repository
    old: str  # must occur exactly once
    new: str
    tests: tuple[str, ...]  # pytest node ids or files that should fail


MUTATIONS = (
    Mutation(
        "no profit sharing at a collision",
        "mrbench/learn/dqn.py",
        "            self.replay.share_profit(reward, self.ps_k, self.ps_beta)",
        "            pass",
        ("tests/test_trial.py", "tests/test_dqn.py"),
    ),
    Mutation(
        "a collision in training is never restarted",
        "mrbench/env/multi_robot.py",
        "                    self.world.restart(i)",
        "                    pass",
        ("tests/test_env.py", "tests/test_rules.py"),
    ),
    Mutation(
        "the frozen robot acts in learning mode",
        "mrbench/trial/loop.py",
        "    modes = {a: Mode.LEARNING if a in stage.learning else Mode.FROZEN for a in stage.present}",  # noqa: E501
        "    modes = {a: Mode.LEARNING for a in stage.present}",
        ("tests/test_trial.py",),
    ),
    Mutation(
        "a collision bootstraps (not terminal)",
        "mrbench/learn/dqn.py",
        "            y = rewards + self.gamma * (1.0 - dones) * best",
        "            y = rewards + self.gamma * best",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "updates start one step late",
        "mrbench/learn/dqn.py",
        "        return self.learn_steps > self.warmup",
        "        return self.learn_steps > self.warmup + 1",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "a head-on crossing counts as an overtake",
        "mrbench/trial/metrics.py",
        "                if forward[pair[0]] and forward[pair[1]]:",
        "                if True:",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "the restart turns away from the road",
        "mrbench/sim/world.py",
        "            turn = self.rotate if left > right else -self.rotate  # ties turn clockwise",
        "            turn = -self.rotate if left > right else self.rotate",
        ("tests/test_world.py",),
    ),
    Mutation(
        "the clockwise restart reads the island on the left",
        "mrbench/sim/world.py",
        "        score = np.where((left == 0) & (right > 0), road, -1e9 + right - left)",
        "        score = np.where((right == 0) & (left > 0), road, -1e9 + left - right)",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "a contact is charged to both under maker",
        "mrbench/sim/world.py",
        '                charged = makers if self.contact == "maker" else (int(i), int(j))',
        "                charged = (int(i), int(j))",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "verdict (c) reversed",
        "mrbench/report/summary.py",
        '    return ("reproduced" if comp.probability > 0.5 else "not reproduced"), numbers',
        '    return ("reproduced" if comp.probability < 0.5 else "not reproduced"), numbers',
        ("tests/test_report.py",),
    ),
    Mutation(
        "verdict (a) always reproduced",
        "mrbench/report/collisions.py",
        "    if walls and robots:",
        "    if True:",
        ("tests/test_report.py",),
    ),
    Mutation(
        "verdict (b) reproduced on any mean",
        "mrbench/report/summary.py",
        "    if (lows > 0).any():",
        "    if (means >= 0).any():",
        ("tests/test_report.py",),
    ),
    Mutation(
        "Fig. 6 counts a contact twice",
        "mrbench/report/collisions.py",
        '    return train["robot"].astype(float) / 2, False',
        '    return train["robot"].astype(float), False',
        ("tests/test_report.py",),
    ),
    Mutation(
        "γ changed in conf/",
        "mrbench/conf/agent/dqn.yaml",
        "gamma: 0.95 ",
        "gamma: 0.99 ",
        ("tests/test_config.py",),
    ),
    Mutation(
        "the target refreshes every 500 updates",
        "mrbench/conf/agent/dqn.yaml",
        "target_update: 100 ",
        "target_update: 500 ",
        ("tests/test_config.py",),
    ),
)

EQUIVALENT: dict[str, str] = {}  # mutation name → why it cannot change behaviour
# The copy itself must pass: the same harness with no change at all, on these tests.
CONTROL = Mutation(
    "control: no change",
    "mrbench/learn/dqn.py",
    "        return self.learn_steps > self.warmup",
    "        return self.learn_steps > self.warmup",
    ("tests/test_rules.py", "tests/test_config.py", "tests/test_dqn.py"),
)


def run_one(m: Mutation, python: str) -> dict[str, object]:
    """Apply `m` to a copy of mrbench/ and tests/, run its tests there, restore nothing
    (the copy goes); caught when the tests fail."""
    with tempfile.TemporaryDirectory(prefix="mrbench-mutant-") as tmp:
        for part in ("mrbench", "tests", "pyproject.toml"):
            src = ROOT / part
            (shutil.copytree if src.is_dir() else shutil.copy)(src, Path(tmp) / part)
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
            "status": "caught"
            if caught
            else ("equivalent" if m.name in EQUIVALENT else "survived"),
            "tests": list(m.tests),
            "seconds": round(time.monotonic() - started, 1),
        }


def main() -> int:
    """`python tools/mutations.py [WORD]`: every mutation, or those whose name has WORD
    (then nothing is written)."""
    only = sys.argv[1] if len(sys.argv) > 1 else None
    out = ROOT / "reports" / "dev" / "mutations.json"
    control = run_one(CONTROL, sys.executable)
    if control["status"] == "caught":
        print("the unchanged copy fails its tests: no score", file=sys.stderr)
        return 2
    rows = []
    for m in (m for m in MUTATIONS if only is None or only in m.name):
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
    if only is None:
        out.write_text(json.dumps(score, indent=2) + "\n")
    print(f"{caught} of {len(rows)} caught ({judged} with the equivalent ones)")
    return 0 if judged == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())

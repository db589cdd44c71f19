"""The test-run protocol of §4.1: greedy runs from the Fig. 5 starts, 10 worlds in lockstep.

The generator of test run j at evaluation k depends only on (k, j), never on the trial's
seed or condition, so every trial is evaluated from the same starts, jitters and noise.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Final

import numpy as np

from mrbench.env import MultiRobotEnv
from mrbench.learn.dqn import DQNAgent
from mrbench.metrics import Overtakes

EVAL_ENTROPY: Final[int] = 0x5EED_E7A1  # root of every evaluation generator


def eval_seed(k: int, j: int) -> int:
    """The seed of test run j at evaluation k: the same in every trial."""
    return int(np.random.SeedSequence([EVAL_ENTROPY, k, j]).generate_state(1)[0])


class Evaluator:
    """`runs` test worlds for one set of present robots, built once and reused."""

    def __init__(self, cfg: Any, present: tuple[str, ...] | list[str], runs: int) -> None:
        self.present = list(present)
        self.envs = [MultiRobotEnv(cfg, mode="test", agents=self.present) for _ in range(runs)]
        speeds = {a: float(cfg.robots.agents[a]) for a in self.present}
        self.speeds = speeds
        self.length = self.envs[0].arena.length

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def run(self, k: int, learners: Mapping[str, DQNAgent]) -> list[dict[str, Any]]:
        """Evaluation k: every test run to its end; one row per run."""
        obs, last, rows, counters = [], [], [], []
        for j, env in enumerate(self.envs):
            o, infos = env.reset(seed=eval_seed(k, j))
            counter = Overtakes(self.speeds, self.length)
            counter.reset(infos)
            obs.append(o)
            last.append(infos)
            counters.append(counter)
            rows.append(
                {"run": j, "steps": 0, "ended_by": "", "end": "none"}
                | {f"reward_{a}": 0.0 for a in self.present}
            )
        alive = list(range(len(self.envs)))
        while alive:
            actions = {
                a: learners[a].greedy(np.stack([obs[j][a] for j in alive]))  # (n, 2, H, W) uint8
                for a in self.present
            }
            still = []
            for n, j in enumerate(alive):
                o, rewards, terms, truncs, infos = self.envs[j].step(
                    {a: int(actions[a][n]) for a in self.present}
                )
                obs[j], last[j] = o, infos
                counters[j].update(infos)
                row = rows[j]
                row["steps"] += 1
                for a in self.present:
                    row[f"reward_{a}"] += rewards[a]
                    if infos[a]["collision"] and not row["ended_by"]:
                        row["ended_by"], row["end"] = a, infos[a]["collision"]
                if not any(terms.values()) and not any(truncs.values()):
                    still.append(j)
            alive = still
        for row, infos, counter in zip(rows, last, counters, strict=True):
            for a in self.present:
                row[f"distance_{a}"] = infos[a]["s"]
                row[f"laps_{a}"] = math.floor(infos[a]["s"] / self.length)
            row["overtakes"] = counter.total
        return rows

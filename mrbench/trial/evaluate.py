"""The test-run protocol of §4.1: greedy runs from the Fig. 5 starts, 10 worlds in lockstep.

The generator of test run j at evaluation k depends only on (k, j), never on the trial's
seed or condition, so every trial is evaluated from the same starts, jitters and noise.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from mrbench.env.multi_robot import MultiRobotEnv, step_all
from mrbench.learn.dqn import DQNAgent
from mrbench.trial.metrics import Overtakes, Passes, speeds_of

EVAL_ENTROPY: Final[int] = 0x5EED_E7A1  # root of every evaluation generator


def eval_seed(k: int, j: int) -> int:
    """The seed of test run j at evaluation k: the same in every trial."""
    return int(np.random.SeedSequence([EVAL_ENTROPY, k, j]).generate_state(1)[0])


@dataclass
class Trace:
    """Every step of every test run of one evaluation; steps after a run ended are NaN/0."""

    agents: list[str]
    steps: np.ndarray  # (R,) int: steps survived
    poses: np.ndarray  # (R, T+1, N, 3) float32 x, y, yaw; row 0 is the start
    sensors: np.ndarray  # (R, T+1, N, K) float32 m
    images: np.ndarray  # (R, T+1, N, H, W) uint8: each robot's current camera image
    collisions: list[list[tuple[int, str, str]]]  # per run: (step, agent, wall/robot)

    @classmethod
    def empty(cls, agents: list[str], runs: int, steps: int, sensors: int, shape: tuple) -> Trace:
        n = len(agents)
        return cls(
            agents,
            np.zeros(runs, np.int64),
            np.full((runs, steps + 1, n, 3), np.nan, np.float32),
            np.full((runs, steps + 1, n, sensors), np.nan, np.float32),
            np.zeros((runs, steps + 1, n, *shape), np.uint8),
            [[] for _ in range(runs)],
        )

    def record(self, j: int, t: int, obs: dict, infos: dict) -> None:
        for i, a in enumerate(self.agents):
            self.poses[j, t, i] = infos[a]["pose"]
            self.sensors[j, t, i] = infos[a]["sensors"]
            self.images[j, t, i] = obs[a][0]
            if infos[a]["collision"]:
                self.collisions[j].append((t, a, infos[a]["collision"]))
        self.steps[j] = t


def ended_by(present: list[str], infos: dict[str, dict]) -> dict[str, str]:
    """Who ended a test run at this step: for a robot–robot contact the robots that moved
    into the other ("+"-joined) and the one they met; else the first robot that collided."""
    hit = [a for a in present if infos[a]["collision"]]
    if not hit:
        return {}
    makers = [a for a in present if infos[a]["made"]]
    if makers and any(infos[a]["collision"] == "robot" for a in hit):
        met = {b for a in makers for b in infos[a]["touched"]} - set(makers)
        partner = "+".join(a for a in present if a in met)
        return {"ended_by": "+".join(makers), "partner": partner, "end": "robot"}
    return {"ended_by": hit[0], "partner": "", "end": str(infos[hit[0]]["collision"])}


class Evaluator:
    """`runs` test worlds for one set of present robots, built once and reused."""

    def __init__(self, cfg: Any, present: tuple[str, ...] | list[str], runs: int) -> None:
        self.present = list(present)
        self.envs = [MultiRobotEnv(cfg, mode="test", agents=self.present) for _ in range(runs)]
        self.speeds = speeds_of(cfg.robots, self.present)
        self.length = self.envs[0].arena.length
        self.arena = self.envs[0].arena
        self.ahead = float(cfg.robots.diameter)  # a pass is confirmed one body ahead

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def run(
        self, k: int, learners: Mapping[str, DQNAgent], trace: bool = False
    ) -> tuple[list[dict[str, Any]], Trace | None]:
        """Evaluation k: every test run to its end; one row per run, and the whole runs
        step by step when `trace` (for trajectories and recordings)."""
        obs, last, rows, counters, passes = [], [], [], [], []
        env0, traced = self.envs[0], None
        if trace:
            frame = env0.observation_space(self.present[0]).shape[1:]  # (H, W)
            sensors = len(env0.scene.sensor_angles)
            traced = Trace.empty(self.present, len(self.envs), env0.max_steps, sensors, frame)
        for j, env in enumerate(self.envs):
            o, infos = env.reset(seed=eval_seed(k, j))
            counter = Overtakes(self.speeds, self.length)
            counter.reset(infos)
            passing = Passes(self.speeds, self.arena, self.ahead)
            passing.reset(infos)
            passes.append(passing)
            obs.append(o)
            last.append(infos)
            counters.append(counter)
            if traced is not None:
                traced.record(j, 0, o, infos)
            rows.append(
                {"run": j, "steps": 0, "ended_by": "", "partner": "", "end": "none"}
                | {f"reward_{a}": 0.0 for a in self.present}
            )
        alive = list(range(len(self.envs)))
        while alive:
            actions = {
                a: learners[a].greedy(np.stack([obs[j][a] for j in alive]))  # (n, 2, H, W) uint8
                for a in self.present
            }
            still = []
            steps = step_all(
                [self.envs[j] for j in alive],
                [{a: int(actions[a][n]) for a in self.present} for n in range(len(alive))],
            )
            for j, (o, rewards, terms, truncs, infos) in zip(alive, steps, strict=True):
                obs[j], last[j] = o, infos
                counters[j].update(infos)
                passes[j].update(infos)
                row = rows[j]
                row["steps"] += 1
                if traced is not None:
                    traced.record(j, row["steps"], o, infos)
                for a in self.present:
                    row[f"reward_{a}"] += rewards[a]
                if not row["ended_by"]:
                    row |= ended_by(self.present, infos)
                if not any(terms.values()) and not any(truncs.values()):
                    still.append(j)
                else:
                    passes[j].close(infos)
            alive = still
        for row, infos, counter, passing in zip(rows, last, counters, passes, strict=True):
            for a in self.present:
                row[f"distance_{a}"] = infos[a]["s"]
                row[f"laps_{a}"] = math.floor(infos[a]["s"] / self.length)
            row["overtakes"] = counter.total
            row["passes"] = passing.total  # confirmed passes (Passes), verdict (b)
        return rows, traced

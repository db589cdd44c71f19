"""What a trial counts: overtakes along the centre line, and per-window training metrics."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def speeds_of(robots: Any, present: list[str] | tuple[str, ...]) -> dict[str, float]:
    """Each present robot's speed factor (`robots.agents`), as overtakes compare them."""
    return {a: float(robots.agents[a]) for a in present}


class Overtakes:
    """Counts how often a fast robot's unwrapped arc length passes a slow robot's.

    With d = s_fast − s_slow (absolute, unwrapped), each new multiple of the lap length L
    that d reaches is one overtake; jitter back and forth across a crossing counts once.
    Only a pass in the same direction counts: both robots went clockwise in the step that
    crossed (a head-on pass of robots going opposite ways is used up, not counted).
    The slow robots are those with the smallest speed factor; if all are equal, none.
    """

    def __init__(self, speeds: dict[str, float], length: float) -> None:
        low = min(speeds.values())
        slow = [a for a, v in speeds.items() if v == low and low < max(speeds.values())]
        fast = [a for a in speeds if a not in slow]
        self.pairs = [(f, s) for f in fast for s in slow]
        self.length = length
        self.origin: dict[str, float] = {}
        self.best: dict[tuple[str, str], int] = {}
        self.last: dict[str, float] = {}  # each robot's unwrapped s at the previous step
        self.counted = 0  # overtakes since the reset

    def reset(self, infos: dict[str, dict]) -> None:
        """Start counting from the poses of a reset: `arc` is each robot's s(x, y) there."""
        self.origin = {a: info["arc"] for a, info in infos.items()}
        self.last = {a: info["s"] for a, info in infos.items()}
        self.counted = 0
        for pair in self.pairs:
            self.best[pair] = self._floor(pair, infos)

    def _floor(self, pair: tuple[str, str], infos: dict[str, dict]) -> int:
        f, s = pair
        d = (self.origin[f] + infos[f]["s"]) - (self.origin[s] + infos[s]["s"])
        return math.floor(d / self.length)

    def update(self, infos: dict[str, dict]) -> int:
        """Track one step; return the overtakes it completed."""
        new = 0
        forward = {a: infos[a]["s"] > last for a, last in self.last.items()}
        for pair in self.pairs:
            level = self._floor(pair, infos)
            if level > self.best[pair]:
                if forward[pair[0]] and forward[pair[1]]:
                    new += level - self.best[pair]
                self.best[pair] = level
        self.last = {a: infos[a]["s"] for a in self.last}
        self.counted += new
        return new

    def state_dict(self) -> dict[str, Any]:
        return {
            "origin": dict(self.origin),
            "best": [self.best[p] for p in self.pairs],
            "last": dict(self.last),
            "counted": self.counted,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.origin = dict(state["origin"])
        self.best = dict(zip(self.pairs, state["best"], strict=True))
        self.last = dict(state["last"])
        self.counted = int(state["counted"])

    @property
    def total(self) -> int:
        return self.counted


class Window:
    """Training metrics over one window of train.window steps (Fig. 6: collisions per window)."""

    def __init__(self, agents: tuple[str, ...] | list[str]) -> None:
        self.agents = list(agents)
        self.steps = 0
        self.wall = dict.fromkeys(self.agents, 0)
        self.robot = dict.fromkeys(self.agents, 0)
        self.made = dict.fromkeys(self.agents, 0)  # contacts each robot moved into
        self.contacts = 0  # robot–robot contacts, each counted once
        self.reward = dict.fromkeys(self.agents, 0.0)
        self.progress = dict.fromkeys(self.agents, 0.0)
        self.losses: dict[str, list[float]] = {a: [] for a in self.agents}
        self.overtakes = 0

    def add(
        self,
        rewards: dict[str, float],
        infos: dict[str, dict],
        before: dict[str, float],
        losses: dict[str, float | None],
        overtakes: int,
    ) -> None:
        self.steps += 1
        for a in self.agents:
            hit = infos[a]["collision"]
            if hit == "wall":
                self.wall[a] += 1
            elif hit == "robot":
                self.robot[a] += 1
            self.made[a] += len(infos[a]["made"])
            self.contacts += sum(a < other for other in infos[a]["touched"])
            self.reward[a] += rewards[a]
            self.progress[a] += infos[a]["s"] - before[a]
            if losses.get(a) is not None:
                self.losses[a].append(losses[a])
        self.overtakes += overtakes

    def row(self, **context: Any) -> dict[str, Any]:
        """One row of train.csv; `context` adds the step counters and stage."""
        row: dict[str, Any] = dict(context)
        row["steps"] = self.steps
        row["wall"] = sum(self.wall.values())
        row["robot"] = sum(self.robot.values())  # robots charged with a contact
        row["contacts"] = self.contacts
        row["overtakes"] = self.overtakes
        for a in self.agents:
            row[f"wall_{a}"] = self.wall[a]
            row[f"robot_{a}"] = self.robot[a]
            row[f"made_{a}"] = self.made[a]
            row[f"reward_{a}"] = self.reward[a]
            row[f"progress_{a}"] = self.progress[a] / max(self.steps, 1)
            row[f"loss_{a}"] = float(np.mean(self.losses[a])) if self.losses[a] else math.nan
        return row

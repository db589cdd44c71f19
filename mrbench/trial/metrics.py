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


class Passes:
    """Confirmed passes of a fast robot over a slow one in a test run (verdict (b)).

    Positions are `Arena.ray_arc` of each pose, unwrapped step by step, so a corner
    neither collapses nor jumps. With d = p_fast − p_slow, a pass over crossing m is d
    rising from below m·L to m·L + `ahead` (one robot diameter) without falling back below
    m·L and without a contact between the two; a crossing still short of `ahead` when the
    run ends counts if the run did not end in a contact between the two. Only a pass with
    both robots' net progress forward since the crossing counts (a head-on crossing is not
    an overtake). Being passed back re-arms the crossing.
    """

    def __init__(self, speeds: dict[str, float], arena: Any, ahead: float) -> None:
        low = min(speeds.values())
        slow = [a for a, v in speeds.items() if v == low and low < max(speeds.values())]
        self.pairs = [(f, s) for f in speeds if f not in slow for s in slow]
        self.arena, self.length, self.ahead = arena, float(arena.length), float(ahead)
        self.ray: dict[str, float] = {}  # each robot's ray_arc at the previous step
        self.position: dict[str, float] = {}  # unwrapped
        self.pending: dict[tuple[str, str], tuple[int, float, float] | None] = {}
        self.counted = 0

    def _d(self, pair: tuple[str, str]) -> float:
        return self.position[pair[0]] - self.position[pair[1]]

    def reset(self, infos: dict[str, dict]) -> None:
        rays = self._rays(infos)
        self.ray, self.position = dict(rays), dict(rays)
        self.pending = dict.fromkeys(self.pairs)
        self.counted = 0

    def _rays(self, infos: dict[str, dict]) -> dict[str, float]:
        names = list(infos)
        xy = np.array([infos[a]["pose"][:2] for a in names], dtype=np.float64)  # (N, 2)
        return dict(zip(names, map(float, self.arena.ray_arc(xy)), strict=True))

    def _forward(self, pair: tuple[str, str], start: tuple[int, float, float]) -> bool:
        _, fast0, slow0 = start
        return self.position[pair[0]] > fast0 and self.position[pair[1]] >= slow0

    def update(self, infos: dict[str, dict]) -> int:
        """Track one step; return the passes it confirmed."""
        rays = self._rays(infos)
        before = dict(self.position)
        for a, r in rays.items():
            self.position[a] += float(self.arena.arc_step(self.ray[a], r))
        self.ray = rays
        new = 0
        for pair in self.pairs:
            f, s = pair
            d_before, d = before[f] - before[s], self._d(pair)
            crossing = math.floor(d / self.length)
            if crossing > math.floor(d_before / self.length):
                self.pending[pair] = (crossing, before[f], before[s])
            start = self.pending[pair]
            if start is None:
                continue
            if d < start[0] * self.length or s in infos[f]["touched"]:
                self.pending[pair] = None  # fell back behind, or ran into each other
            elif d >= start[0] * self.length + self.ahead:
                new += self._forward(pair, start)
                self.pending[pair] = None
        self.counted += new
        return new

    def close(self, infos: dict[str, dict]) -> int:
        """The run ended at the step of `infos`: a crossing still short of `ahead` counts
        unless the two ran into each other. Returns the passes it added."""
        new = 0
        for pair, start in self.pending.items():
            if start is not None and pair[1] not in infos[pair[0]]["touched"]:
                new += self._forward(pair, start)
            self.pending[pair] = None
        self.counted += new
        return new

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

    def state_dict(self) -> dict[str, Any]:
        """The window so far, as plain numbers (a checkpoint between two window ends)."""
        return {
            "agents": list(self.agents),
            "steps": self.steps,
            "wall": dict(self.wall),
            "robot": dict(self.robot),
            "made": dict(self.made),
            "contacts": self.contacts,
            "reward": {a: float(v) for a, v in self.reward.items()},
            "progress": {a: float(v) for a, v in self.progress.items()},
            "losses": {a: [float(x) for x in v] for a, v in self.losses.items()},
            "overtakes": self.overtakes,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for key, value in state.items():
            setattr(self, key, value)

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

"""How often the clockwise restart's fix changes a training restart's turn: archived trials'
final networks drive greedily in training mode (noise on, each collided robot restarts), and
every restart's turn is computed by both rules, the one at db650e5 (0° allowed, nothing read
ahead; copied below) and the current one; the world follows RULE's.

    python tools/restart_choices.py RULE STEPS SEEDS CONDITION [ARCHIVE]
    python tools/restart_choices.py old 2000 0,1,2,3,4,5,6 none results/paper_world

Numbers as taken: reports/dev/world_readings.md.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import torch

from mrbench.env.multi_robot import MultiRobotEnv
from mrbench.learn.dqn import DQNAgent
from mrbench.retest import retest_config
from mrbench.sim import scene as sim

CURRENT = sim.Scene._clockwise_turn


def turn_at_db650e5(self: sim.Scene, i: int) -> float:
    """The clockwise restart's turn as it was at db650e5, for comparison."""
    steps = max(1, round(2 * math.pi / self.rotate))
    turns = np.array([k * self.rotate for k in range(steps)])
    turns = np.where(turns > math.pi + 1e-9, turns - 2 * math.pi, turns)
    turns = turns[np.argsort(np.abs(turns) + 1e-6 * np.sign(turns), kind="stable")]
    views = np.repeat(self.poses[None], len(turns), axis=0)
    views[:, i, 2] += turns
    raw = self.camera.raw_views(views, i)
    island = raw == self.island_value
    half = island.shape[2] // 2
    left, right = island[:, :, :half].sum((1, 2)), island[:, :, -half:].sum((1, 2))
    road = (raw[:, : raw.shape[1] // 2] == self.road_value).sum((1, 2))
    score = np.where((left == 0) & (right > 0), road, -1e9 + right - left)
    return float(turns[int(np.argmax(score))])


def main() -> None:
    rule, steps, seeds, condition = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
    archive = Path(sys.argv[5] if len(sys.argv) > 5 else "results/paper_world")
    log: list[tuple[float, float, float, float]] = []  # turns, and each heading's way round

    def both(self: sim.Scene, i: int) -> float:
        old, new = turn_at_db650e5(self, i), CURRENT(self, i)
        x, y, yaw = self.poses[i]
        ahead = np.array(
            [[x + 0.01 * math.cos(yaw + t), y + 0.01 * math.sin(yaw + t)] for t in (old, new)]
        )
        s0, s1 = self.arena.arc_length(np.array([x, y])), self.arena.arc_length(ahead)
        ways = [float(w) for w in self.arena.arc_step(s0, s1)]  # > 0: clockwise
        log.append((old, new, *ways))
        return old if rule == "old" else new

    sim.Scene._clockwise_turn = both  # type: ignore[method-assign]
    torch.set_num_threads(1)
    for seed in (int(s) for s in seeds.split(",")):
        folder = archive / f"curriculum={condition}" / f"seed={seed}"
        cfg = retest_config(folder, [])
        networks = torch.load(folder / "checkpoints" / "final.pt", weights_only=True)
        learners = {}
        for a in cfg.robots.agents:
            learners[a] = DQNAgent.from_config(cfg, np.random.default_rng(0))
            learners[a].q.load_state_dict(networks[a])
        env = MultiRobotEnv(cfg, mode="train", agents=list(cfg.robots.agents))
        obs, _ = env.reset(seed=100 + seed)
        start = len(log)
        for _ in range(steps):
            with torch.no_grad():
                acts = {a: int(learners[a].greedy(obs[a][None])[0]) for a in env.agents}
            obs, _, _, _, _ = env.step(acts)
        env.close()
        found = np.array(log[start:]).reshape(-1, 4)
        turns = np.degrees(found[:, :2])
        zero = int(np.sum(np.abs(turns[:, 0]) < 1e-6))
        differ = int(np.sum(np.abs(turns[:, 0] - turns[:, 1]) > 1e-6))
        back = (found[:, 2:] < 0).sum(axis=0)  # headed counterclockwise: old rule, new rule
        print(
            f"{rule} {condition} seed {seed}: {len(turns)} restarts in {steps} steps, "
            f"0° by the db650e5 rule {zero}, the rules differ {differ}, heading "
            f"counterclockwise after it: db650e5 rule {back[0]}, current {back[1]}",
            flush=True,
        )


if __name__ == "__main__":
    main()

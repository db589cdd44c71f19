"""How the clockwise restart's rule changes wall collisions in training, learning left out:
three robots drive the paper's world in training mode (noise on, each collided robot
restarts) under a fixed policy, with the world following each restart rule in turn: the
clockwise one at db650e5 (0° allowed, nothing read ahead; `restart_choices.turn_at_db650e5`),
the current one, and the first world's (`robots.restart.turn=road`). Counts wall collisions
per training window (`train.window` steps), and how many of them came within REPEAT steps of
the same robot's previous restart (it drove into a wall again right after restarting).

    python tools/restart_walls.py POLICY STEPS SEEDS
    python tools/restart_walls.py random 2000 0,1,2,3     # uniform actions, as ε = 1
    python tools/restart_walls.py untrained 2000 0,1,2,3  # greedy on a seed's first networks

Numbers as taken: reports/dev/world_readings.md.
"""

from __future__ import annotations

import sys

import numpy as np
import torch
from restart_choices import CURRENT, turn_at_db650e5

from mrbench.env.multi_robot import make_env
from mrbench.learn.dqn import DQNAgent
from mrbench.sim import scene as sim

REPEAT = 5  # steps after a restart within which a wall collision counts as a repeat
RULES = {"old": "db650e5", "new": "fixed", "road": "first world's"}


def drive(rule: str, policy: str, steps: int, seed: int) -> tuple[float, float]:
    """Wall collisions per window, and the share of them within REPEAT steps of the same
    robot's previous restart."""
    sim.Scene._clockwise_turn = turn_at_db650e5 if rule == "old" else CURRENT  # type: ignore[method-assign]
    road = ["robots.restart.turn=road"] if rule == "road" else []
    env = make_env(["+experiment=paper_world", *road], mode="train")
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    torch.manual_seed(seed)  # untrained networks, the same on every run of this seed
    learners = {a: DQNAgent.from_config(env.cfg, np.random.default_rng(seed)) for a in env.agents}
    since = {a: 10**9 for a in env.agents}  # steps since each robot's last restart
    walls = repeats = 0
    for _ in range(steps):
        if policy == "random":
            acts = {a: int(rng.integers(env.action_space(a).n)) for a in env.agents}
        else:
            with torch.no_grad():
                acts = {a: int(learners[a].greedy(obs[a][None])[0]) for a in env.agents}
        obs, _, _, _, infos = env.step(acts)
        for a in env.agents:
            since[a] += 1
            if infos[a]["collision"] == "wall":
                walls += 1
                repeats += since[a] <= REPEAT
            if infos[a]["collision"] is not None:
                since[a] = 0
    env.close()
    return walls * env.cfg.train.window / steps, repeats / max(walls, 1)


def main() -> None:
    policy, steps, seeds = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    torch.set_num_threads(1)
    for seed in (int(s) for s in seeds.split(",")):
        for rule in RULES:
            per_window, repeat = drive(rule, policy, steps, seed)
            print(
                f"{policy} seed {seed} {RULES[rule]} rule: "
                f"{per_window:.1f} wall collisions / window, {100 * repeat:.0f} % within "
                f"{REPEAT} steps of the robot's previous restart",
                flush=True,
            )


if __name__ == "__main__":
    main()

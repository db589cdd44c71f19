"""The multi-robot corridor as a PettingZoo `ParallelEnv` (§3, §4.1).

`mode="train"` is the continuing task: a collision gives reward D, is reported in the
robot's info and triggers its restart, and nothing ends. `mode="test"` is the test run:
the robots start at the Fig. 5 poses and all stop at the first collision or after
`test.max_steps` steps. One `np.random.Generator`, seeded by `reset(seed=…)`, owns every
random draw.
"""

from __future__ import annotations

from typing import Any, Final

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from mrbench.config import ConfigError, compose
from mrbench.env.reward import Rewards, is_far, reward
from mrbench.env.spaces import action_space_of, observation_space_of
from mrbench.sim.arena import HEADINGS, Arena
from mrbench.sim.scene import Scene, images_of

MODES: Final = ("train", "test")


class MultiRobotEnv(ParallelEnv):
    """Robots named by `cfg.robots.agents` (or the subset `agents`) in `cfg.arena`."""

    metadata: Final = {"name": "mrbench_corridor_v0", "render_modes": []}

    def __init__(
        self,
        cfg: Any,
        mode: str = "train",
        agents: list[str] | tuple[str, ...] | None = None,
        rng: np.random.Generator | None = None,
    ) -> None:
        if mode not in MODES:
            raise ConfigError(f"mode={mode!r} is not allowed: one of {MODES}")
        names = list(agents) if agents is not None else list(cfg.robots.agents)
        for name in names:
            if name not in cfg.robots.agents:
                known = ", ".join(cfg.robots.agents)
                raise ConfigError(f"agents: unknown robot {name!r}; robots.agents has {known}")
        self.cfg, self.mode = cfg, mode
        self.rewards = Rewards.from_config(cfg.reward)  # read at every step: plain floats
        self.max_steps = int(cfg.test.max_steps)
        self.possible_agents: list[str] = names
        self.agents: list[str] = []
        self.arena = Arena.from_config(cfg.arena)
        self.scene = Scene(self.arena, cfg.robots, cfg.camera, names)
        self._obs_space = observation_space_of(cfg)  # (FRAMES, H, W) uint8
        self._act_space = action_space_of(cfg)
        self.rng = rng if rng is not None else np.random.default_rng()  # reset(seed) replaces it
        self.t = 0
        frame = self._obs_space.shape[1:]  # (H, W)
        self._images = np.zeros((len(names), *frame), np.uint8)  # (N, H, W) uint8
        self._arc = np.zeros(len(names))  # wrapped s(x, y) of each robot
        self._travelled = np.zeros(len(names))  # unwrapped arc length since reset

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._act_space

    def close(self) -> None:
        self.scene.close()

    # --- episode -------------------------------------------------------------------------

    def start_poses(self) -> np.ndarray:
        """Which robot takes which Fig. 5 start point, and a jitter (SPEC §2). (N, 3)."""
        # test.heading turns the test runs' starts; training always starts as in Fig. 5
        heading = self.cfg.test.heading if self.mode == "test" else HEADINGS[0]
        starts = self.arena.start_poses(heading)
        n = len(self.possible_agents)
        order = self.rng.permutation(len(starts))[:n]
        test = self.cfg.test
        scale = np.array([test.jitter_xy, test.jitter_xy, np.deg2rad(test.jitter_yaw_deg)])
        return starts[order] + self.rng.uniform(-1.0, 1.0, (n, 3)) * scale

    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.agents = list(self.possible_agents)
        self.t = 0
        self.scene.place(self.start_poses())
        self._images = self.scene.images()
        self._arc = self.arena.arc_length(self.scene.poses[:, :2])
        self._travelled = np.zeros(len(self.agents))
        obs = {a: np.stack([img, img]) for a, img in zip(self.agents, self._images, strict=True)}
        collisions: list[str | None] = [None] * len(self.agents)
        self.scene.contacts = []
        return obs, self._infos(collisions, self.scene.sensors())

    def step(self, actions: dict[str, int]) -> tuple[dict, dict, dict, dict, dict]:
        acts, collisions = self._move(actions)
        return self._observe(acts, collisions, self.scene.images())

    def _actions(self, actions: dict[str, Any]) -> np.ndarray:
        """The live agents' actions as (N,) int64; a clear error for anything else: a step
        before `reset` or after the test run ended, a missing or unknown agent, or an action
        that is not an integer in [0, n) (PettingZoo: one action per live agent)."""
        if not self.agents:
            raise RuntimeError(
                "step() with no live agents: call reset() first (a test run ends at its first "
                "collision or after test.max_steps steps)"
            )
        unknown = [a for a in actions if a not in self.agents]
        missing = [a for a in self.agents if a not in actions]
        if unknown or missing:
            what = f"unknown agent {unknown[0]!r}" if unknown else f"no action for {missing[0]!r}"
            raise ValueError(f"actions: {what}; the live agents are {', '.join(self.agents)}")
        n = int(self._act_space.n)
        out = np.empty(len(self.agents), dtype=np.int64)  # (N,)
        for i, agent in enumerate(self.agents):
            value = actions[agent]
            if isinstance(value, np.ndarray) and value.ndim == 0:
                value = value[()]
            integer = isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)
            if not integer or not 0 <= value < n:
                raise ValueError(
                    f"actions[{agent!r}]={value!r} is not allowed: an integer in [0, {n})"
                )
            out[i] = value
        return out

    def _move(self, actions: dict[str, int]) -> tuple[np.ndarray, list[str | None]]:
        """A step's first half: move, collide, restart (train); no images yet."""
        acts = self._actions(actions)  # (N,) int64
        collisions = self.scene.step(acts, self.rng)
        if self.mode == "train":
            for i, c in enumerate(collisions):
                if c is not None:
                    self.scene.restart(i)
        self.t += 1
        return acts, collisions

    def _observe(
        self, acts: np.ndarray, collisions: list[str | None], images: np.ndarray
    ) -> tuple[dict, dict, dict, dict, dict]:
        """A step's second half, from the new images (N, H, W) uint8: the step's results."""
        restarted = self.mode == "train" and any(c is not None for c in collisions)
        previous, self._images = self._images, images
        self._track_progress()
        sensors = self.scene.sensors()  # (N, 8) m
        infos = self._infos(collisions, sensors)
        obs, rewards = {}, {}
        for i, agent in enumerate(self.agents):
            # A restarted robot begins a new episode: its previous image is its current one.
            prev = self._images[i] if restarted and collisions[i] else previous[i]
            obs[agent] = np.stack([self._images[i], prev])  # (2, H, W) uint8
            rewards[agent] = reward(int(acts[i]), infos[agent]["far"], collisions[i], self.rewards)
        ended = self.mode == "test" and any(c is not None for c in collisions)
        cut = self.mode == "test" and not ended and self.t >= self.max_steps
        terminations = {a: ended for a in self.agents}
        truncations = {a: cut for a in self.agents}
        if ended or cut:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    # --- checkpoints -------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        """Everything a step depends on but the generator, which its owner saves; numpy arrays."""
        return {
            "agents": list(self.agents),
            "t": self.t,
            "poses": self.scene.poses.copy(),
            "images": self._images.copy(),
            "arc": self._arc.copy(),
            "travelled": self._travelled.copy(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.agents = list(state["agents"])
        self.t = int(state["t"])
        self.scene.place(np.asarray(state["poses"]))
        self._images = np.asarray(state["images"]).copy()
        self._arc = np.asarray(state["arc"]).copy()
        self._travelled = np.asarray(state["travelled"]).copy()

    # --- bookkeeping ---------------------------------------------------------------------

    def _track_progress(self) -> None:
        """Unwrap s(x, y): a step moves far less than half a lap."""
        arc = self.arena.arc_length(self.scene.poses[:, :2])
        self._travelled += self.arena.arc_step(self._arc, arc)
        self._arc = arc

    def _infos(self, collisions: list[str | None], sensors: np.ndarray) -> dict[str, dict]:
        """Each robot's info. `collision` is what it is charged with (wall, robot or None);
        `touched` the robots it met this step, `made` those of them it moved into."""
        far_distance = self.rewards.far_distance
        names = self.agents
        touched: list[list[str]] = [[] for _ in names]
        made: list[list[str]] = [[] for _ in names]
        for i, j, makers in self.scene.contacts:
            touched[i].append(names[j])
            touched[j].append(names[i])
            for k in makers:
                made[k].append(names[j if k == i else i])
        return {
            agent: {
                "pose": tuple(float(v) for v in self.scene.poses[i]),
                "collision": collisions[i],
                "sensors": tuple(float(v) for v in sensors[i]),
                "far": is_far(sensors[i], far_distance),
                "s": float(self._travelled[i]),
                "arc": float(self._arc[i]),
                "touched": tuple(touched[i]),
                "made": tuple(made[i]),
            }
            for i, agent in enumerate(self.agents)
        }


def step_all(
    envs: list[MultiRobotEnv], actions: list[dict[str, int]]
) -> list[tuple[dict, dict, dict, dict, dict]]:
    """`env.step` for scenes in lockstep; the ray-cast camera renders them in one call."""
    moved = [env._move(a) for env, a in zip(envs, actions, strict=True)]
    images = images_of([env.scene for env in envs])
    return [
        env._observe(acts, collisions, img)
        for env, (acts, collisions), img in zip(envs, moved, images, strict=True)
    ]


def make_env(
    overrides: list[str] | None = None, mode: str = "train", agents: list[str] | None = None
) -> MultiRobotEnv:
    """Compose `conf/` with `overrides` (Hydra syntax) and build the environment."""
    return MultiRobotEnv(compose(overrides), mode=mode, agents=agents)

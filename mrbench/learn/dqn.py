"""One robot's learner (§2.1, §4.1): ε-greedy acting, replay with profit sharing, DQN updates."""

from __future__ import annotations

import copy
from enum import StrEnum
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from mrbench.env.spaces import action_space_of, observation_space_of
from mrbench.learn.network import QNetwork
from mrbench.learn.optim import RMSpropGraves
from mrbench.learn.replay import ReplayMemory
from mrbench.machine import choose_precision, cpu_info


class Mode(StrEnum):
    LEARNING = "learning"  # ε-greedy, stores experience and updates
    FROZEN = "frozen"  # greedy with fixed parameters (curriculum stage 2)
    GREEDY = "greedy"  # greedy, for test runs


class DQNAgent:
    """Q-network, target network, RMSpropGraves and a replay memory for one robot.

    Its counters (learning steps, updates) and its generator are its own, so a robot's ε
    runs from the step it starts learning and carries over between curriculum stages.
    """

    def __init__(
        self,
        cfg: Any,
        profit_sharing: Any,
        obs_shape: tuple[int, int, int],
        n_actions: int,
        rng: np.random.Generator,
        device: str = "cpu",
    ) -> None:
        self.n_actions, self.rng = n_actions, rng
        # the values read at every step, as plain numbers: an OmegaConf lookup costs
        # ≈ 10 µs, and acting read five of them per robot and step (≈ 10 % of a step
        # without updates, in a profile)
        self.warmup, self.batch_size = int(cfg.warmup), int(cfg.batch_size)
        self.gamma, self.target_update = float(cfg.gamma), int(cfg.target_update)
        eps = cfg.epsilon
        self.eps_start, self.eps_end, self.eps_steps = (
            float(eps.start),
            float(eps.end),
            float(eps.steps),
        )
        self.device = torch.device(device)
        # bf16 (agent.precision=bf16, or auto on a CPU with native bf16): the update's forward
        # and backward of the online network in bf16; acting and TD targets stay fp32 (bf16
        # there was measured to learn worse)
        self.precision, self.precision_reason = choose_precision(
            str(cfg.precision), self.device.type, cpu_info()
        )
        self.bf16 = self.precision == "bf16"
        self.q = QNetwork(obs_shape, n_actions, cfg.network).to(self.device)
        self.target = copy.deepcopy(self.q).requires_grad_(False)
        self.optimizer = RMSpropGraves(self.q.parameters(), **cfg.optimizer)
        self.replay = ReplayMemory(int(cfg.replay_capacity), obs_shape[1:])
        self.ps_k, self.ps_beta = int(profit_sharing.k), float(profit_sharing.beta)
        self.learn_steps = 0  # steps this robot has spent learning, warm-up included
        self.epsilon_from = 0  # the learn_steps at which its ε schedule (re)started
        self.updates = 0

    @classmethod
    def from_config(cls, cfg: Any, rng: np.random.Generator) -> DQNAgent:
        """A robot's learner for a whole composed config: the observation shape, the
        number of actions and the device come from it."""
        obs_shape = observation_space_of(cfg).shape
        n_actions = int(action_space_of(cfg).n)
        return cls(cfg.agent, cfg.reward.profit_sharing, obs_shape, n_actions, rng, str(cfg.device))

    # --- acting --------------------------------------------------------------------------

    @property
    def epsilon(self) -> float:
        """§4.1: linear from `start` to `end` over `steps` of this robot's learning (since
        `restart_epsilon`, where a curriculum stage restarts it)."""
        frac = min(1.0, (self.learn_steps - self.epsilon_from) / self.eps_steps)
        return self.eps_start + (self.eps_end - self.eps_start) * frac

    def restart_epsilon(self) -> None:
        """Start the ε schedule again from `start` (a reading of §4.2's "restarts learning")."""
        self.epsilon_from = self.learn_steps

    @property
    def warming_up(self) -> bool:
        return self.learn_steps < self.warmup

    def act(self, obs: np.ndarray, mode: Mode) -> int:
        """One action for one observation (2, H, W) uint8."""
        if mode is Mode.LEARNING and (self.warming_up or self.rng.random() < self.epsilon):
            return int(self.rng.integers(self.n_actions))
        return int(self.greedy(obs[None])[0])

    @torch.no_grad()
    def greedy(self, obs: np.ndarray) -> np.ndarray:
        """Greedy actions for a batch (N, 2, H, W) uint8 → (N,) int64."""
        q = self.q(torch.from_numpy(obs).to(self.device))
        return q.argmax(dim=1).cpu().numpy()

    # --- learning ------------------------------------------------------------------------

    def observe(
        self, frame: np.ndarray, action: int, reward: float, done: bool, start: bool
    ) -> float | None:
        """Store one learning step's transition, then update once past the warm-up.

        Returns the update's loss, or None during the warm-up.
        """
        self.remember(frame, action, reward, done, start)
        return self.update() if self.update_due else None

    def remember(
        self, frame: np.ndarray, action: int, reward: float, done: bool, start: bool
    ) -> None:
        """Store one learning step's transition (the first half of `observe`).

        `frame` (H, W) uint8 is the current image of the state the action was taken in;
        `done` marks a collision (terminal, eq. 4 shares its reward backwards).
        """
        self.replay.add(frame, action, reward, done, start)
        if done:
            self.replay.share_profit(reward, self.ps_k, self.ps_beta)
        self.learn_steps += 1

    @property
    def update_due(self) -> bool:
        """Past the warm-up, every learning step updates once."""
        return self.learn_steps > self.warmup

    def update(self) -> float:
        """One minibatch step on the Huber loss of eq. 2–3; refresh the target every C."""
        batch = self.replay.sample(self.batch_size, self.rng)
        obs, actions, rewards, next_obs, dones = (t.to(self.device) for t in batch)
        q = self.q(obs, bf16=self.bf16).gather(1, actions[:, None]).squeeze(1)  # (B,) float32
        with torch.no_grad():
            best = self.target(next_obs).max(dim=1).values
            y = rewards + self.gamma * (1.0 - dones) * best
        loss = F.smooth_l1_loss(q, y)  # eq. 3: ½δ² for |δ| < 1, |δ| − ½ otherwise
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.optimizer.step()
        self.count_update()
        return float(loss.detach())

    def count_update(self) -> None:
        """One more update; refresh the target network every C (eq. 2)."""
        self.updates += 1
        if self.updates % self.target_update == 0:
            self.target.load_state_dict(self.q.state_dict())

    # --- checkpoints ---------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        return {
            "q": self.q.state_dict(),
            "target": self.target.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "replay": self.replay.state_dict(),
            "rng": self.rng.bit_generator.state,
            "learn_steps": self.learn_steps,
            "epsilon_from": self.epsilon_from,
            "updates": self.updates,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.q.load_state_dict(state["q"])
        self.target.load_state_dict(state["target"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.replay.load_state_dict(state["replay"])
        self.rng.bit_generator.state = state["rng"]
        self.learn_steps = int(state["learn_steps"])
        self.epsilon_from = int(state.get("epsilon_from", 0))  # checkpoints from before it
        self.updates = int(state["updates"])

"""Several robots' DQN updates as one batched computation (`agent.update_together`).

On a GPU one robot's update (batch 32 of 27 × 48 images) is far too small to fill the
device: kernel launches dominate. Here the learners' parameters, target parameters and
RMSpropGraves state are stacked along a new first axis, each learner's own tensors become
views of its slice (so acting, target refreshes and checkpoints see every change), and one
`torch.func.vmap` computes every robot's loss and gradient at once. Each learner still
draws its own minibatch from its own replay memory with its own generator, so the result
is the separate updates' result up to floating-point rounding. On the CPU it does not pay
(`mrbench bench`, fp32, one core: 36 ms per robot together against 22 ms one by one: vmap
turns the convolutions into grouped ones), so `auto` turns it on for CUDA only.
"""

from __future__ import annotations

import copy

import torch
import torch.nn.functional as F
from torch.func import functional_call, grad_and_value, vmap

from mrbench.learn.dqn import DQNAgent
from mrbench.learn.optim import HYPER_KEYS, STATE_KEYS, rmsprop_graves_

Tensor = torch.Tensor


def _stack_and_share(tensors: list[Tensor]) -> Tensor:
    """Stack tensors (K, …) and make each one (a parameter or an optimizer state) a view
    of its slice."""
    stacked = torch.stack([t.detach() for t in tensors]).contiguous()
    for k, t in enumerate(tensors):
        t.data = stacked[k]
    return stacked


class LearnerGroup:
    """The learners of one curriculum stage, updated together."""

    def __init__(self, learners: list[DQNAgent]) -> None:
        if len({id(a) for a in learners}) < 2:
            raise ValueError("LearnerGroup: needs two or more learners")
        self.learners = learners
        first = learners[0]
        self.base = copy.deepcopy(first.q).to("meta")  # the architecture, no storage
        self.base.channels_last = False  # vmap keeps the standard memory format
        self.names = [name for name, _ in first.q.named_parameters()]
        self.params = {
            n: _stack_and_share([a.q.get_parameter(n) for a in learners]) for n in self.names
        }
        self.targets = {
            n: _stack_and_share([a.target.get_parameter(n) for a in learners]) for n in self.names
        }
        self.state: dict[str, list[Tensor]] = {key: [] for key in STATE_KEYS}
        for n in self.names:
            states = []
            for a in learners:
                param = a.q.get_parameter(n)
                state = a.optimizer.state[param]
                if not state:
                    state.update({key: torch.zeros_like(param) for key in STATE_KEYS})
                states.append(state)
            for key in STATE_KEYS:
                self.state[key].append(_stack_and_share([s[key] for s in states]))
        group = first.optimizer.param_groups[0]
        self.hyper = {k: float(group[k]) for k in HYPER_KEYS}
        self.gamma = first.gamma
        self.bf16 = first.bf16
        self.batch_size = first.batch_size

    def _q(self, params: dict[str, Tensor], obs: Tensor, bf16: bool = False) -> Tensor:
        return functional_call(self.base, params, (obs,), {"bf16": bf16})

    def _loss(self, params: dict[str, Tensor], obs: Tensor, actions: Tensor, y: Tensor) -> Tensor:
        q = self._q(params, obs, self.bf16).gather(1, actions[:, None]).squeeze(1)
        return F.smooth_l1_loss(q, y)  # eq. 3

    def update(self) -> list[float]:
        """One update of every learner (each on its own minibatch); their losses."""
        device = self.learners[0].device
        batches = [a.replay.sample(self.batch_size, a.rng) for a in self.learners]
        obs, actions, rewards, next_obs, dones = (
            torch.stack([b[i] for b in batches]).to(device, non_blocking=True) for i in range(5)
        )  # (K, B, 2, H, W) uint8, (K, B) int64, (K, B) float32, …
        with torch.no_grad():
            best = vmap(self._q)(self.targets, next_obs).max(dim=-1).values  # (K, B)
            y = rewards + self.gamma * (1.0 - dones) * best
        grads, losses = vmap(grad_and_value(self._loss))(self.params, obs, actions, y)
        params = [self.params[n] for n in self.names]
        rmsprop_graves_(params, [grads[n] for n in self.names], *self.state.values(), **self.hyper)
        for learner in self.learners:
            learner.count_update()
        return [float(x) for x in losses.cpu()]


def update_all(learners: list[DQNAgent], group: LearnerGroup | None) -> list[float]:
    """Update each learner once: together where a group holds exactly these learners."""
    if group is not None and [id(a) for a in learners] == [id(a) for a in group.learners]:
        return group.update()
    return [a.update() for a in learners]

"""RMSpropGraves (Graves 2013, eq. 38–41; Chainer's `RMSpropGraves`), the paper's optimizer."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from typing import Any

import torch

STATE_KEYS = ("n", "g", "delta")
HYPER_KEYS = ("lr", "alpha", "momentum", "eps")


class RMSpropGraves:
    """n ← α n + (1−α) g²;  ḡ ← α ḡ + (1−α) g;  Δ ← m Δ − lr g / √(n − ḡ² + ε);  θ ← θ + Δ.

    Not a `torch.optim.Optimizer`: its methods import `torch._dynamo` on first use (they
    are wrapped to keep `torch.compile` out), 1.7 s of every trial process's start, and a
    trial never compiles. The attributes the code reads (`param_groups`, `state`) and the
    checkpoint format of `state_dict` are `torch.optim.Optimizer`'s, so checkpoints saved
    before still load (tests/test_optim.py).
    """

    def __init__(
        self,
        params: Iterable[torch.Tensor],
        *,
        lr: float,
        alpha: float,
        momentum: float,
        eps: float,
    ) -> None:
        """The values come from `conf/agent/dqn.yaml` (`agent.optimizer`), not from here."""
        if lr <= 0 or not 0 <= alpha < 1 or momentum < 0 or eps <= 0:
            raise ValueError(
                f"RMSpropGraves: bad lr={lr}, alpha={alpha}, momentum={momentum}, eps={eps}"
            )
        hyper = {"lr": lr, "alpha": alpha, "momentum": momentum, "eps": eps}
        self.param_groups: list[dict[str, Any]] = [{"params": list(params), **hyper}]
        self.state: defaultdict[torch.Tensor, dict[str, torch.Tensor]] = defaultdict(dict)

    def zero_grad(self, set_to_none: bool = True) -> None:
        for group in self.param_groups:
            for param in group["params"]:
                if set_to_none:
                    param.grad = None
                elif param.grad is not None:
                    param.grad.zero_()

    @torch.no_grad()
    def step(self) -> None:
        for group in self.param_groups:
            params = [p for p in group["params"] if p.grad is not None]
            for param in params:
                if not self.state[param]:
                    self.state[param].update({k: torch.zeros_like(param) for k in STATE_KEYS})
            n, g, delta = ([self.state[p][k] for p in params] for k in STATE_KEYS)
            hyper = {k: group[k] for k in HYPER_KEYS}
            rmsprop_graves_(params, [p.grad for p in params], n, g, delta, **hyper)

    def _params(self) -> list[torch.Tensor]:
        return [p for group in self.param_groups for p in group["params"]]

    def state_dict(self) -> dict[str, Any]:
        """`torch.optim.Optimizer`'s format: each parameter by its index over the groups."""
        index = {id(p): i for i, p in enumerate(self._params())}
        groups, start = [], 0
        for group in self.param_groups:
            size = len(group["params"])
            groups.append(
                {k: group[k] for k in HYPER_KEYS} | {"params": list(range(start, start + size))}
            )
            start += size
        state = {index[id(p)]: dict(s) for p, s in self.state.items() if s}
        return {"state": state, "param_groups": groups}

    def load_state_dict(self, state_dict: dict[str, Any]) -> None:
        """As `torch.optim.Optimizer.load_state_dict`: the saved hyperparameters and state,
        each tensor cast to its parameter's dtype and device."""
        saved = state_dict["param_groups"]
        if [len(g["params"]) for g in saved] != [len(g["params"]) for g in self.param_groups]:
            raise ValueError("RMSpropGraves: the checkpoint's parameter groups differ")
        params = self._params()
        for group, old in zip(self.param_groups, saved, strict=True):
            group.update({k: old[k] for k in HYPER_KEYS})
        self.state = defaultdict(dict)
        for i, s in state_dict["state"].items():
            param = params[int(i)]
            self.state[param] = {
                k: v.to(dtype=param.dtype, device=param.device) for k, v in s.items()
            }


@torch.no_grad()
def rmsprop_graves_(
    params: list[torch.Tensor],
    grads: list[torch.Tensor],
    n: list[torch.Tensor],
    g: list[torch.Tensor],
    delta: list[torch.Tensor],
    *,
    lr: float,
    alpha: float,
    momentum: float,
    eps: float,
) -> None:
    """The update in place on lists of tensors (one fused call per operation): the
    optimizer's step, and the batched update of several robots' stacked parameters."""
    if not params:
        return
    torch._foreach_mul_(n, alpha)
    torch._foreach_addcmul_(n, grads, grads, value=1 - alpha)
    torch._foreach_mul_(g, alpha)
    torch._foreach_add_(g, grads, alpha=1 - alpha)
    denom = torch._foreach_addcmul(n, g, g, value=-1)
    torch._foreach_add_(denom, eps)
    torch._foreach_sqrt_(denom)
    torch._foreach_mul_(delta, momentum)
    torch._foreach_addcdiv_(delta, grads, denom, value=-lr)
    torch._foreach_add_(params, delta)

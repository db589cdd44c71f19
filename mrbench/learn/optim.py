"""RMSpropGraves (Graves 2013, eq. 38–41; Chainer's `RMSpropGraves`), the paper's optimizer."""

from __future__ import annotations

from collections.abc import Callable, Iterable

import torch
from torch.optim import Optimizer


class RMSpropGraves(Optimizer):
    """n ← α n + (1−α) g²;  ḡ ← α ḡ + (1−α) g;  Δ ← m Δ − lr g / √(n − ḡ² + ε);  θ ← θ + Δ."""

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
        super().__init__(params, {"lr": lr, "alpha": alpha, "momentum": momentum, "eps": eps})

    @torch.no_grad()
    def step(self, closure: Callable[[], float] | None = None) -> float | None:
        loss = None
        if closure is not None:
            with torch.enable_grad():
                loss = closure()
        for group in self.param_groups:
            lr, alpha, momentum, eps = group["lr"], group["alpha"], group["momentum"], group["eps"]
            for param in group["params"]:
                if param.grad is None:
                    continue
                grad = param.grad
                state = self.state[param]
                if not state:
                    state["n"] = torch.zeros_like(param)
                    state["g"] = torch.zeros_like(param)
                    state["delta"] = torch.zeros_like(param)
                n, g, delta = state["n"], state["g"], state["delta"]
                n.mul_(alpha).addcmul_(grad, grad, value=1 - alpha)
                g.mul_(alpha).add_(grad, alpha=1 - alpha)
                denom = n.addcmul(g, g, value=-1).add_(eps).sqrt_()
                delta.mul_(momentum).addcdiv_(grad, denom, value=-lr)
                param.add_(delta)
        return loss

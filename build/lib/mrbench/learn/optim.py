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
            params = [p for p in group["params"] if p.grad is not None]
            for param in params:
                if not self.state[param]:
                    self.state[param].update(
                        n=torch.zeros_like(param),
                        g=torch.zeros_like(param),
                        delta=torch.zeros_like(param),
                    )
            n, g, delta = ([self.state[p][k] for p in params] for k in ("n", "g", "delta"))
            hyper = {k: group[k] for k in ("lr", "alpha", "momentum", "eps")}
            rmsprop_graves_(params, [p.grad for p in params], n, g, delta, **hyper)
        return loss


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

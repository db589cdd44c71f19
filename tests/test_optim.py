"""RMSpropGraves against a hand computation (Graves 2013; Chainer's RMSpropGraves)."""

from __future__ import annotations

import copy
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import torch

from mrbench.learn.optim import RMSpropGraves, rmsprop_graves_


def test_two_steps_match_the_hand_computation() -> None:
    theta = torch.tensor([1.0, -2.0], dtype=torch.float64, requires_grad=True)
    opt = RMSpropGraves([theta], lr=0.1, alpha=0.9, momentum=0.5, eps=0.01)
    grad = torch.tensor([0.5, -1.0], dtype=torch.float64)
    for _ in range(2):
        opt.zero_grad()
        (theta * grad).sum().backward()  # dL/dθ = grad
        opt.step()
    # Step 1: n = 0.1 g² = (0.025, 0.1); ḡ = 0.1 g = (0.05, −0.1)
    #   Δ = −0.1 g / √(n − ḡ² + 0.01) = (−0.05/√0.0325, 0.1/√0.1)
    d1 = (-0.05 / math.sqrt(0.0325), 0.1 / math.sqrt(0.1))
    # Step 2: n = (0.0475, 0.19); ḡ = (0.095, −0.19)
    #   Δ = 0.5 Δ₁ − 0.1 g / √(n − ḡ² + 0.01)
    d2 = (
        0.5 * d1[0] - 0.05 / math.sqrt(0.0475 - 0.095**2 + 0.01),
        0.5 * d1[1] + 0.1 / math.sqrt(0.19 - 0.19**2 + 0.01),
    )
    expected = [1.0 + d1[0] + d2[0], -2.0 + d1[1] + d2[1]]
    assert theta.detach().tolist() == pytest.approx(expected, abs=1e-12)
    assert expected == pytest.approx([0.356878, -1.278651], abs=1e-6)


def test_bad_hyperparameters_are_refused() -> None:
    with pytest.raises(ValueError, match="alpha"):
        RMSpropGraves(
            [torch.zeros(1, requires_grad=True)], lr=0.1, alpha=1.0, momentum=0.0, eps=0.01
        )


class _TorchRMSpropGraves(torch.optim.Optimizer):
    """The optimizer as it was before (a `torch.optim.Optimizer`): checkpoints saved by it
    must load into RMSpropGraves, and both must compute the same steps."""

    def __init__(self, params: list[torch.Tensor], **hyper: float) -> None:
        super().__init__(params, hyper)

    @torch.no_grad()
    def step(self) -> None:  # type: ignore[override]
        group = self.param_groups[0]
        params = [p for p in group["params"] if p.grad is not None]
        for p in params:
            if not self.state[p]:
                self.state[p].update({k: torch.zeros_like(p) for k in ("n", "g", "delta")})
        n, g, delta = ([self.state[p][k] for p in params] for k in ("n", "g", "delta"))
        hyper = {k: group[k] for k in ("lr", "alpha", "momentum", "eps")}
        rmsprop_graves_(params, [p.grad for p in params], n, g, delta, **hyper)


def _net_and_steps(
    opt_class: type, steps: int, state: dict | None = None
) -> tuple[torch.nn.Module, Any]:
    torch.manual_seed(0)
    net = torch.nn.Sequential(torch.nn.Conv2d(2, 4, 3), torch.nn.Flatten(), torch.nn.Linear(64, 3))
    net.to(memory_format=torch.channels_last)  # as the Q-network's convolutions
    opt = opt_class(list(net.parameters()), **HYPER)
    if state is not None:
        opt.load_state_dict(state)
    x = torch.randn(5, 2, 6, 6)
    for _ in range(steps):
        opt.zero_grad(set_to_none=True)
        net(x).square().sum().backward()
        opt.step()
    return net, opt


HYPER = {"lr": 0.01, "alpha": 0.95, "momentum": 0.5, "eps": 1e-4}


def test_it_steps_and_checkpoints_as_the_torch_optimizer_it_replaced() -> None:
    ours, opt = _net_and_steps(RMSpropGraves, 3)
    theirs, ref = _net_and_steps(_TorchRMSpropGraves, 3)
    for a, b in zip(ours.parameters(), theirs.parameters(), strict=True):
        assert torch.equal(a, b)
    saved, expected = opt.state_dict(), ref.state_dict()
    assert saved["param_groups"] == expected["param_groups"]
    assert saved["state"].keys() == expected["state"].keys() == set(range(4))
    for i, s in expected["state"].items():
        assert all(torch.equal(saved["state"][i][k], s[k]) for k in ("n", "g", "delta"))
    # a checkpoint of the old optimizer resumes into the new one, bit for bit (each load
    # from its own copy, as from a file: both optimizers keep the loaded tensors)
    resumed, _ = _net_and_steps(RMSpropGraves, 2, state=copy.deepcopy(ref.state_dict()))
    reference, _ = _net_and_steps(_TorchRMSpropGraves, 2, state=copy.deepcopy(ref.state_dict()))
    for a, b in zip(resumed.parameters(), reference.parameters(), strict=True):
        assert torch.equal(a, b)
    with pytest.raises(ValueError, match="parameter groups"):
        opt.load_state_dict({"state": {}, "param_groups": [{**HYPER, "params": [0]}]})


def test_a_trial_process_never_loads_torchs_compiler(tmp_path: Path) -> None:
    """torch.optim.Optimizer and torch.use_deterministic_algorithms import torch._dynamo
    and torch._inductor (1.7 s of a trial's start); a trial, its updates and a checkpoint
    need neither."""
    code = (
        "import sys, torch; from mrbench.config import compose; "
        "from mrbench.trial import loop; "
        "cfg = compose(['+experiment=tiny', 'train.steps=15']); r = loop.run(cfg); "
        "assert torch.are_deterministic_algorithms_enabled(); "
        "torch.save(r.learners['slow'].state_dict(), sys.argv[1]); "
        "print(sorted(m for m in ('torch._dynamo', 'torch._inductor') if m in sys.modules))"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path / "c.pt")], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.strip() == "[]"

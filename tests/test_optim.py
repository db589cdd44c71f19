"""RMSpropGraves against a hand computation (Graves 2013; Chainer's RMSpropGraves)."""

from __future__ import annotations

import math

import pytest
import torch

from mrbench.learn.optim import RMSpropGraves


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

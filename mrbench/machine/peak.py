"""The matmul peak a floor is taken at, and its samples inside a running trial.

Light on purpose (torch only): a trial process samples the peak too (`run.peak_every`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import torch

PEAK_SEED = 0x9EA4  # the operands' own generator: sampling never moves torch's global one


def operands(dtype: torch.dtype, device: str) -> tuple[torch.Tensor, torch.Tensor]:
    """The peak's two n×n matrices: n = 1024 on a CPU thread, 8192 on a GPU."""
    n = 1024 if device == "cpu" else 8192
    gen = torch.Generator(device=device).manual_seed(PEAK_SEED)
    return tuple(  # type: ignore[return-value]
        torch.randn(n, n, generator=gen, device=device).to(dtype) for _ in range(2)
    )


def flop(a: torch.Tensor) -> int:
    """FLOPs of the square matmul a @ a."""
    return 2 * a.shape[0] ** 3


def sync_of(device: str) -> Callable[[], Any] | None:
    """What waits for the device's queue before and after a timing (None on a CPU)."""
    return torch.cuda.synchronize if device.startswith("cuda") else None


class PeakProbe:
    """The matmul peak sampled between stretches of a trial, so the floor is taken at the
    speed the machine had in the trial's own seconds. A VM's speed drifts by 30 % and more
    within a minute; a peak measured apart from the trial (and as the best of rounds)
    compares the trial's mean speed with the VM's fastest moment."""

    def __init__(
        self,
        dtypes: dict[str, torch.dtype],
        device: str = "cpu",
        every: int = 25,
    ) -> None:
        self.every = every  # trial steps between samples
        self.operands = {k: operands(t, device) for k, t in dtypes.items()}
        self.sync = sync_of(device)
        self.samples: dict[str, list[float]] = {k: [] for k in dtypes}  # GFLOP/s
        self.seconds = 0.0  # spent sampling

    def __call__(self) -> None:
        """One sample of each dtype: the best of three calls in a row (the first brings
        the operands back into cache after the trial's steps)."""
        start = time.perf_counter()
        for name, (a, b) in self.operands.items():
            best = float("inf")
            for _ in range(3):
                if self.sync:
                    self.sync()
                t = time.perf_counter()
                a @ b
                if self.sync:
                    self.sync()
                best = min(best, time.perf_counter() - t)
            self.samples[name].append(flop(a) / best / 1e9)
        self.seconds += time.perf_counter() - start

    def peaks(self) -> dict[str, float]:
        """Each dtype's harmonic mean of its samples: the floor's time at each moment is
        FLOP / peak, so the mean floor over the moments is FLOP / this."""
        return {k: len(v) / sum(1 / x for x in v) for k, v in self.samples.items() if v}

    def best(self) -> dict[str, float]:
        """Each dtype's fastest sample."""
        return {k: max(v) for k, v in self.samples.items() if v}


def peak_dtypes(precision: str) -> dict[str, torch.dtype]:
    """The dtypes a trial's floor needs: fp32, and bf16 where the trial runs in it."""
    return {"fp32": torch.float32} | ({"bf16": torch.bfloat16} if precision == "bf16" else {})

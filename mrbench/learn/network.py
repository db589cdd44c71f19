"""The paper's CNN (§4.1): two conv + max-pool stages, one hidden layer, a Q-value per action."""

from __future__ import annotations

from typing import Any

import torch
from torch import nn


class QNetwork(nn.Module):
    """(N, FRAMES, H, W) uint8 → (N, A) float32 Q-values; sizes from `agent.network`.

    conv filters@kernel² stride 1 → pool → conv → pool → flatten → FC hidden → A, ReLU after
    each hidden stage (SPEC §2). Max-pool and ReLU commute, so pooling first is exact.
    Each max-pool floors by default (`cover_all=false`), so it drops its input's last row or
    column where that is odd, and no Q-value depends on the image's last rows and columns
    (27 × 48 → only 25 × 45 used): `forward` crops them off before the first convolution.
    The Q-values and every gradient are bit for bit those of the whole image
    (tests/test_network.py), and an update costs 0.94 instead of 1.31 GFLOP (`used_shape`;
    `crop = False` computes on the whole image).
    `forward(obs, bf16=True)` runs the convolutions (≈ all the FLOPs) under bf16 autocast and
    the small fully connected head in fp32.
    """

    def __init__(self, in_shape: tuple[int, int, int], n_actions: int, cfg: Any) -> None:
        super().__init__()
        c, f, k, pool = in_shape[0], int(cfg.filters), int(cfg.kernel), int(cfg.pool)
        cover_all = bool(cfg.get("cover_all", False))  # Chainer's max_pooling_2d default
        self.features = nn.Sequential(
            nn.Conv2d(c, f, k),
            nn.MaxPool2d(pool, ceil_mode=cover_all),
            nn.ReLU(),
            nn.Conv2d(f, f, k),
            nn.MaxPool2d(pool, ceil_mode=cover_all),
            nn.ReLU(),
            nn.Flatten(),
        )
        with torch.no_grad():
            flat = self.features(torch.zeros(1, *in_shape)).shape[1]  # what the convolutions leave
        n_convs = sum(isinstance(m, nn.Conv2d) for m in self.features)
        self.used_shape = used_shape(in_shape[1:], k, pool, n_convs, cover_all)
        self.crop = not cover_all  # a pool that covers all reads every row and column
        self.head = nn.Sequential(
            nn.Linear(flat, int(cfg.hidden)), nn.ReLU(), nn.Linear(int(cfg.hidden), n_actions)
        )
        # Channels-last convolutions: measured 30.4 → 15.6 ms per update on one core (bench).
        self.channels_last = True  # off under torch.func.vmap, which cannot reorder memory
        self.to(memory_format=torch.channels_last)

    def forward(self, obs: torch.Tensor, bf16: bool = False) -> torch.Tensor:
        if self.crop:
            obs = obs[..., : self.used_shape[0], : self.used_shape[1]]  # (N, FRAMES, h, w)
        x = obs.float() if obs.dtype != torch.uint8 else obs.float().div_(255.0)
        if self.channels_last:
            x = x.contiguous(memory_format=torch.channels_last)
        with torch.autocast(x.device.type, dtype=torch.bfloat16, enabled=bf16):
            features = self.features(x)  # (N, 192), bf16 under autocast
        return self.head(features.float())


def used_shape(
    shape: tuple[int, int], kernel: int, pool: int, n_convs: int, cover_all: bool = False
) -> tuple[int, int]:
    """The top-left part of an (H, W) image that the output of `n_convs` stages of (conv
    `kernel`, stride 1, no padding → max-pool `pool`, floor) depends on; all of it when the
    pools cover all (ceil: a last, partial window reads what floor drops).

    Forward, each stage leaves ⌊(n − kernel + 1) / pool⌋; backward from what the last stage
    leaves, a pool reads `pool` × its output and a convolution `kernel − 1` more.
    """
    if cover_all:
        return shape[0], shape[1]
    used = []
    for n in shape:
        sizes = [n]
        for _ in range(n_convs):
            sizes.append((sizes[-1] - kernel + 1) // pool)
        need = sizes[-1]
        for _ in range(n_convs):
            need = need * pool + kernel - 1
        used.append(need)
    return used[0], used[1]

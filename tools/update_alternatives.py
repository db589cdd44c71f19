"""Time one DQN update with the convolutions computed other ways (the bench's `floor_ratio`:
how far a trial is from its updates at the matmul peak).

The trial's update runs oneDNN's direct convolutions in channels-last memory. The ways left
to make it faster all change the floating-point result, so before any of them could earn a
learning check they have to be faster at all. This times, on one torch thread and in fp32,
on a learner of the default config:
  - `onednn_channels_last`: the trial's update, as it is;
  - `onednn_nchw`: the same convolutions in the standard memory format;
  - `unfold_gemm`: each convolution as im2col (`F.unfold`) and one matmul, autograd's
    backward (col2im for the second convolution's input gradient);
  - `compiled`: the Q-networks' forward under `torch.compile` (inductor's fused pointwise
    ops; the convolutions stay oneDNN's);
  - `weight_grads_as_convs`: each convolution's weight gradient as a forward convolution of
    the input by the output's gradient, batch and channel axes swapped (oneDNN runs its
    backward-weights pass with an older kernel than its forwards; alone, for these shapes,
    the forward form took 2.17 against 2.78 ms for conv 1 and 1.24 against 1.65 for conv 2).
Usage: `.venv/bin/python tools/update_alternatives.py [--json FILE]`, on idle cores.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import torch
import torch.nn.functional as F
from torch import nn

from mrbench.bench.measure import _agent, _time_side_by_side, matmul_peak
from mrbench.config import compose
from mrbench.learn.dqn import DQNAgent


def conv_as_gemm(conv: nn.Conv2d, x: torch.Tensor) -> torch.Tensor:
    """(N, C, H, W) → (N, F, H−k+1, W−k+1): im2col patches times the flattened filters."""
    n, _, h, w = x.shape
    k = conv.kernel_size[0]
    cols = F.unfold(x, k).transpose(1, 2)  # (N, L, C·k²)
    out = torch.addmm(conv.bias, cols.reshape(-1, cols.shape[-1]), conv.weight.flatten(1).t())
    return out.view(n, h - k + 1, w - k + 1, -1).permute(0, 3, 1, 2)  # (N, F, h', w')


class WeightGradsAsConvs(torch.autograd.Function):
    """conv2d(x, w, b) whose backward computes dw = conv2d(xᵀ, gᵀ)ᵀ (ᵀ: axes 0 and 1 swapped)."""

    @staticmethod
    def forward(ctx: Any, x: torch.Tensor, w: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
        ctx.save_for_backward(x, w)
        return F.conv2d(x, w, b)

    @staticmethod
    def backward(ctx: Any, g: torch.Tensor) -> tuple[torch.Tensor | None, ...]:
        x, w = ctx.saved_tensors
        dx = None
        if ctx.needs_input_grad[0]:
            dx = torch.ops.aten.convolution_backward(
                g, x, w, None, [1, 1], [0, 0], [1, 1], False, [0, 0], 1, [True, False, False]
            )[0]
        # the faster layout of each, measured alone: channels-last for conv 1 (2 channels)
        layout = torch.channels_last if x.shape[1] < 8 else torch.contiguous_format
        xt, gt = (t.transpose(0, 1).contiguous(memory_format=layout) for t in (x, g))
        dw = F.conv2d(xt, gt).transpose(0, 1).contiguous(memory_format=torch.channels_last)
        return dx, dw, g.sum((0, 2, 3))


def standard_memory(agent: DQNAgent) -> None:
    for net in (agent.q, agent.target):
        net.channels_last = False
        net.to(memory_format=torch.contiguous_format)


def learners(cfg: Any) -> tuple[dict[str, DQNAgent], float]:
    """One learner per way, all from the same seed; the seconds `torch.compile` took."""
    names = ("onednn_channels_last", "onednn_nchw", "unfold_gemm", "weight_grads_as_convs")
    ways = {name: _agent(cfg) for name in names}
    standard_memory(ways["onednn_nchw"])
    standard_memory(ways["unfold_gemm"])
    for net in (ways["unfold_gemm"].q, ways["unfold_gemm"].target):
        for module in net.features:
            if isinstance(module, nn.Conv2d):
                module.forward = lambda x, m=module: conv_as_gemm(m, x)
    for module in ways["weight_grads_as_convs"].q.features:  # the target needs no backward
        if isinstance(module, nn.Conv2d):
            module.forward = lambda x, m=module: WeightGradsAsConvs.apply(x, m.weight, m.bias)
    compiled = ways["compiled"] = _agent(cfg)
    for net in (compiled.q, compiled.target):
        net.forward = torch.compile(net.forward)
    start = time.perf_counter()
    compiled.update()
    return ways, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write the timings here too")
    args = parser.parse_args()
    torch.set_num_threads(1)
    cfg = compose(["agent.precision=fp32"])
    ways, compile_s = learners(cfg)
    ms = {
        name: 1e3 * s
        for name, s in _time_side_by_side({n: a.update for n, a in ways.items()}, 10).items()
    }
    base = ms["onednn_channels_last"]
    result = {
        "cpu": torch.backends.cpu.get_cpu_capability(),
        "matmul_peak_gflops_fp32": matmul_peak(torch.float32),
        "update_ms": ms,
        "against_the_trials": {name: v / base for name, v in ms.items()},
        "compile_s": compile_s,
    }
    print(json.dumps(result, indent=2))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()

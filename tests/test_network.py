"""The paper's CNN (§4.1): layer shapes and the parameter count."""

from __future__ import annotations

import torch
from omegaconf import DictConfig

from mrbench.learn.network import QNetwork


def test_layer_shapes_and_parameter_count(cfg: DictConfig) -> None:
    net = QNetwork((2, 27, 48), 5, cfg.agent.network)
    x = torch.zeros(4, 2, 27, 48, dtype=torch.uint8)
    shapes = []
    for layer in net.features:
        x = layer(x.float() if x.dtype == torch.uint8 else x)
        shapes.append(tuple(x.shape[1:]))
    assert shapes == [
        (32, 20, 41),
        (32, 10, 20),
        (32, 10, 20),
        (32, 3, 13),
        (32, 1, 6),
        (32, 1, 6),
        (192,),
    ]
    # conv 2·64·32+32, conv 32·64·32+32, FC 192·256+256, out 256·5+5
    assert sum(p.numel() for p in net.parameters()) == 4_128 + 65_568 + 49_408 + 1_285 == 120_389


def test_uint8_input_is_scaled_to_unit_range(cfg: DictConfig) -> None:
    net = QNetwork((2, 27, 48), 5, cfg.agent.network)
    raw = torch.randint(0, 256, (3, 2, 27, 48), dtype=torch.uint8)
    assert torch.allclose(net(raw), net(raw.float() / 255.0))
    assert net(raw).shape == (3, 5)


def test_bf16_runs_the_convolutions_in_bf16_and_the_head_in_fp32(cfg: DictConfig) -> None:
    torch.manual_seed(0)
    net = QNetwork((2, 27, 48), 5, cfg.agent.network)
    raw = torch.randint(0, 256, (16, 2, 27, 48), dtype=torch.uint8)
    q32, q16 = net(raw), net(raw, bf16=True)
    assert q16.dtype == torch.float32
    assert not torch.equal(q16, q32)  # the convolutions really ran in bf16
    assert torch.allclose(q16, q32, atol=0.02 * q32.abs().max().item())  # bf16: ~3 digits

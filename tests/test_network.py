"""The paper's CNN (§4.1): layer shapes and the parameter count."""

from __future__ import annotations

import torch
from omegaconf import DictConfig

from mrbench.learn.network import QNetwork, used_shape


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


def test_used_shape_by_hand() -> None:
    # 27 → conv 20 → pool 10 → conv 3 → pool 1; back: 1·2 = 2 → +7 = 9 → ·2 = 18 → +7 = 25
    # 48 → 41 → 20 → 13 → 6;                        back: 12 → 19 → 38 → 45
    assert used_shape((27, 48), kernel=8, pool=2, n_convs=2) == (25, 45)
    # 16 → 14 → 7 → 5 → 2 (pools drop a row twice); back: 4 → 6 → 12 → 14
    assert used_shape((16, 16), kernel=3, pool=2, n_convs=2) == (14, 14)
    # 14 → 12 → 6 → 4 → 2: every pool's input is even, nothing is dropped
    assert used_shape((14, 14), kernel=3, pool=2, n_convs=2) == (14, 14)


def test_the_dropped_rows_and_columns_change_no_q_value(cfg: DictConfig) -> None:
    torch.manual_seed(0)
    net = QNetwork((2, 27, 48), 5, cfg.agent.network)
    net.crop = False  # the whole image, as the paper's network computes it
    obs = torch.randint(0, 256, (4, 2, 27, 48), dtype=torch.uint8)
    other = obs.clone()
    other[:, :, 25:, :] = 255 - other[:, :, 25:, :]  # rows 25, 26
    other[:, :, :, 45:] = 255 - other[:, :, :, 45:]  # columns 45–47
    assert not torch.equal(obs, other)
    assert torch.equal(net(obs), net(other))


def test_the_crop_gives_the_whole_images_q_values_and_gradients_bit_for_bit(
    cfg: DictConfig,
) -> None:
    torch.manual_seed(1)
    net = QNetwork((2, 27, 48), 5, cfg.agent.network)
    assert net.used_shape == (25, 45)
    results = []
    for crop in (False, True):
        for batch, bf16 in ((1, False), (32, False), (32, True)):  # acting, fp32/bf16 update
            net.crop = crop
            net.zero_grad()
            gen = torch.Generator().manual_seed(batch)
            obs = torch.randint(0, 256, (batch, 2, 27, 48), generator=gen, dtype=torch.uint8)
            q = net(obs, bf16=bf16)
            (q**2).sum().backward()
            results.append([q.detach().clone(), *(p.grad.clone() for p in net.parameters())])
    whole, cropped = results[:3], results[3:]
    for a, b in zip(whole, cropped, strict=True):
        assert all(torch.equal(x, y) for x, y in zip(a, b, strict=True))

"""`agent.precision=auto`: bf16 only where the CPU runs it natively, decided from its flags."""

from __future__ import annotations

import pytest

from mrbench.machine import choose_precision, cpu_info

AVX2 = {
    "model": "AMD EPYC",
    "avx2": True,
    "avx512f": False,
    "avx512_bf16": False,
    "amx_bf16": False,
}
XEON = AVX2 | {"model": "Intel Xeon", "avx512f": True}  # AVX-512F but no BF16, no AMX
BF16 = AVX2 | {"avx512f": True, "avx512_bf16": True}
AMX = XEON | {"amx_bf16": True, "amx_tile": True}


@pytest.mark.parametrize(
    ("info", "expected"), [(AVX2, "fp32"), (XEON, "fp32"), (BF16, "bf16"), (AMX, "bf16")]
)
def test_auto_takes_bf16_only_with_native_units(info: dict, expected: str) -> None:
    precision, why = choose_precision("auto", "cpu", info)
    assert precision == expected and why.startswith("auto: ")
    if expected == "bf16":
        assert ("AMX" if info.get("amx_bf16") else "AVX-512 BF16") in why


@pytest.mark.parametrize("given", ["fp32", "bf16"])
def test_a_given_precision_is_taken_whatever_the_cpu(given: str) -> None:
    for info in (AVX2, AMX):
        assert choose_precision(given, "cpu", info)[0] == given


def test_auto_on_cuda_stays_fp32_until_measured() -> None:
    assert choose_precision("auto", "cuda", AMX)[0] == "fp32"


def test_this_machines_flags_are_read() -> None:
    info = cpu_info()
    assert set(info) >= {"model", "avx2", "avx512f", "avx512_bf16", "amx_bf16"}
    assert all(isinstance(info[k], bool) for k in info if k != "model")


def test_a_learner_and_the_trials_meta_record_the_choice(tmp_path) -> None:
    import numpy as np

    from mrbench.config import compose
    from mrbench.learn.dqn import DQNAgent
    from mrbench.store.runs import TrialFolder

    cfg = compose(["agent.replay_capacity=100"])
    agent = DQNAgent.from_config(cfg, np.random.default_rng(0))
    expected = choose_precision("auto", "cpu", cpu_info())
    assert (agent.precision, agent.precision_reason) == expected
    folder = TrialFolder(tmp_path / "tiny")
    folder.start_meta(cfg, 10)
    meta = folder.meta()
    assert (meta["precision"], meta["precision_reason"]) == expected
    assert meta["cpu"] == cpu_info()

"""`agent.precision=auto`: bf16 only where the CPU runs it natively, decided from its flags."""

from __future__ import annotations

import pytest

from mrbench.machine import choose_precision, parse_cpuinfo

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


# Two processors' entries as /proc/cpuinfo prints them (abridged): `model` is a number
# beside `model name`, and AVX-512 FP16 is a flag whose name starts with "avx512f".
CPUINFO = """processor\t: 0
vendor_id\t: GenuineIntel
model\t\t: 143
model name\t: Intel(R) Xeon(R) Platinum 8480+
flags\t\t: fpu sse2 avx2 avx512fp16 avx512_bf16 amx_tile
processor\t: 1
model\t\t: 143
model name\t: Intel(R) Xeon(R) Platinum 8480+
flags\t\t: fpu sse2 avx2 avx512fp16 avx512_bf16 amx_tile
"""


def test_cpuinfo_gives_the_model_name_and_whole_word_flags() -> None:
    # must catch: flags matched as substrings ("avx512f" found inside "avx512fp16"), or
    # the numeric `model` line, which comes first, taken for the name
    info = parse_cpuinfo(CPUINFO)
    assert info == {
        "model": "Intel(R) Xeon(R) Platinum 8480+",
        "avx2": True,
        "avx512f": False,
        "avx512_bf16": True,
        "amx_bf16": False,
        "amx_tile": True,
    }
    assert choose_precision("auto", "cpu", info)[0] == "bf16"  # AVX-512 BF16 without AMX
    assert parse_cpuinfo("", "arm64")["model"] == "arm64"  # no /proc/cpuinfo: the fallback


@pytest.mark.parametrize(
    ("cpu", "requested", "expected"),
    [(AMX, "auto", "bf16"), (AVX2, "auto", "fp32"), (AMX, "fp32", "fp32")],
)
def test_a_learner_and_the_trials_meta_record_the_choice(
    tmp_path, monkeypatch, cpu: dict, requested: str, expected: str
) -> None:
    # must catch: the learner or the meta deciding from another CPU description than the
    # one cpu_info gives, or either ignoring agent.precision
    import numpy as np

    from mrbench.config import compose
    from mrbench.learn import dqn
    from mrbench.store import runs

    for module in (dqn, runs):
        monkeypatch.setattr(module, "cpu_info", lambda: cpu)
    cfg = compose(["agent.replay_capacity=100", f"agent.precision={requested}"])
    agent = dqn.DQNAgent.from_config(cfg, np.random.default_rng(0))
    assert agent.precision == expected
    folder = runs.TrialFolder(tmp_path / "tiny")
    folder.start_meta(cfg, 10)
    meta = folder.meta()
    assert (meta["precision"], meta["cpu"]) == (expected, cpu)
    assert meta["precision_reason"] == agent.precision_reason

"""What this machine's CPU can do, read once from /proc/cpuinfo: its model and the vector
units that decide whether bf16 runs natively (AVX-512 BF16, AMX) or is emulated (slower
than fp32: 73.5 against 27.8 ms per update measured on a Xeon without them)."""

from __future__ import annotations

import contextlib
import functools
import platform
from pathlib import Path
from typing import Any, Final

FLAGS: Final = ("avx2", "avx512f", "avx512_bf16", "amx_bf16", "amx_tile")  # the ones that matter


@functools.cache
def cpu_info() -> dict[str, Any]:
    """The CPU's model and, for each flag in FLAGS, whether it has it."""
    text = ""
    with contextlib.suppress(OSError):
        text = Path("/proc/cpuinfo").read_text()
    return parse_cpuinfo(text, platform.processor() or "unknown")


def parse_cpuinfo(text: str, fallback_model: str = "unknown") -> dict[str, Any]:
    """/proc/cpuinfo's `model name` (not its numeric `model`) and its whole-word flags."""
    model, flags = fallback_model, set()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "model name":
            model = value.strip()
        elif key.strip() == "flags":
            flags = set(value.split())
    return {"model": model, **{flag: flag in flags for flag in FLAGS}}


def native_bf16(info: dict[str, Any]) -> bool:
    """Whether the CPU multiplies bf16 in hardware (AVX-512 BF16 or AMX tiles)."""
    return bool(info.get("avx512_bf16") or info.get("amx_bf16"))


def choose_precision(requested: str, device: str, info: dict[str, Any]) -> tuple[str, str]:
    """The precision `agent.precision` stands for here, and why: `auto` takes bf16 only
    where the CPU runs it natively (AVX-512 BF16 or AMX), fp32 elsewhere;
    `fp32` and `bf16` are taken as given. On CUDA bf16 is native but its learning there
    has never been measured (no GPU lent yet), so `auto` stays fp32."""
    if requested != "auto":
        return requested, f"agent.precision={requested} given"
    if device == "cuda":
        return "fp32", "auto: bf16 learning not yet measured on CUDA"
    if native_bf16(info):
        unit = "AMX" if info.get("amx_bf16") else "AVX-512 BF16"
        return "bf16", f"auto: the CPU has {unit}"
    return "fp32", "auto: the CPU has neither AVX-512 BF16 nor AMX (bf16 would be emulated)"

"""The terminal view of `mrbench bench`'s results."""

from __future__ import annotations

from statistics import median
from typing import Any


def table(results: dict[str, Any]) -> str:
    """The terminal view of `bench`'s results: the machine, the update, the rates, each
    trial's projection and the whole experiment's."""
    lines = [*_machine(results), *_update(results), *_rates(results)]
    for name in results["projected_trial_s"]:
        lines += _projection(results, name)
    lines.append(
        f"projected_full_experiment_s: {results['projected_full_experiment_s']:.0f} "
        f"({results['projected_full_experiment_s'] / 3600:.1f} h)"
    )
    lines.append(f"assumptions: {results['assumptions']}")
    return "\n".join(lines)


def _machine(results: dict[str, Any]) -> list[str]:
    """The CPU, the precision `auto` takes on it, and the matmul peak per core."""
    info = results["cpu"]
    peak, start = results["matmul_peak_gflops_per_core"], results["matmul_peak_at_start"]
    return [
        f"cpu: {info['model']} (AMX bf16: {info['amx_bf16']}, AVX-512 BF16: "
        f"{info['avx512_bf16']}); device={results['device']}",
        f"agent.precision={info.get('requested', info['precision'])} takes {info['precision']}: "
        f"{info.get('why', '')}",
        f"matmul peak per core: fp32 {peak['fp32']:.0f} GFLOP/s, bf16 {peak['bf16']:.0f} "
        f"GFLOP/s (the best the bench saw; at its start {start['fp32']:.0f} and "
        f"{start['bf16']:.0f})",
    ]


def _update(results: dict[str, Any]) -> list[str]:
    """The DQN update in each precision, and its convolutions alone."""
    lines = [
        f"DQN update ({results['update_gflop']:.2f} GFLOP; "
        f"{results.get('update_gflop_whole_image', results['update_gflop']):.2f} "
        "on the whole image):",
    ]
    for name, row in results["update"].items():
        lines.append(
            f"  {name:15s} {row['ms']:7.2f} ms  {row['gflops']:6.1f} GFLOP/s  "
            f"{100 * row['of_peak']:5.1f} % of peak  ×{row['speedup_vs_fp32']:.2f} vs fp32"
        )
    conv = results.get("update_convolutions")
    if conv:
        lines.append(
            f"  its convolutions alone ({conv['precision']}, {conv['gflop']:.2f} GFLOP): "
            f"{conv['ms']:.2f} ms, {100 * conv['of_update']:.0f} % of the update, "
            f"{100 * conv['of_peak']:.0f} % of peak"
        )
    return lines


def _rates(results: dict[str, Any]) -> list[str]:
    """Acting, evaluating, rendering, short trials, the update in the loop, the whole
    machine, the command line and the memory."""
    greedy = ", ".join(
        f"batch {k.removeprefix('batch_')} {ms:.2f} ms"
        for k, ms in results["greedy_forward_ms"].items()
    )
    e = results["evaluation"]
    lines = [
        f"greedy forward: {greedy}",
        f"one evaluation (10 test runs, {e['test_run_steps']} steps): {e['seconds']:.1f} s",
    ]
    for name, c in results["camera"].items():
        lines.append(
            f"camera {name:8s}: {c['images_per_s']:6.0f} images/s "
            f"(×{c['speedup_vs_pybullet']:.1f}), "
            f"10 worlds at once {c['images_per_s_10_worlds']:6.0f} images/s "
            f"(×{c['speedup_vs_pybullet_10_worlds']:.1f}); env step {c['ms_per_env_step']:.2f} ms"
        )
    alone, busy = results["trial_steps_per_s"], results["trial_steps_per_s_all_cores"]
    lines.append(f"short trials (one process alone / one of {results['cores']} at once):")
    for name, rate in alone.items():
        unit = "ms per test-run step" if name.startswith("eval") else "steps/s"
        lines.append(f"  {name:22s} {rate:8.2f} / {busy[name]:8.2f} {unit}")
    loop = results.get("update_in_loop")
    if loop:
        low, high = loop["ratio_range"]
        lines.append(
            f"one robot's update in the training loop / alone, {loop['rounds']} alternating "
            f"rounds: {loop['in_loop_ms']:.1f} / {loop['alone_ms']:.1f} ms (median ×"
            f"{loop['ratio']:.2f}; ×{low:.2f}–{high:.2f} from round to round)"
        )
    launch = results["launch"]
    lines.append(
        "three-robot training steps/s of the whole machine: "
        + ", ".join(
            f"{k.removesuffix('_steps_per_s')} {v:.1f}" for k, v in launch.items() if k != "note"
        )
    )
    lines.append(
        "command line (s, fresh interpreter): "
        + ", ".join(f"{k.removeprefix('mrbench ')} {v:.2f}" for k, v in results["cli_s"].items())
    )
    lines.append(
        f"peak RSS (3 full replay memories, 10 test worlds): {results['peak_rss_mb']:.0f} MB"
    )
    return lines


def _projection(results: dict[str, Any], name: str) -> list[str]:
    """One trial's projected minutes, its floor, and each floor ratio the bench has."""
    floor = results["trial_floor_s"][name]
    s = results["projected_trial_s"][name]
    lines = [
        f"projected trial ({name}): {s / 60:.0f} min with test runs of "
        f"{results['test_run_steps'][name]:.0f} steps "
        f"({results['projected_trial_worst_s'][name] / 60:.0f} min with full ones); "
        f"floor {floor / 60:.0f} min ({results['trial_updates'][name]:,} updates at the "
        f"matmul peak, whole image), floor_ratio {results['floor_ratio'][name]:.2f}"
    ]
    then = results.get("floor_ratio_same_minutes", {}).get(name)
    if then:
        peak = results["matmul_peak_during_trials"]["fp32"]
        lines.append(
            f"  at the fp32 peak sampled during the short trials ({peak:.0f} GFLOP/s): "
            f"floor_ratio {then:.2f}"
        )
    needed = results.get("floor_ratio_needed_work", {}).get(name)
    if needed:
        lines.append(f"  against the work the Q-values need: floor_ratio {needed:.2f}")
    bound = results.get("floor_ratio_convolutions_only", {}).get(name)
    if bound:
        lines.append(f"  with updates costing only their convolutions: floor_ratio {bound:.2f}")
    walls = results["measured_trial_s"][name]
    if walls:
        lines.append(
            f"  measured here ({len(walls)} archived trials of "
            f"{results['archived_trials'][name]}): median {median(walls) / 60:.0f} min, "
            f"floor_ratio {results['measured_floor_ratio'][name]:.2f}"
        )
    own = results.get("measured_floor_ratio_own_peak", {}).get(name)
    if own:
        spread = (
            f"{own[0]:.2f}"
            if len(own) == 1
            else (f"{min(own):.2f}–{max(own):.2f} (median {median(own):.2f})")
        )
        lines.append(
            f"  the {len(own)} of them that sampled the peak while they ran, against it: "
            f"floor_ratio {spread}"
        )
    return lines

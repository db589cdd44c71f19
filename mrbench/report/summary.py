"""summary.md, every sentence of it: what was pooled, the assumptions, the statistics, a
verdict per finding, and the sections on the curriculum's stages, the screen, the worlds and
the variants around the tables the modules that compute them build."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Final

import numpy as np
import pandas as pd

from mrbench.report import (
    confirm,
    figures,
    measures,
    reasons,
    retests,
    screen,
    stages,
    variants,
    verdicts,
    worlds,
)
from mrbench.report.aggregate import Experiment, TrialData
from mrbench.report.settings import settings
from mrbench.report.stats import Paired, Power

# SPEC §2: our defaults where the paper is silent, as config keys.
ASSUMPTIONS: Final = [
    (
        "arena",
        [
            "arena.kind",
            "arena.outer_length",
            "arena.outer_width",
            "arena.island_length",
            "arena.island_width",
            "arena.wall_height",
        ],
    ),
    ("start points (Fig. 5)", ["arena.origin", "test.heading"]),
    ("test-run start jitter", ["test.jitter_xy", "test.jitter_yaw_deg"]),
    ("camera mount", ["camera.mount_height", "camera.mount_gap", "camera.pitch_deg"]),
    ("robots and speed factors", ["robots.agents"]),
    ("actuation noise", ["robots.noise.translation", "robots.noise.rotation_deg"]),
    ("far away / sensor range", ["reward.far_distance", "robots.sensors.range"]),
    ("restart action", ["robots.restart.backup", "robots.restart.rotate_deg"]),
    ("γ", ["agent.gamma"]),
    (
        "RMSpropGraves",
        [
            "agent.optimizer.lr",
            "agent.optimizer.alpha",
            "agent.optimizer.momentum",
            "agent.optimizer.eps",
        ],
    ),
    ("target refresh C", ["agent.target_update"]),
    ("hidden layer", ["agent.network.hidden"]),
    ("ε schedule (per robot)", ["agent.epsilon.start", "agent.epsilon.end", "agent.epsilon.steps"]),
    ("training length", ["train.steps"]),
    ("curriculum stages", ["curriculum.stages", "curriculum.scale"]),
]


def _get(config: dict[str, Any], dotted: str) -> Any:
    node: Any = config
    for part in dotted.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def _commit(meta: dict) -> str:
    """The trial's commit; each segment's, marked, for a trial resumed with other code
    (`run.other_code=true`)."""
    segments = meta.get("segments")
    if not segments:
        return str((meta.get("git") or {}).get("commit"))[:7]
    parts = [
        f"{str((s.get('git') or {}).get('commit'))[:7]} from step {s['from_step']:,}"
        for s in segments
    ]
    return f"**{len(segments)} versions of the code**: {', '.join(parts)}"


def _precision(trial: TrialData) -> str:
    """The precision a trial ran in (meta.json) and, where it differs, what its config asked
    for: `agent.precision=auto` decides per machine."""
    asked = _get(trial.config, "agent.precision")
    ran = trial.meta.get("precision") or asked or "?"
    return f"{ran} (asked: {asked})" if asked and asked != ran else str(ran)


def _values(exp: Experiment, key: str) -> str:
    seen: dict[str, None] = {}
    for t in exp.trials:
        seen[json.dumps(_get(t.config, key), sort_keys=True)] = None
    return " / ".join(seen)


def _percent(share: float) -> str:
    return "– (cannot be split)" if np.isnan(share) else f"{100 * share:.0f} %"


def _fmt_steps(x: float) -> str:
    return "never" if np.isnan(x) else f"{x:,.0f}"


# What reproduces where: said once in every summary, beside the table of CPUs.
REPRODUCES: Final = (
    "What reproduces where: a trial's numbers are bit for bit the same when it runs again on "
    "the same CPU class with the same torch build and precision (the table above); on another "
    "CPU they differ from the first update on. Only the distribution over seeds reproduces "
    "across machines, so the verdicts and the statistics over seeds are the result, not any "
    "seed's own numbers."
)


def _power(found: Power | None) -> str:
    """What these seeds can tell apart (stats.sized), in words."""
    alpha, power = settings().alpha, settings().power
    if found is None:
        return "power: needs at least 2 seeds per condition (a spread to size it with)"
    return (
        f"power: the mean final scores differ by {found.difference:+.1f} steps (with − "
        f"without); with these spreads (sd {found.sd[0]:.1f} and {found.sd[1]:.1f}) and "
        f"n = {found.n[0]} vs {found.n[1]}, a two-sided test at {alpha:g} finds a difference "
        f"of {found.detectable:.1f} steps with {100 * power:g} % power (normal "
        f"approximation); the measured one would need {found.needed:.0f} seeds per condition"
    )


# --- the document ----------------------------------------------------------------------


def write(
    exp: Experiment,
    out: Path,
    overtakes: pd.DataFrame,
    chosen: dict[str, str],
    first_world: Experiment | None = None,
    others: dict[str, Experiment] | None = None,
) -> Path:
    """summary.md, section by section in the order it reads; `overtakes` is
    figures.overtake_table(exp), `chosen` the drawn test runs (figure or video → where
    from), `first_world` the first world's experiment a screen is set against, `others` every
    experiment loaded (where the paper's comparison in the other worlds is found)."""
    lines = [f"# {exp.name}: summary", ""]
    lines += _trials_section(exp)
    lines += _assumptions_section(exp)
    lines += _machines_section(exp)
    lines += ["", "## Report settings (conf/report/paper.yaml)", ""]
    lines += [f"- `{k}`: {v}" for k, v in vars(settings()).items()]
    lines += _statistics_section(exp)
    lines += _verdicts_section(exp, overtakes)
    finals = measures.finals_by_seed(exp)
    lines += _stage_section(exp, finals)
    if any("world=" in c.name for c in exp.conditions.values()):
        base = first_world if first_world is not exp else None
        base_finals = measures.finals_by_seed(base) if base is not None else {}
        lines += _screen_section(exp, base, finals, base_finals)
    lines += _worlds_section(exp, others or {})
    if chosen:
        lines += ["", "## Drawn test runs (trajectory.png)", ""]
        lines += [f"- {what}: {where}" for what, where in chosen.items()]
    path = out / "summary.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def _trials_section(exp: Experiment) -> list[str]:
    """What was pooled, which of the paper's seeds are missing, and what was left out."""
    lines = ["## Trials", ""]
    for cond in exp.conditions.values():
        lines.append(
            f"- `{cond.name}` ({figures.label(cond)}): {len(cond.trials)} complete, "
            f"seeds {', '.join(map(str, cond.seeds))}"
        )
    if exp.name in settings().paper_experiments:
        for cond in exp.conditions.values():
            if not exp.is_paper(cond):
                continue  # a variant, not one of the paper's 10-seed conditions
            missing = sorted(set(range(settings().paper_seeds)) - set(cond.seeds))
            if missing:
                lines.append(
                    f"- `{cond.name}`: missing seeds {', '.join(map(str, missing))} "
                    f"of the paper's 0–{settings().paper_seeds - 1}"
                )
    lines += [f"- excluded `{trial}`: {why}" for trial, why in exp.excluded]
    return lines


def _assumptions_section(exp: Experiment) -> list[str]:
    """Our defaults where the paper is silent (SPEC §2), as the trials' configs hold them."""
    lines = [
        "",
        "## Assumptions (SPEC §2), as read from the runs' configs",
        "",
        "| what | key | value |",
        "|---|---|---|",
    ]
    for what, keys in ASSUMPTIONS:
        lines += [f"| {what} | `{key}` | `{_values(exp, key)}` |" for key in keys]
    return lines


def _machines_section(exp: Experiment) -> list[str]:
    """The code and packages the trials ran, and on which CPU, in which precision."""
    versions = {json.dumps(t.meta.get("versions", {}), sort_keys=True) for t in exp.trials}
    gits = [t.meta.get("git") or {} for t in exp.trials]
    commits = {
        f"{g.get('commit') or 'unknown (not run from a checkout or a stamped build)'}"
        f"{' (dirty)' if g.get('dirty') else ''}"
        for g in gits
    }
    lines = ["", "## Versions", "", f"- git: {', '.join(sorted(commits))}"]
    lines += [f"- packages: {v}" for v in sorted(versions)]
    lines += ["", "## Where the trials ran", ""]
    lines += ["| trial | CPU | AVX-512 BF16 | AMX | precision | device | commit |"]
    lines += ["|---|---|---|---|---|---|---|"]
    reasons: dict[str, None] = {}
    flag = {True: "yes", False: "no", None: "?"}
    for t in exp.trials:
        cpu = t.meta.get("cpu") or {}
        lines.append(
            f"| {t.name} | {cpu.get('model', '?')} | {flag[cpu.get('avx512_bf16')]} | "
            f"{flag[cpu.get('amx_bf16')]} | {_precision(t)} | "
            f"{t.meta.get('device', '?')} | {_commit(t.meta)} |"
        )
        if t.meta.get("precision_reason"):
            reasons[f"{t.meta['precision']}: {t.meta['precision_reason']}"] = None
    lines += ["", *(f"- precision {r}" for r in reasons)] if reasons else []
    return [*lines, "", REPRODUCES]


def _statistics_section(exp: Experiment) -> list[str]:
    """Final scores, when the mean curve reaches the target, and the curriculum against
    none on final scores: P, power, and how much of the spread is evaluation noise."""
    lines = [
        "",
        "## Statistics",
        "",
        f"Final score of a trial: mean test-run steps over its last {settings().final_evals} "
        "evaluations with "
        "all robots. IQM with a 95 % bootstrap interval over seeds (scipy.stats).",
        "",
    ]
    for cond in exp.conditions.values():
        reach = measures.steps_to_target(cond)
        lines.append(
            f"- {figures.label(cond)}: IQM of final scores {measures.final_iqm(cond)}; "
            f"mean curve reaches {settings().target_steps:g} steps at "
            f"{_fmt_steps(reach['multi_step'])} "
            f"three-robot steps, {_fmt_steps(reach['env_step'])} environment steps"
        )
    without = exp.without_curriculum()
    for with_c in exp.curricula() if without else []:
        a = measures.against(with_c, without)
        which = "" if with_c is exp.with_curriculum() else f" (`{with_c.name}`)"
        lines.append(
            f"- P(curriculum > no curriculum){which} on final scores: "
            f"{a.comparison.probability:.2f} (Mann–Whitney p = {a.comparison.p_value:.3f})"
        )
        lines.append(f"- {_power(a.power)}")
        lines.append(
            f"- the spread between a trial's last {settings().final_evals} evaluations "
            f"accounts for {_percent(a.noise_with)} (with curriculum) "
            f"and {_percent(a.noise_without)} (without) of the variance of "
            "final scores between seeds: the rest is between the seeds' policies"
        )
    return lines


def _verdicts_section(exp: Experiment, overtakes: pd.DataFrame) -> list[str]:
    """Each verdict object as it reads: the word and its numbers, the paper's words, the
    criterion; for the confirmatory plan's experiment, where its own verdicts are."""
    lines = ["", "## Verdicts", ""]
    lines += ["Each verdict tests the paper's own words by the criterion printed beside it.", ""]
    if exp.name == (plan := confirm.plan()).experiment:
        lines += [
            "**The confirmatory verdicts are in plan_tests.md**: the plan's tests, on the "
            "steps it fixed before its trials ran. The verdicts below are the report's own "
            "criteria, read as in every experiment on all the steps each trial ran (here the "
            f"no-curriculum trials' {plan.budget_steps:,} against the curriculum's "
            f"{plan.paper_steps:,} three-robot steps): exploratory, and where they differ "
            "from the plan's, the plan's stand.",
            "",
        ]
    for verdict in verdicts.verdicts(exp, overtakes):
        lines.append(f"- {verdict.claim}: **{verdict.word}**: {verdict.numbers}")
        lines.append(f"  - the paper: {verdict.paper}")
        lines.append(f"  - criterion: {verdict.criterion}")
    return lines


def waiting(exp: Experiment, out: Path, done: int, total: int) -> Path:
    """summary.md of the confirmatory plan's experiment while its trials are still running:
    how many are in, and nothing computed on them (the plan's stopping rule)."""
    path = out / "summary.md"
    path.write_text(
        f"# {exp.name}\n\nThe confirmatory plan's trials (docs/preregistration.md): "
        f"{done} of {total} complete. Nothing on them is computed or drawn until all "
        "are in.\n"
    )
    return path


def _paired_scores(comp: Paired) -> str:
    """A paired comparison of final scores, as the screen and the worlds print it."""
    n = comp.difference.n
    return (
        f"final score {comp.difference} steps, higher on {comp.wins} of {n} (Wilcoxon p = "
        f"{comp.p_value:.3f}; the smallest {n} seeds can give: {comp.floor_p:.3f})"
    )


def _screen_section(
    exp: Experiment,
    first_world: Experiment | None,
    finals: screen.Finals,
    first_finals: screen.Finals,
) -> list[str]:
    """Each reading of the world against the first world (screen.py)."""
    shown, readings = screen.table(exp, first_world, finals, first_finals)
    if shown.empty:
        return []
    base = screen.baseline(first_world)
    where = (
        f"the first world's `{base.name}` trials of `{first_world.name}` on the same seeds"
        if first_world is not None and base is not None
        else "no first-world baseline (report it beside the paper experiment's trials)"
    )
    lines = [
        "",
        "## The screen: each reading of the paper's world against the first world",
        "",
        f"Without curriculum; baseline: {where}. Mean over seeds, 95 % bootstrap interval "
        "over seeds. Counterclockwise windows: three-robot training windows in which some "
        "robot's mean progress along the centre line was negative. Robot contacts count "
        "each contact once (the first world's: robot collisions / 2). Final score: mean "
        "test-run steps over the last evaluations (summary's Statistics).",
        "",
        *stages.markdown(shown),
        "",
    ]
    for r in readings:
        lines.append(f"- verdict (a), `{r.name}`: **{r.walls.word}**: {r.walls.numbers}")
        if r.final is not None and r.counterclockwise is not None:
            lines.append(
                f"- `{r.name}` − first world, seeds {', '.join(map(str, r.seeds))}: "
                f"{_paired_scores(r.final)}; counterclockwise windows "
                f"{100 * r.counterclockwise.difference.value:+.1f} percentage points"
            )
    return lines


def _worlds_section(exp: Experiment, others: dict[str, Experiment]) -> list[str]:
    """The paper's comparison in each world, side by side (worlds.py), and why (reasons.py)."""
    found = worlds.beside(exp, others)
    if not found:
        return []
    finals = {name: measures.finals_by_seed(world) for name, world in found.items()}
    return _worlds_table(found, finals) + _reasons_table(found, finals)


def _worlds_table(
    exps: dict[str, Experiment], finals: dict[str, dict[str, dict[int, float]]]
) -> list[str]:
    """The worlds' rules, seeds, final scores and verdicts in one table. `finals`:
    experiment → condition → seed → final score."""
    rows = worlds.columns(exps, finals)
    names = [w.name for w in rows]
    lines = ["", "## The paper's comparison in each world (worlds.png)", ""]
    lines += [
        "Each column is one experiment's run of the paper's comparison, in its own world "
        "(n seeds per cell): final scores of the paper's two conditions, and each verdict as "
        "that experiment's own report gives it. Below the table, each condition's final "
        "scores paired by seed across the worlds (a seed draws the same start poses and first "
        "networks in both). Figure: Fig. 9 (left) and Fig. 6 without curriculum (right), one "
        "line style per world.",
        "",
        "| | " + " | ".join(f"`{n}`" for n in names) + " |",
        "|---" * (len(names) + 1) + "|",
        "| rules | " + " | ".join(worlds.rules(exps[n]) for n in names) + " |",
    ]
    for label in dict.fromkeys(label for w in rows for label in w.finals):
        cells = [w.finals.get(label, "–") for w in rows]
        lines.append(f"| final score, {label} | " + " | ".join(cells) + " |")
    for i, verdict in enumerate(rows[0].verdicts):
        cells = [f"**{w.verdicts[i].word}**" for w in rows]
        lines.append(f"| {verdict.claim} | " + " | ".join(cells) + " |")
    lines += ["", "Final score: IQM over seeds with its 95 % bootstrap interval.", ""]
    for a in worlds.across(rows):
        lines.append(
            f"- `{a.world}` − `{a.first}`, {a.label}, seeds {', '.join(map(str, a.seeds))}: "
            f"{_paired_scores(a.comp)}"
        )
    lines += ["", "The verdicts:", ""]
    for w in rows:
        for v in w.verdicts:
            lines.append(f"- `{w.name}` {v.claim.split(' ')[0]} **{v.word}**: {v.numbers}")
    return lines


def _reasons_table(
    exps: dict[str, Experiment], finals: dict[str, dict[str, dict[int, float]]]
) -> list[str]:
    """Verdict (c)'s measures and §4.2's reasons in each world, with and without curriculum
    (reasons.py). `finals`: experiment → condition → seed → final score."""
    found = reasons.usable(exps)
    if not found:
        return []
    lines = [
        "",
        "### Verdict (c) in each world: what the stage tables say about why",
        "",
        "Mean over seeds [95 % bootstrap interval], and the paired difference with curriculum "
        "minus without over the seeds both conditions ran. A robot's first learning steps are "
        "those the curriculum's fixed stages give it ("
        + "; ".join(
            f"`{name}`: " + ", ".join(f"{a} {s:,}" for a, s in w.robots.spans.items())
            for name, w in found.items()
        )
        + "), counted in both conditions. The environment steps both conditions evaluate "
        "all robots at: "
        + "; ".join(
            f"`{name}`: {w.robots.shared[0]:,} to {w.robots.shared[1]:,}"
            for name, w in found.items()
        )
        + " (the curriculum's first three-robot evaluation to the last one without it). "
        "A contact is charged as the world's rule says (`robots.contact`: both robots, or the "
        "one that made it), so that row compares the conditions within a world, not the worlds. "
        "`–`: not recorded by those trials (the first world's test runs credited "
        "ends in a fixed order).",
        "",
        *stages.markdown(reasons.table(found)),
        "",
    ]
    for name, w in found.items():
        lines.append(
            f"- `{name}`: Spearman ρ(score of the network {w.robots.slow} is frozen with, final "
            f"score) = {reasons.rho(w, finals[name])}"
        )
    return lines


def _variant_lines(table: pd.DataFrame) -> list[str]:
    """Per variant and paper condition (variants.pairs): the paired mean difference of final
    scores with its interval, on how many of the shared seeds the variant scores higher, and
    the signed-rank test's p beside the smallest p that many seeds can give."""
    return [
        f"- `{variant}` − `{curriculum}`, same seeds: {comp.difference} steps; "
        f"higher on {comp.wins} of {n} seeds; Wilcoxon signed-rank p = "
        f"{comp.p_value:.3f} (the smallest {n} seeds can give: {comp.floor_p:.3f})"
        for variant, curriculum, n, comp in variants.pairs(table)
    ]


def _ended_by_note(exp: Experiment) -> list[str]:
    """What `ended_by` means in these trials: who made the contact, or (trials without the
    `partner` column) the first robot in a fixed order."""
    old = [t.name for t in exp.trials if "partner" not in t.evals]
    if not old:
        return [
            "A robot–robot end is credited to the robot that moved into the other (to each "
            "of them when both did: a head-on end counts for both).",
            "",
        ]
    agents = ", ".join(exp.trials[0].config["robots"]["agents"])
    return [
        f"In {len(old)} of these {len(exp.trials)} trials (those whose eval.csv lacks "
        "`partner`), a robot–robot end is credited to the first robot of the two in the "
        f"fixed order {agents}, not to the one that made the contact: their robot columns "
        "say which robots met, not who ran into whom. Who made those contacts cannot be "
        "re-derived from the archive: a contact undid both robots' moves, so the traced "
        "poses do not hold the move that touched.",
        "",
    ]


def _stage_section(exp: Experiment, finals: dict[str, dict[int, float]]) -> list[str]:
    """The curriculum examined stage by stage (mrbench/report/stages.py); `finals`:
    condition → seed → final score."""
    agents = exp.trials[0].config["robots"]["agents"]
    slow = stages.by_speed(agents)[0]
    return [
        "",
        "## The curriculum, stage by stage",
        "",
        "Mean over seeds of each seed's value, 95 % bootstrap interval over seeds (none for "
        "one seed), n seeds.",
        "",
        "### Test runs per stage: length, and which robot ended them and how",
        "",
        *_ended_by_note(exp),
        *stages.markdown(stages.test_run_table(exp)),
        "",
        "### Training per stage and robot: collisions per window, the way round, ε",
        "",
        *stages.markdown(stages.training(exp)),
        "",
        "### Collisions per window against each robot's own learning steps",
        "",
        *stages.markdown(stages.own_learning(exp, stages.stage_lengths(exp))),
        "",
        f"### The slow robot (`{slow}`): first and last evaluation of each stage",
        "",
        *stages.markdown(stages.slow_skill(exp, slow)),
        "",
        "### What each step axis of Fig. 9 credits: mean test-run steps (three robots) by bin",
        "",
        *stages.markdown(stages.by_axis(exp, stages.axis_edges(exp))),
        *_hand_over_section(exp, slow, finals),
        *_direction_section(exp, finals),
        *_retest_section(exp),
        *_variants_section(exp, finals),
    ]


def _direction_section(exp: Experiment, finals: dict[str, dict[int, float]]) -> list[str]:
    """The trials grouped by the way round the ring their robots ended up driving."""
    table = stages.direction(exp, finals)
    if table.empty:
        return []
    agents = ", ".join(stages.by_speed(exp.trials[0].config["robots"]["agents"]))
    lines = [
        "",
        "### The way round the ring the robots drove at the end of training, and the final score",
        "",
        f"One sign per robot ({agents}): its mean progress along the centre line over the last "
        f"1/{settings().late_part} of the training windows, `+` along the arena's s "
        "coordinate, `−` against it. Final: mean [95 % bootstrap] over the group's seeds. "
        "Last traced test runs: the same signs over the test runs of each trial's last traced "
        "evaluation (every test run starts the robots heading along s), trials counted.",
        "",
        *stages.markdown(table),
    ]
    for name, comp in stages.direction_leads(exp, finals).items():
        lines += [
            "",
            f"{name}: P(all `+` scores higher than all `−`) = {comp.probability:.2f} "
            f"(Mann–Whitney p = {comp.p_value:.3f}, n = {comp.n_x} vs {comp.n_y}; "
            "grouped after the fact, so a lead, not a test)",
        ]
    return lines


def _retest_section(exp: Experiment) -> list[str]:
    """The final networks tested again under changed test protocols (`mrbench retest`)."""
    grouped = retests.table(exp)
    if grouped.empty:
        return []
    lines = [
        "",
        "### The final networks tested again (`mrbench retest`)",
        "",
        "Each trial's final networks, every robot present, over the same evaluations in "
        "every trial (the starts, jitters and noise of its first evaluations): as run (the "
        "test runs of training, starting the robots heading clockwise, along s) and under the "
        "retest's overrides. Way round: as in the table above. Steps: mean test-run steps, "
        "mean [95 % bootstrap] over the trials; difference: retest − as run, paired by trial.",
        "",
        *stages.markdown(grouped),
    ]
    for name in retests.changed(exp):
        lines += [
            "",
            f"Per trial, `as run → {name}`:",
            "",
            *stages.markdown(retests.by_seed(exp, name)),
        ]
    found = retests.compared(exp)
    if found is None:
        return lines
    labels = _readings("counterclockwise for `−−−`, as run otherwise")
    for reading, r in found.items():
        lines += [
            "",
            f"- The final networks tested {labels[reading]}: IQM with curriculum {r.with_c}, "
            f"without {r.without}; P(curriculum higher) = {r.comp.probability:.2f} "
            f"(Mann–Whitney p = {r.comp.p_value:.3f}); curriculum − none on the same seeds "
            f"{r.same.difference}, higher on {r.same.wins} of {r.same.difference.n} (Wilcoxon "
            f"signed-rank p = {r.same.p_value:.3f}).",
        ]
    lines += [
        "",
        "The heading of the second reading is chosen after the fact from each trial's "
        "training: it is a reading of verdict (c), not a replacement for it.",
    ]
    return lines


def _readings(turned: str) -> dict[str, str]:
    """The two readings of the final networks (retests.readings), as the sections name them;
    `turned` says how the second heading was chosen."""
    return {
        retests.AS_RUN_READING: "as run (heading clockwise)",
        retests.WAY_ROUND_READING: "heading the way round each trial's robots all drove at the "
        f"end of training ({turned})",
    }


def _variants_section(exp: Experiment, finals: dict[str, dict[int, float]]) -> list[str]:
    """The variants' final scores beside the paper's conditions on the same seeds."""
    table = variants.side_by_side(exp, finals)
    if table.empty:
        return []
    lines = [
        "",
        "### The variants beside the paper's conditions: final scores on the same seeds",
        "",
        "Paired mean difference with its 95 % bootstrap interval over the shared seeds.",
        "",
        *stages.markdown(variants.shown(table)),
        "",
        *_variant_lines(table),
    ]
    labels = _readings("chosen after the fact")
    for reading, scores in retests.readings(exp).items():
        retested = variants.side_by_side(exp, scores)
        if not retested.empty:
            lines += [
                "",
                f"The final networks tested again {labels[reading]} (`mrbench retest`):",
                "",
            ]
            lines += _variant_lines(retested)
    return lines


def _hand_over_section(
    exp: Experiment, slow: str, finals: dict[str, dict[int, float]]
) -> list[str]:
    """Per seed: the network the slow robot is frozen with, and how the trial ends."""
    table = stages.hand_over(exp, slow, finals)
    if table.empty:
        return []
    lines = [
        "",
        f"### The network `{slow}` is frozen with, and the trial's final score, per seed",
        "",
        *stages.markdown(table),
    ]
    for name, rows in table.groupby("condition", sort=False):
        if (found := stages.hand_over_rho(rows)) is not None:
            rho, p = found
            lines += [
                "",
                f"{name}: Spearman ρ(handed over, final) = {rho:.2f} (p = {p:.3f}, "
                f"n = {len(rows)} seeds)",
            ]
    return lines

"""The paper's comparison in each world, side by side: `+experiment=curriculum` ran it in
the first world, `+experiment=paper_world` in the paper's (conf/world/). A seed draws the
same start poses and first networks in both worlds, so each condition's final scores are
also compared paired by seed, as the screen compares them (the statistics over seeds are
the finding, never one seed's numbers).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Final

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from mrbench.report import figures, measures
from mrbench.report.aggregate import Experiment
from mrbench.report.settings import settings
from mrbench.report.stats import Paired, paired
from mrbench.report.verdicts import Verdict, verdicts

# The config keys whose values tell the worlds apart (conf/world/*.yaml).
RULES: Final = (
    ("restart turns", ("robots", "restart", "turn")),
    ("a contact is charged to", ("robots", "contact")),
    ("Chainer pooling", ("agent", "network", "cover_all")),
)
STYLES: Final = ("--", "-", ":", "-.")  # one line style per world, in the settings' order


@dataclass(frozen=True)
class World:
    """One experiment's column of the side-by-side table."""

    name: str  # the experiment, e.g. paper_world
    finals: dict[str, str]  # condition label → IQM of final scores, interval and n
    by_seed: dict[str, dict[int, float]]  # condition label → seed → final score
    verdicts: list[Verdict]  # (a) to (c)


def world(name: str, exp: Experiment, by_seed: dict[str, dict[int, float]]) -> World:
    """The column of one experiment: its paper conditions' final scores (`by_seed`:
    condition → seed → final score) and its verdicts."""
    paper_conditions = [c for c in exp.conditions.values() if exp.is_paper(c)]
    return World(
        name=name,
        finals={figures.label(c): str(measures.final_iqm(c)) for c in paper_conditions},
        by_seed={figures.label(c): by_seed[c.name] for c in paper_conditions},
        verdicts=verdicts(exp, figures.overtake_table(exp)),
    )


def rules(exp: Experiment) -> str:
    """The world's rules as its trials ran them, e.g. `turn: road, contact: both, ...`."""
    parts = []
    for what, keys in RULES:
        values = set()
        for t in exp.trials:
            node = t.config
            for key in keys:
                node = node.get(key, "?") if isinstance(node, dict) else "?"
            values.add(str(node).lower())
        parts.append(f"{what}: {' / '.join(sorted(values))}")
    return "; ".join(parts)


def present(experiments: dict[str, Experiment]) -> dict[str, Experiment]:
    """The paper experiments (the report settings' `paper_experiments`) that have trials."""
    return {
        name: experiments[name]
        for name in settings().paper_experiments
        if name in experiments and experiments[name].conditions
    }


def beside(exp: Experiment, others: dict[str, Experiment]) -> dict[str, Experiment]:
    """The paper experiments to set beside `exp` (itself included), when `exp` is one of
    them other than the first and another has trials; {} otherwise."""
    found = present({**others, exp.name: exp})
    if exp.name not in found or exp.name == settings().paper_experiments[0] or len(found) < 2:
        return {}
    return found


def columns(
    exps: dict[str, Experiment], finals: dict[str, dict[str, dict[int, float]]]
) -> list[World]:
    """Each experiment's column, in `exps`' order (`finals`: experiment → condition → seed
    → final score)."""
    return [world(name, exp, finals[name]) for name, exp in exps.items()]


@dataclass(frozen=True)
class Across:
    """One condition's final scores in a world against the first world's, paired by seed."""

    world: str
    first: str
    label: str
    seeds: list[int]
    comp: Paired


def across(rows: list[World]) -> list[Across]:
    """Each later world's conditions against the first world's on the seeds both ran (at
    least 2)."""
    found = []
    first = rows[0]
    for w in rows[1:]:
        for label, mine in w.by_seed.items():
            theirs = first.by_seed.get(label, {})
            seeds = sorted(set(mine) & set(theirs))
            if len(seeds) < 2:
                continue
            comp = paired(np.array([mine[k] for k in seeds]), np.array([theirs[k] for k in seeds]))
            found.append(Across(w.name, first.name, label, seeds, comp))
    return found


def figure(exps: dict[str, Experiment], out: Path) -> pd.DataFrame:
    """worlds.png: Fig. 9's three-robot curves and Fig. 6 without curriculum, every world
    in one pair of axes; worlds.csv holds the numbers drawn."""
    tables = []
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 4.4), constrained_layout=True)
    for (name, exp), style in zip(exps.items(), STYLES * len(exps), strict=False):
        colour = figures.colours(exp)
        for cond in exp.conditions.values():
            band = figures.eval_band(cond, "steps", solo=False)
            if band.empty or not exp.is_paper(cond):
                continue  # the variants have their own figures
            named, shade = f"{name}: {figures.label(cond)} ({len(cond.trials)})", colour[cond.name]
            figures.band_line(
                left, band["multi_step"], band, "steps", shade, 0.15, fmt=style, label=named
            )
            tables.append(_tidy(band, name, figures.label(cond), "test-run steps", "steps"))
        without = exp.without_curriculum()
        if without is None:
            continue
        fig6 = figures.fig6_table(without).reset_index()
        fig6["multi_step"] = fig6["training_step"]
        for kind, shade, what in (
            ("wall", "tab:gray", "walls"),
            ("robot", "tab:purple", "robot contacts"),
        ):
            named = f"{name}: {what} ({len(without.trials)})"
            figures.band_line(
                right, fig6["multi_step"], fig6, kind, shade, 0.15, fmt=style, label=named
            )
            tables.append(_tidy(fig6, name, figures.label(without), what, kind))
    max_steps = max(int(e.trials[0].config["test"]["max_steps"]) for e in exps.values())
    left.set(
        xlabel="training steps with all robots",
        ylabel=f"mean test-run steps (≤ {max_steps})",
        ylim=(0, max_steps * 1.05),
        title="Fig. 9: learning performance, all robots (95 % bands)",
    )
    right.set(
        xlabel="training steps (three robots)",
        ylabel="events per window (a contact counts once)",
        title="Fig. 6: collisions per window, without curriculum (95 % bands)",
    )
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, title="experiment: condition (seeds)", title_fontsize=8)
    figures.save(fig, out, "worlds", svg=False)
    table = pd.concat(tables, ignore_index=True)
    table.to_csv(out / "worlds.csv", index=False)
    return table


def _tidy(band: pd.DataFrame, world: str, condition: str, what: str, prefix: str) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "experiment": world,
            "condition": condition,
            "what": what,
            "training_step": band["multi_step"].to_numpy(),
            "seeds": band["seeds"].to_numpy(),
            "mean": band[f"{prefix}_mean"].to_numpy(),
            "low": band[f"{prefix}_low"].to_numpy(),
            "high": band[f"{prefix}_high"].to_numpy(),
        }
    )

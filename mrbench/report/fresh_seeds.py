"""The confirmatory seeds against the exploratory ones of the same world, as `mrbench
compare` reads them: did the seeds that chose the analysis (0–9) predict the fresh ones
(10–19)? Exploratory, labelled so (docs/preregistration.md); written into the confirmatory
experiment's report as against_exploratory.md, with compare's overlays."""

from __future__ import annotations

from pathlib import Path
from typing import Final

from mrbench.report import compare, confirm, verdicts
from mrbench.report.aggregate import Condition, Experiment
from mrbench.report.settings import settings

NAME: Final = "against_exploratory"


def reference(exp: Experiment, others: dict[str, Experiment]) -> tuple[str, compare.Comparison]:
    """The first paper experiment (`paper_experiments`) whose world and curricula `exp`'s
    conditions can be compared with, and the comparison; CompareError naming each refusal
    where there is none."""
    why = []
    for name in settings().paper_experiments:
        ref = others.get(name)
        if ref is None or ref is exp:
            continue
        try:
            return name, compare.compare_experiments(exp, ref)
        except compare.CompareError as err:
            why.append(f"{name}: {err}")
    raise compare.CompareError(
        "; ".join(why) or f"none of {', '.join(settings().paper_experiments)} is reported beside it"
    )


def write(exp: Experiment, others: dict[str, Experiment], out: Path) -> list[Path]:
    """against_exploratory.md (and the overlays) into `out`; the reason in it where no
    paper experiment can be compared."""
    title = f"# `{exp.name}`, the confirmatory seeds, against the exploratory seeds"
    lead = (
        "Exploratory (docs/preregistration.md): the seeds that chose the analysis against the "
        "fresh ones, as distributions, by `mrbench compare`'s rules. No verdict of the plan "
        "reads this file."
    )
    path = out / f"{NAME}.md"
    done, total = confirm.complete(exp)
    if done < total:  # the plan's stopping rule holds for its seeds' exploratory reading too
        wait = f"Not compared yet: {done} of the plan's {total} trials are complete."
        path.write_text("\n".join([title, "", lead, "", wait, ""]))
        return [path]
    try:
        name, result = reference(exp, others)
    except compare.CompareError as err:
        path.write_text("\n".join([title, "", lead, "", f"Not compared: {err}", ""]))
        return [path]
    lines = compare.markdown(result, exp.name, name)
    sides = f"MINE: `{exp.name}`, seeds {_seeds(exp)}; REF: `{name}`, seeds {_seeds(others[name])}."
    path.write_text("\n".join([title, "", lead, sides, "", *lines[2:], *pooled(result)]))
    return [path, *compare.overlays(result, out)]


def pooled(result: compare.Comparison) -> list[str]:
    """Verdicts (a) and (c) by the report's criteria on both sides' seeds together, each
    condition as compare cut it (the plan's no-curriculum trials to their paper prefix)."""
    conditions = {
        pair.ref.curriculum: Condition(pair.name, [*pair.ref.trials, *pair.mine.trials])
        for pair in result.pairs
    }
    none, curriculum = (conditions.get(c) for c in settings().paper_conditions)
    found = [verdicts.walls_then_robots(none), verdicts.curriculum(curriculum, none)]
    n = {k: len(conditions[k].trials) for k in settings().paper_conditions if k in conditions}
    lines = ["", "## Both sets of seeds pooled", ""]
    lines += [
        "Exploratory, as above: the report's verdicts (a) and (c) on the seeds of both "
        f"together (n = {', '.join(f'{k} {v}' for k, v in n.items())}).",
        "",
    ]
    for v in found:
        lines += [f"- {v.claim}: **{v.word}**: {v.numbers}", f"  - criterion: {v.criterion}"]
    return [*lines, ""]


def _seeds(exp: Experiment) -> str:
    return ", ".join(map(str, sorted({t.seed for t in exp.trials})))

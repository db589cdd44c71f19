"""Read a run store: trials grouped by experiment and condition, with what was left out and why.

Only complete trials are pooled, and only those whose configs agree apart from the seed;
everything else is listed as excluded with its reason, so a partial sweep still reports.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

import pandas as pd
import yaml

from mrbench.report.settings import settings
from mrbench.store.runs import RETEST_DIR, config_diff, upgrade

_LOADER: Final = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml where built: 10× faster


class ReportError(ValueError):
    """The folders given hold nothing a report can be made of."""


@dataclass
class TrialData:
    path: Path
    experiment: str
    condition: str
    seed: int
    meta: dict[str, Any]
    config: dict[str, Any]
    train: pd.DataFrame
    evals: pd.DataFrame
    retests: dict[str, pd.DataFrame] = field(default_factory=dict)  # retest/<name>.csv
    # recount.last_traced: traced evaluation → confirmed passes per test run (None: solo)
    passes: dict[int, list[int] | None] = field(default_factory=dict, repr=False, compare=False)

    @property
    def name(self) -> str:
        return f"{self.experiment}/{self.condition}/seed={self.seed}"


@dataclass
class Condition:
    """The pooled trials of one condition of one experiment."""

    name: str
    trials: list[TrialData]
    # its rows of the report's table of measures (measures.of), computed once
    measures: pd.DataFrame | None = field(default=None, repr=False, compare=False)
    # those rows' positions by (seed, measure, axis), computed with them (measures.of)
    index: dict | None = field(default=None, repr=False, compare=False)

    @property
    def curriculum(self) -> str:
        return str(self.trials[0].config["curriculum"]["name"])

    @property
    def seeds(self) -> list[int]:
        return sorted(t.seed for t in self.trials)


@dataclass
class Experiment:
    name: str
    conditions: dict[str, Condition] = field(default_factory=dict)
    excluded: list[tuple[str, str]] = field(default_factory=list)  # (trial, why)

    @property
    def trials(self) -> list[TrialData]:
        return [t for c in self.conditions.values() for t in c.trials]

    def paper(self, curriculum: str) -> Condition | None:
        """The condition the verdicts read for `curriculum`: the one named
        `curriculum=<name>` alone, not a variant of it run beside it (`world=first`,
        `train.steps=…`), else the only condition with that curriculum (a variant experiment
        of its own); None where there is none, or several and none is named so."""
        exact = self.conditions.get(f"curriculum={curriculum}")
        if exact is not None:
            return exact
        found = [c for c in self.conditions.values() if c.curriculum == curriculum]
        return found[0] if len(found) == 1 else None

    def without_curriculum(self) -> Condition | None:
        """The paper's condition without curriculum (`paper_conditions[0]`)."""
        return self.paper(settings().paper_conditions[0])

    def with_curriculum(self) -> Condition | None:
        """The paper's curriculum condition (`paper_conditions[1]`)."""
        return self.paper(settings().paper_conditions[1])

    def curricula(self) -> list[Condition]:
        """The curriculum conditions (c) sets against no curriculum: the paper's where the
        experiment runs it, else every condition with a curriculum other than
        `paper_conditions[0]` (a user's own, e.g. fast robots first)."""
        paper = self.with_curriculum()
        if paper is not None:
            return [paper]
        none = settings().paper_conditions[0]
        return [c for c in self.conditions.values() if c.curriculum != none]

    def is_paper(self, cond: Condition) -> bool:
        """Whether `cond` is what the verdicts read for the paper's curriculum it runs."""
        paper = cond.curriculum in settings().paper_conditions
        return paper and self.paper(cond.curriculum) is cond


def _read_trial(meta_path: Path) -> TrialData | str:
    """A trial folder's data, or why it cannot be used."""
    folder = meta_path.parent
    if not folder.name.startswith("seed="):
        return "not a trial folder (expected …/<experiment>/<condition>/seed=<k>/)"
    try:
        meta = json.loads(meta_path.read_text())
        config = upgrade(yaml.load((folder / "config.yaml").read_text(), Loader=_LOADER))
        train = pd.read_csv(folder / "train.csv")
        evals = pd.read_csv(folder / "eval.csv")
        retests = {p.stem: pd.read_csv(p) for p in sorted((folder / RETEST_DIR).glob("*.csv"))}
    except (OSError, ValueError, yaml.YAMLError, pd.errors.EmptyDataError) as err:
        return f"unreadable: {type(err).__name__}: {str(err).splitlines()[0]}"
    if meta.get("status") == "complete":
        why = _incomplete_tables(meta, config, train, evals)
        if why:
            return f"unusable tables: {why}"
    return TrialData(
        folder,
        folder.parent.parent.name,
        folder.parent.name,
        int(folder.name.split("=", 1)[1]),
        meta,
        config,
        train,
        evals,
        retests,
    )


TRAIN_COLUMNS: Final = ("env_step", "multi_step", "present", "stage", "steps", "wall", "robot")
EVAL_COLUMNS: Final = ("eval", "env_step", "multi_step", "present", "stage", "steps")


def _incomplete_tables(
    meta: dict[str, Any], config: Any, train: pd.DataFrame, evals: pd.DataFrame
) -> str | None:
    """Why a complete trial's tables cannot be what it wrote (cut short, emptied, edited),
    or None: every column the report reads is there and filled, training reaches the
    trial's last step, and every evaluation holds train.eval_runs test runs."""
    for name, table, columns in (
        ("train.csv", train, TRAIN_COLUMNS),
        ("eval.csv", evals, EVAL_COLUMNS),
    ):
        if table.empty:
            return f"{name} has no rows"
        lacking = [c for c in columns if c not in table]
        if lacking:
            return f"{name} lacks {', '.join(lacking)}"
        empty = table[list(columns)].isna().any()  # (columns,) bool
        blank = [c for c in columns if empty[c]]
        # a row cut mid-line: numbers blank where every other row has one (a text column
        # such as ended_by is blank where nothing happened)
        numbers = table.select_dtypes("number")
        rest = numbers.iloc[:-1].notna().all() if len(table) > 1 else numbers.notna().all()
        last = numbers.iloc[-1].isna()
        blank += [c for c in numbers if rest[c] and last[c]]
        if blank:
            return f"{name} has blank {', '.join(map(str, blank))} (cut short?)"
    total = meta.get("steps_total")
    if isinstance(total, int) and int(train["env_step"].iloc[-1]) != total:
        return (
            f"train.csv ends at step {int(train['env_step'].iloc[-1]):,} of {total:,} (cut short?)"
        )
    cfg = config if isinstance(config, dict) else {}
    train_cfg = cfg.get("train") or {}
    every, warmup = train_cfg.get("eval_every"), (cfg.get("agent") or {}).get("warmup")
    if isinstance(total, int) and isinstance(every, int) and isinstance(warmup, int):
        due = [s for s in range(every, total + 1, every) if s >= warmup]  # loop.evaluation_steps
        found = evals.groupby("eval")["env_step"].first()
        if len(found) < len(due) or (len(due) and int(found.iloc[-1]) < due[-1]):
            return (
                f"eval.csv has {len(found)} of the {len(due)} evaluations the trial makes, "
                f"the last at step {int(found.iloc[-1]) if len(found) else 0:,} (cut short?)"
            )
    runs = train_cfg.get("eval_runs")
    if isinstance(runs, int):
        short = evals.groupby("eval").size().loc[lambda n: n != runs]
        if len(short):
            return (
                f"eval.csv's evaluation {int(short.index[0])} has {int(short.iloc[0])} of "
                f"{runs} test runs (cut short?)"
            )
    return None


def _without_seed(config: dict[str, Any]) -> str:
    return json.dumps({k: v for k, v in config.items() if k != "seed"}, sort_keys=True)


def load(paths: list[Path], partial: bool = False) -> dict[str, Experiment]:
    """Every trial under `paths`, grouped; a `ReportError` if there is none. With
    `partial`, trials still running or stopped are pooled too, with the tables they have
    written so far (`mrbench compare` cuts every trial to the steps all of them cover)."""
    metas: list[Path] = []
    for path in paths:
        if not path.is_dir():
            raise ReportError(f"RUNS_DIR {path}: no such folder")
        metas += sorted(p.resolve() for p in path.rglob("meta.json"))
    if not metas:
        where = ", ".join(str(p) for p in paths)
        raise ReportError(
            f"RUNS_DIR {where}: no trial folders (meta.json) found; run `mrbench run` first"
        )
    experiments: dict[str, Experiment] = {}
    for meta_path in sorted(set(metas)):
        data = _read_trial(meta_path)
        folder = meta_path.parent
        exp = experiments.setdefault(
            folder.parent.parent.name, Experiment(folder.parent.parent.name)
        )
        if isinstance(data, str):
            exp.excluded.append((str(folder), data))
            continue
        status = data.meta.get("status")
        if status != "complete" and not (partial and len(data.train) and len(data.evals)):
            done, total = data.meta.get("steps_done", 0), data.meta.get("steps_total", "?")
            why = (
                f"{status} at step {done:,} of {total:,}" if isinstance(total, int) else str(status)
            )
            if data.meta.get("error"):
                why += f": {data.meta['error']}"
            exp.excluded.append((data.name, why))
            continue
        cond = exp.conditions.setdefault(data.condition, Condition(data.condition, []))
        twin = next((t for t in cond.trials if t.seed == data.seed), None)
        if twin is not None:  # the same trial in two of the folders given: it counts once
            exp.excluded.append((str(folder), f"the same trial as {twin.path}: counted once"))
            continue
        if cond.trials and _without_seed(cond.trials[0].config) != _without_seed(data.config):
            keys = config_diff(cond.trials[0].config, data.config)
            keys = [k for k in keys if k != "seed"]
            exp.excluded.append(
                (
                    data.name,
                    f"config differs from {cond.trials[0].name} in {', '.join(keys)}: not pooled",
                )
            )
            continue
        cond.trials.append(data)
    if not any(exp.conditions for exp in experiments.values()):
        lines = "; ".join(f"{t}: {why}" for e in experiments.values() for t, why in e.excluded)
        what = "trial with tables" if partial else "complete trial"
        raise ReportError(f"no {what} to report on ({lines})")
    return experiments

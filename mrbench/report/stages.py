"""The curriculum examined stage by stage: what each stage's test runs and training windows
show, per robot, so a verdict on (c) rests on measurements, not guesses.

Tables (one row per condition × stage, or × stage × robot), pooled over seeds as the mean
of per-seed values with a 95 % bootstrap interval over seeds:
- test runs: mean test-run steps, and who ended them (`ended_by`) and how (`end`);
- training: collisions per window, per robot, and the robot's ε (frozen robots act greedily);
- the same against each robot's own learning steps, so the conditions compare as learners;
- the slow robot's greedy skill: its solo test runs at the end of stage 1, how often it
  ends the three-robot test runs while frozen, and after it learns again;
- per seed, the network the slow robot is frozen with against the trial's final score.
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from scipy.stats import spearmanr

from mrbench.config import curriculum
from mrbench.report.aggregate import Condition, Experiment, TrialData
from mrbench.report.settings import settings
from mrbench.report.stats import Comparison, mean_band, prob_improvement
from mrbench.sim.arena import Arena
from mrbench.store.runs import traced


def band(values: list[float]) -> str:
    """`mean [low, high]` over seeds (the value alone for one seed)."""
    x = np.array([v for v in values if not np.isnan(v)], dtype=float)
    if x.size == 0:
        return "–"
    if x.size == 1:
        return f"{x[0]:.1f}"  # one seed: no interval
    mean, low, high = (float(v[0]) for v in mean_band(x[:, None]))
    return f"{mean:.1f} [{low:.1f}, {high:.1f}]"


def _pooled(
    key: dict[str, object], seeds: list[dict[str, float]], **after_n: object
) -> dict[str, object]:
    """One row of a stage table: `key`, the seeds counted (n), `after_n`, then each of the
    seeds' values banded over them (every seed's dict has the same keys, in column order)."""
    return {**key, "n": len(seeds), **after_n} | {k: band([v[k] for v in seeds]) for k in seeds[0]}


def _column(df: pd.DataFrame, name: str, fill: object = np.nan) -> pd.Series:
    """A column of a trial's table, or `fill` where the table has none (older runs)."""
    return df[name] if name in df else pd.Series(fill, index=df.index)


def _learning(cond: Condition, stage: str, robot: str) -> bool:
    """Whether the robot learns in the stage (else it acts greedily, frozen)."""
    for s in cond.trials[0].config["curriculum"]["stages"]:
        if s["name"] == stage:
            return learns(s, robot)
    return True


def fixed_lengths(config: dict) -> list[int | None]:
    """Each curriculum stage's steps as the trial ran them (config/curriculum.stages
    resolves them: fixed lengths times `curriculum.scale`), None for the stage that runs
    the rest of train.steps."""
    plan = config["curriculum"]["stages"]
    resolved = curriculum.stages(
        OmegaConf.create(config["curriculum"]),
        list(config["robots"]["agents"]),
        int(config["train"]["steps"]),
    )
    return [s.steps if raw["steps"] else None for raw, s in zip(plan, resolved, strict=True)]


def stage_lengths(exp: Experiment) -> list[int]:
    """The lengths of the curricula's fixed stages as run (10,000 alone, 6,000 frozen, times
    `curriculum.scale`): the spans of learning steps over which the conditions' learners
    are compared."""
    lengths = (fixed_lengths(c.trials[0].config) for c in exp.conditions.values())
    return sorted({n for each in lengths for n in each if n})


def learns(stage: dict, robot: str) -> bool:
    """Whether a curriculum stage (its config) trains the robot: `learning` null is all."""
    return stage["learning"] is None or robot in stage["learning"]


def _present(table: pd.DataFrame, robot: str) -> pd.Series:
    """Which rows (training windows) of a trial's table the robot was in the arena for."""
    return table["present"].astype(str).str.split(",").map(lambda p: robot in p)


def ended_by(evals: pd.DataFrame, robot: str) -> pd.Series:
    """Which test runs `robot` ended (a contact both robots made names both)."""
    names = _column(evals, "ended_by", "").fillna("").astype(str).str.split("+")
    return names.map(lambda n: robot in n)


def own_windows(cond: Condition, trial: TrialData, robot: str, span: int | None) -> pd.DataFrame:
    """The trial's training windows in which `robot` learned: the first `span` learning
    steps of them (all of them for None). Windows where it is frozen or absent do not count."""
    tr = trial.train
    learning = tr["stage"].map(lambda st: _learning(cond, st, robot))
    tr = tr[_present(tr, robot) & learning]
    return tr if span is None else tr[tr["steps"].cumsum() <= span]


def _stages(cond: Condition) -> list[str]:
    """The condition's stage names in the order its trials went through them."""
    return list(dict.fromkeys(cond.trials[0].train["stage"]))


def stage_values(trial: TrialData) -> dict[str, float]:
    """One trial's test runs per stage, named `stage <name>: …`: the mean test-run steps,
    the share of test runs each robot present ended by a wall or, with another robot
    present, a robot, and the share that lasted to the end (computed once per trial; the
    stage table and `mrbench compare` read them)."""
    # kept beside the dataclass's fields, not in one: a trial cut by `compare.upto`
    # (dataclasses.replace) starts without it and computes its own
    values = trial.__dict__.get("_stage_values")
    if values is None:
        values = {}
        ended = _column(trial.evals, "ended_by", "").fillna("").astype(str)
        robots = list(trial.config["robots"]["agents"])
        by = {robot: ended_by(trial.evals, robot) for robot in robots}  # (runs,) bool each
        for stage, ev in trial.evals.groupby("stage", sort=False):
            present = sorted({a for p in ev["present"].astype(str) for a in p.split(",")})
            values[f"stage {stage}: mean test-run steps"] = float(ev["steps"].mean())
            kinds = ("wall", "robot") if len(present) > 1 else ("wall",)
            for robot, kind in itertools.product(present, kinds):
                hit = by[robot][ev.index] & (ev["end"] == kind)
                values[f"stage {stage}: {robot} ended by {kind} %"] = float(100 * hit.mean())
            values[f"stage {stage}: lasted %"] = float(100 * (ended[ev.index] == "").mean())
        trial.__dict__["_stage_values"] = values
    return values


def test_run_table(exp: Experiment) -> pd.DataFrame:
    """Per condition and stage: the mean test-run steps and the share of test runs that
    each robot ended (by hitting a wall or a robot) or that lasted to the end, mean over
    seeds of `stage_values` (0 % for a robot absent, or alone with nothing to hit)."""
    rows = []
    for cond in exp.conditions.values():
        agents = list(cond.trials[0].config["robots"]["agents"])
        for stage in _stages(cond):
            seeds, evals = [], []
            for t in cond.trials:
                ev = t.evals[t.evals["stage"] == stage]
                if ev.empty:
                    continue
                values = stage_values(t)
                seed = {"steps": values[f"stage {stage}: mean test-run steps"]}
                for a, kind in itertools.product(agents, ("wall", "robot")):
                    seed[f"{a} ({kind}) %"] = values.get(
                        f"stage {stage}: {a} ended by {kind} %", 0.0
                    )
                seeds.append(seed | {"lasted %": values[f"stage {stage}: lasted %"]})
                evals.append(ev["eval"].nunique())
            if seeds:
                key = {"condition": cond.name, "stage": stage}
                rows.append(_pooled(key, seeds, evaluations=f"{np.mean(evals):.0f}"))
    return pd.DataFrame(rows)


def training(exp: Experiment) -> pd.DataFrame:
    """Per condition, stage and robot: collisions with walls and robots per training
    window (`robot`: the contacts it was charged with; `made`: those it moved into, – where
    the trials did not count them), the share of windows it drove against s (mean progress
    < 0: counterclockwise) and its mean ε over the stage (frozen robots act greedily: ε 0)."""
    rows = []
    for cond in exp.conditions.values():
        agents = list(cond.trials[0].config["robots"]["agents"])
        for stage in _stages(cond):
            for a in agents:
                seeds, eps, windows = [], [], 0
                for t in cond.trials:
                    tr = t.train[t.train["stage"] == stage]
                    tr = tr[_present(tr, a)]
                    if tr.empty:
                        continue
                    progress = _column(tr, f"progress_{a}")
                    seeds.append(
                        {
                            "wall / window": _column(tr, f"wall_{a}").mean(),
                            "robot / window": _column(tr, f"robot_{a}").mean(),
                            "made / window": _column(tr, f"made_{a}").mean(),  # NaN: not counted
                            "against s %": np.nan
                            if progress.isna().all()
                            else 100 * (progress < 0).mean(),
                        }
                    )
                    eps.append(_column(tr, f"epsilon_{a}").mean())
                    windows = len(tr)
                if seeds:
                    key = {"condition": cond.name, "stage": stage, "robot": a}
                    row = _pooled(key, seeds, windows=windows)
                    learning = _learning(cond, stage, a)
                    rows.append(
                        row | {"mean ε": f"{np.mean(eps):.3f}" if learning else "0 (frozen)"}
                    )
    return pd.DataFrame(rows)


def slow_skill(exp: Experiment, slow: str) -> pd.DataFrame:
    """The slow robot's greedy skill over the curriculum, per evaluation group: test-run
    steps, the share of test runs it ended, and its distance per test-run step (mm)."""
    rows = []
    for cond in exp.conditions.values():
        if slow not in cond.trials[0].config["robots"]["agents"]:
            continue
        for stage in _stages(cond):
            for part in ("first", "last"):
                seeds = []
                for t in cond.trials:
                    ev = t.evals[t.evals["stage"] == stage]
                    if ev.empty:
                        continue
                    k = ev["eval"].min() if part == "first" else ev["eval"].max()
                    ev = ev[ev["eval"] == k]
                    by = _column(ev, "ended_by", "").fillna("").astype(str)
                    speed = _column(ev, f"distance_{slow}") / ev["steps"].clip(lower=1)
                    seeds.append(
                        {
                            "test-run steps": ev["steps"].mean(),
                            f"ended by {slow} %": 100 * (by == slow).mean(),
                            f"{slow} mm / step": 1000 * speed.mean(),
                        }
                    )
                if seeds:
                    key = {"condition": cond.name, "stage": stage}
                    rows.append(_pooled(key | {"evaluation": f"{part} of stage"}, seeds))
    return pd.DataFrame(rows)


def hand_over(exp: Experiment, slow: str, finals: dict[str, dict[int, float]]) -> pd.DataFrame:
    """Per seed of each condition that freezes `slow`: the greedy test-run steps of the
    network it is frozen with (its last evaluation before the freeze, or its best under
    `curriculum.hand_over=best`), its best one, and the trial's final score beside the
    final score of the same seed without curriculum (`finals`: condition → seed → score)."""
    rows = []
    baseline = exp.without_curriculum()
    for cond in exp.conditions.values():
        plan = [s["name"] for s in cond.trials[0].config["curriculum"]["stages"]]
        frozen = [k for k, name in enumerate(plan) if k and not _learning(cond, name, slow)]
        if not frozen:
            continue
        before = plan[frozen[0] - 1]  # the stage that trains the network handed over
        best = cond.trials[0].config["curriculum"]["hand_over"] == "best"  # upgraded on load
        for t in cond.trials:
            means = t.evals[t.evals["stage"] == before].groupby("eval")["steps"].mean()
            if means.empty:
                continue
            rows.append(
                {
                    "condition": cond.name,
                    "seed": t.seed,
                    "handed over": f"{(means.max() if best else means.iloc[-1]):.1f}",
                    "best before the freeze": f"{means.max():.1f}",
                    "final": f"{finals[cond.name][t.seed]:.1f}",
                    "final without curriculum": (
                        f"{finals[baseline.name][t.seed]:.1f}"
                        if baseline is not None and t.seed in finals[baseline.name]
                        else "–"
                    ),
                }
            )
    return pd.DataFrame(rows)


def hand_over_rho(rows: pd.DataFrame) -> tuple[float, float] | None:
    """Spearman ρ and its p between the handed-over and the final scores of one condition's
    rows of `hand_over`; None below 3 seeds or where either does not vary."""
    if len(rows) < 3 or rows["handed over"].nunique() < 2 or rows["final"].nunique() < 2:
        return None
    rho, p = spearmanr(rows["handed over"].astype(float), rows["final"].astype(float))
    return float(rho), float(p)


def own_learning(exp: Experiment, spans: list[int]) -> pd.DataFrame:
    """Per condition and robot: collisions per training window over the robot's first
    `spans` learning steps (and over all of them), counted in its own learning steps, so
    the two conditions compare as learners: does a robot learn faster alone first (the
    slow one, §4.2's first reason), or beside a frozen slow robot (the fast ones, its
    second)? Windows where the robot is frozen or absent do not count."""
    rows = []
    for cond in exp.conditions.values():
        for a in cond.trials[0].config["robots"]["agents"]:
            for span in [*spans, None]:
                learned = (own_windows(cond, t, a, span) for t in cond.trials)
                seeds = [
                    {
                        "wall / window": _column(tr, f"wall_{a}").mean(),
                        "robot / window": _column(tr, f"robot_{a}").mean(),
                    }
                    for tr in learned
                    if not tr.empty
                ]
                if seeds:
                    steps = "all" if span is None else f"first {span:,}"
                    key = {"condition": cond.name, "robot": a, "its learning steps": steps}
                    rows.append(_pooled(key, seeds))
    return pd.DataFrame(rows)


def axis_edges(exp: Experiment) -> list[int]:
    """`by_axis`' bin edges: training cut in quarters of its last evaluated step, each on
    an evaluation step (`train.eval_every`)."""
    last = max(int(t.evals["env_step"].max()) for t in exp.trials)
    every = int(exp.trials[0].config["train"]["eval_every"])
    return sorted({every * round(last * i / 4 / every) for i in range(5)} | {last})


def by_axis(exp: Experiment, edges: list[int]) -> pd.DataFrame:
    """Mean test-run steps of the three-robot evaluations in bins of each step axis: what
    Fig. 9 credits the curriculum with when its solo stage counts (env_step) or not."""
    rows = []
    for cond in exp.conditions.values():
        everyone = set(cond.trials[0].config["robots"]["agents"])
        for axis in ("multi_step", "env_step"):
            row = {"condition": cond.name, "axis": axis, "n": len(cond.trials)}
            for lo, hi in itertools.pairwise(edges):
                per_seed = []
                for t in cond.trials:
                    ev = t.evals[t.evals["present"].astype(str).str.split(",").map(set) == everyone]
                    ev = ev[(ev[axis] > lo) & (ev[axis] <= hi)]
                    per_seed.append(ev["steps"].mean() if len(ev) else np.nan)
                row[f"({lo:,}, {hi:,}]"] = band(per_seed)
            rows.append(row)
    return pd.DataFrame(rows)


def markdown(table: pd.DataFrame) -> list[str]:
    """A pandas table as markdown lines (no tabulate needed)."""
    if table.empty:
        return ["(no data)"]
    cols = list(table.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in table.to_numpy()]
    return lines


def direction_groups(exp: Experiment) -> dict[str, dict[str, list[int]]]:
    """condition → the way its robots drove round the ring at the end of training → seeds.
    A robot's way is the sign of its mean progress along the centre line over the late
    training windows (the last 1/`late_part`): `+` along the arena's s coordinate, `−`
    against it, one sign per robot, slowest first (`by_speed`). Empty for runs without
    progress."""
    groups: dict[str, dict[str, list[int]]] = {}
    for cond in exp.conditions.values():
        for t in cond.trials:
            late = t.train.iloc[-settings().late(len(t.train)) :]
            means = [_column(late, f"progress_{a}").mean() for a in _agents(t)]
            if any(np.isnan(m) for m in means):
                return {}
            groups.setdefault(cond.name, {}).setdefault(_signs(means), []).append(t.seed)
    return groups


def direction(exp: Experiment, finals: dict[str, dict[int, float]]) -> pd.DataFrame:
    """Per condition and way round (`direction_groups`): the seeds, their final scores
    (`finals`: condition → seed → score) and the way round of their last traced test runs."""
    trials = {(t.condition, t.seed): t for t in exp.trials}
    rows = []
    for name, groups in direction_groups(exp).items():
        for way, seeds in sorted(groups.items()):
            tested = [test_run_way(trials[(name, s)]) for s in seeds]
            rows.append(
                {
                    "condition": name,
                    "way round": way,
                    "n": len(seeds),
                    "seeds": ", ".join(map(str, seeds)),
                    "final": band([finals[name][s] for s in seeds]),
                    "last traced test runs": ", ".join(
                        f"{w} ×{tested.count(w)}" for w in sorted(set(tested))
                    ),
                }
            )
    return pd.DataFrame(rows)


def direction_leads(exp: Experiment, finals: dict[str, dict[int, float]]) -> dict[str, Comparison]:
    """condition → P(the final score of a seed whose robots all drove along s at the end of
    training is higher than one whose robots all drove against it), where each group has
    at least 2 seeds (`finals`: condition → seed → score). Grouped after the fact: a lead,
    not a test."""
    leads = {}
    for name, groups in direction_groups(exp).items():
        along, against = (
            next((seeds for way, seeds in groups.items() if set(way) == {sign}), [])
            for sign in ("+", "−")
        )
        if min(len(along), len(against)) >= 2:
            x, y = (np.array([finals[name][s] for s in seeds]) for seeds in (along, against))
            leads[name] = prob_improvement(x, y)
    return leads


def _agents(trial: TrialData) -> list[str]:
    return by_speed(trial.config["robots"]["agents"])


def _signs(values: list[float]) -> str:
    return "".join("+" if v > 0 else "−" for v in values)


def test_run_way(trial: TrialData) -> str:
    """The way round the robots drove in the trial's last traced evaluation with all of
    them: the sign of each robot's progress along the centre line summed over its test runs
    (`trajectories/eval-*.npz`; "–" where none was traced), slowest robot first."""
    agents = _agents(trial)
    arena = Arena.from_config(OmegaConf.create(trial.config["arena"]))
    for path in reversed(traced(trial.path).values()):
        with np.load(path) as trace:
            names = [str(a) for a in trace["agents"]]
            if sorted(names) != sorted(agents):
                continue  # the slow robot alone
            progress = []
            for agent in agents:
                k, total = names.index(agent), 0.0
                for run, steps in enumerate(trace["steps"]):
                    s = arena.arc_length(trace["poses"][run, : int(steps) + 1, k, :2])  # (T+1,)
                    total += float(arena.arc_step(s[:-1], s[1:]).sum())
                progress.append(total)
            return _signs(progress)
    return "–"


def by_speed(agents: dict[str, float]) -> list[str]:
    """The robots' names, slowest first (ties by name): an order no YAML dump reshuffles."""
    return sorted(agents, key=lambda a: (agents[a], a))

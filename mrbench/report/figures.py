"""The paper's figures from pooled trials: Fig. 6, Fig. 9, overtakes, Fig. 7/8 trajectories.

Each curve is the mean over seeds with a 95 % bootstrap band; the CSV beside a figure
holds exactly the numbers drawn.
"""

from __future__ import annotations

import itertools
import math
import textwrap
from pathlib import Path
from typing import Any, Final

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.patches import Circle
from omegaconf import OmegaConf

from mrbench.report import collisions, measures
from mrbench.report.aggregate import Condition, Experiment, TrialData
from mrbench.report.settings import settings
from mrbench.report.stats import mean_band
from mrbench.sim.arena import Arena
from mrbench.store.runs import traced
from mrbench.view.palette import ROBOT_COLOURS
from mrbench.view.picture import draw_corridor

plt.rcParams["svg.hashsalt"] = "mrbench"  # the same runs give the same files


def label(condition: Condition) -> str:
    """The curriculum's label (its name where `labels` has none), with the condition's
    other overrides (e.g. world=clockwise)."""
    base = settings().labels.get(condition.curriculum, condition.curriculum)
    extra = [p for p in condition.name.split(",") if not p.startswith("curriculum=")]
    return ", ".join([base, *extra])


def alone(condition: Condition) -> str:
    """Who drives in the curriculum's first stage, for its legend: "slow robot" where that
    is the slowest robot by itself (the paper's), else the robots' names."""
    speeds = condition.trials[0].config["robots"]["agents"]
    present = condition.trials[0].config["curriculum"]["stages"][0]["present"] or list(speeds)
    if list(present) == [min(speeds, key=lambda a: (speeds[a], a))]:
        return "slow robot"
    return ", ".join(present)


TITLE_WIDTH: Final = 135  # characters that fit one title line of a 12-inch figure

OTHER_COLOURS: Final = ("tab:purple", "tab:brown", "tab:olive", "tab:cyan", "tab:pink")


def colours(exp: Experiment) -> dict[str, str]:
    """Each condition's colour: its curriculum's, or for a curriculum `colours` does not
    name or a condition with other overrides (e.g. world=clockwise) the next of
    `OTHER_COLOURS` no named one uses, in the conditions' order: no two conditions share
    a colour."""
    named = {
        cond.name: settings().colours.get(cond.curriculum)
        for cond in exp.conditions.values()
        if cond.name == f"curriculum={cond.curriculum}"
    }
    others = itertools.cycle([c for c in OTHER_COLOURS if c not in named.values()] or OTHER_COLOURS)
    return {cond: named.get(cond) or next(others) for cond in exp.conditions}


def _seeds(n: int) -> str:
    return f"{n} seed{'' if n == 1 else 's'}"


def save(fig: plt.Figure, out: Path, stem: str, svg: bool = True) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{stem}.png"]
    fig.savefig(paths[0], dpi=110, metadata={"Software": None})
    if svg:
        paths.append(out / f"{stem}.svg")
        fig.savefig(paths[1], metadata={"Date": None})
    plt.close(fig)
    return paths


def band_line(
    ax: plt.Axes,
    x: Any,
    table: pd.DataFrame,
    prefix: str,
    colour: str,
    alpha: float,
    label: str,
    fmt: str = "-",
) -> None:
    """The mean curve `<prefix>_mean` of a band table, drawn `fmt` and labelled, and its
    95 % band (`_low`, `_high`) over `x`, in one colour."""
    ax.plot(x, table[f"{prefix}_mean"], fmt, color=colour, label=label)
    ax.fill_between(x, table[f"{prefix}_low"], table[f"{prefix}_high"], color=colour, alpha=alpha)


def _band_frame(wide: pd.DataFrame, prefix: str) -> pd.DataFrame:
    mean, low, high = mean_band(wide.to_numpy().T)
    return pd.DataFrame(
        {f"{prefix}_mean": mean, f"{prefix}_low": low, f"{prefix}_high": high}, index=wide.index
    )


def fig6_table(cond: Condition) -> pd.DataFrame:
    """Fig. 6's numbers: wall collisions and robot–robot contacts per three-robot training
    window, mean over seeds with 95 % bands, indexed by training step."""
    wall, robot = (
        pd.concat(
            [
                measures.windows(cond, t, measure).groupby(level=0).mean().rename(t.seed)
                for t in cond.trials
            ],
            axis=1,
            join="inner",
        )
        for measure in (measures.WALL, measures.CONTACTS)
    )
    table = pd.concat([_band_frame(wall, "wall"), _band_frame(robot, "robot")], axis=1)
    table.index.name = "training_step"
    table.insert(0, "seeds", wall.shape[1])
    return table


TITLE_CHARS: Final = 76  # Fig. 6's title on one line, at its width; a longer one breaks


def fig6(exp: Experiment, cond: Condition, out: Path) -> pd.DataFrame:
    """Fig. 6: wall collisions and robot–robot contacts per training window, mean over
    seeds, one unit: a contact between two robots is one event (collisions.py)."""
    window = int(cond.trials[0].config["train"]["window"])
    table = fig6_table(cond)
    seeds = int(table["seeds"].iloc[0])
    counted = all(collisions.contacts(t)[1] for t in cond.trials)
    robot_label = "robot–robot contacts" + ("" if counted else " (robot collisions / 2)")
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    for kind, colour, name in (
        ("wall", "tab:gray", "collisions with walls"),
        ("robot", "tab:purple", robot_label),
    ):
        band_line(ax, table.index, table, kind, colour, 0.25, label=name)
    what, of = f"{exp.name}: Fig. 6, {label(cond)},", f"mean of {_seeds(seeds)} (95 % band)"
    between = " " if len(what + of) < TITLE_CHARS else "\n"
    ax.set(
        xlabel="training steps (three robots)",
        ylabel=f"events per {window} steps (a contact counts once)",
        title=what + between + of,
    )
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, out, "fig6_collisions")
    table.to_csv(out / "fig6_collisions.csv")
    return table


BANDS: Final = {  # eval_band's (column, solo) → the table's measure
    ("steps", False): measures.TEST_STEPS,
    ("steps", True): measures.ALONE_STEPS,
    ("overtakes", False): measures.OVERTAKES,
}


def eval_band(cond: Condition, column: str, solo: bool) -> pd.DataFrame:
    """The mean over seeds of an evaluation curve with its 95 % band, by evaluation, with
    the first trial's step axes: `column` steps or overtakes, `solo` a curriculum's first
    stage."""
    frames, axes = [], None
    for t in cond.trials:
        df = measures.curve(cond, t, BANDS[column, solo])
        frames.append(df["value"].rename(t.seed))
        axes = df[["env_step", "multi_step"]] if axes is None else axes
    wide = pd.concat(frames, axis=1, join="inner")
    if wide.empty:
        return pd.DataFrame()
    band = _band_frame(wide, column)
    band.insert(0, "seeds", wide.shape[1])
    return pd.concat([axes.loc[band.index], band], axis=1)


def _stage_one(cond: Condition) -> str:
    """Fig. 9's CSV name for a curriculum's first stage's evaluations."""
    who = alone(cond)
    return f"{'slow' if who == 'slow robot' else who} alone (stage 1)"


def fig9(exp: Experiment, out: Path) -> pd.DataFrame:
    """Fig. 9: learning with and without curriculum, against three-robot and all steps."""
    tables = []
    for cond in exp.conditions.values():
        for solo in (False, True):
            band = eval_band(cond, "steps", solo)
            if band.empty:
                continue
            band.insert(0, "robots", _stage_one(cond) if solo else "all robots")
            band.insert(0, "condition", label(cond))
            tables.append(band.reset_index())
    table = pd.concat(tables, ignore_index=True)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True, constrained_layout=True)
    for ax, axis, xlabel in (
        (axes[0], "multi_step", "training steps with all robots"),
        (axes[1], "env_step", "all environment steps (curriculum stage 1 included)"),
    ):
        for cond in exp.conditions.values():
            rows = table[table["condition"] == label(cond)]
            colour = colours(exp)[cond.name]
            for robots, style in (("all robots", "-"), (_stage_one(cond), ":o")):
                part = rows[rows["robots"] == robots]
                if part.empty or (robots != "all robots" and axis == "multi_step"):
                    continue
                name = label(cond) + ("" if robots == "all robots" else f": {alone(cond)} alone")
                band_line(ax, part[axis], part, "steps", colour, 0.2, fmt=style, label=name)
        ax.set(xlabel=xlabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    max_steps = int(exp.trials[0].config["test"]["max_steps"])
    axes[0].set(ylabel=f"mean test-run steps (≤ {max_steps})", ylim=(0, max_steps * 1.05))
    seeds = ", ".join(f"{_seeds(len(c.trials))} {label(c)}" for c in exp.conditions.values())
    title = f"{exp.name}: Fig. 9, learning performance"
    line = f"{title} ({seeds}; 95 % bands)"
    if len(exp.conditions) > 2 or len(line) > TITLE_WIDTH:  # one line would run off
        fig.suptitle(f"{title} (95 % bands)\n" + textwrap.fill(seeds, TITLE_WIDTH))
    else:
        fig.suptitle(line)
    save(fig, out, "fig9_curriculum")
    table.to_csv(out / "fig9_curriculum.csv", index=False)
    return table


def overtake_table(exp: Experiment) -> pd.DataFrame:
    """Overtakes per test run at each evaluation (all robots present), by condition: the
    numbers of the overtakes figure and of verdict (b)."""
    tables = []
    for cond in exp.conditions.values():
        band = eval_band(cond, "overtakes", solo=False)
        if not band.empty:
            band.insert(0, "condition", label(cond))
            tables.append(band.reset_index())
    return pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()


def overtakes(exp: Experiment, out: Path) -> pd.DataFrame:
    """The overtakes figure and its CSV (overtake_table)."""
    table = overtake_table(exp)
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    for cond in exp.conditions.values():
        band = table[table["condition"] == label(cond)] if not table.empty else table
        if band.empty:
            continue
        colour = colours(exp)[cond.name]
        band_line(ax, band["multi_step"], band, "overtakes", colour, 0.2, label=label(cond))
    ax.set(
        xlabel="training steps with all robots",
        ylabel="overtakes of the slow robot per test run",
        title=f"{exp.name}: overtakes (mean over seeds, 95 % band)",
    )
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, out, "overtakes", svg=False)
    table.to_csv(out / "overtakes.csv", index=False)
    return table


# --- Fig. 7 / Fig. 8: test runs drawn from above ---------------------------------------


def _traces(exp: Experiment) -> list[tuple[TrialData, int, dict[str, Any]]]:
    found = []
    for t in exp.trials:
        for k, path in traced(t.path).items():
            with np.load(path) as data:
                found.append((t, k, {key: data[key] for key in data.files}))
    return found


def pick_runs(exp: Experiment) -> tuple[tuple | None, tuple | None, tuple | None]:
    """(a late run with the most overtakes, else the longest late run; a late run that
    ended in a robot collision; the longest late run), each (trial, eval, run, score, trace)."""
    best_overtake, robot_hit, longest = None, None, None
    for t, k, data in sorted(_traces(exp), key=lambda x: (-x[1], x[0].name)):
        if len(data["agents"]) < len(t.config["robots"]["agents"]):
            continue  # the slow robot alone: nothing to overtake
        rows = t.evals[t.evals["eval"] == k].set_index("run")
        for j in range(len(data["steps"])):
            score = int(rows.loc[j, "overtakes"])
            if score > 0 and (
                best_overtake is None or (k, score) > (best_overtake[1], best_overtake[3])
            ):
                best_overtake = (t, k, j, score, data)
            if robot_hit is None and rows.loc[j, "end"] == "robot":
                robot_hit = (t, k, j, 0, data)
            steps = int(data["steps"][j])
            if longest is None or (k, steps) > (longest[1], int(longest[4]["steps"][longest[2]])):
                longest = (t, k, j, 0, data)
    return best_overtake or longest, robot_hit, longest


def _draw_run(
    ax: plt.Axes, trial: TrialData, data: dict, j: int, every: int, last: int | None
) -> None:
    arena = Arena.from_config(OmegaConf.create(trial.config["arena"]))
    draw_corridor(ax, arena)
    steps = int(data["steps"][j])
    first = 0 if last is None else max(0, steps - last)
    radius = float(trial.config["robots"]["diameter"]) / 2
    for i, agent in enumerate(data["agents"]):
        colour = ROBOT_COLOURS[i % len(ROBOT_COLOURS)]
        poses = data["poses"][j, first : steps + 1, i]
        ax.plot(poses[:, 0], poses[:, 1], color=colour, lw=0.8, alpha=0.6)
        shown = [*range(0, len(poses), every), len(poses) - 1]
        for n, idx in enumerate(shown):
            x, y, yaw = poses[idx]
            alpha = 0.25 + 0.75 * n / max(len(shown) - 1, 1)
            ax.add_patch(Circle((x, y), radius, color=colour, alpha=alpha * 0.6, lw=0))
            ax.plot(
                [x, x + radius * math.cos(yaw)],
                [y, y + radius * math.sin(yaw)],
                color="k",
                lw=0.6,
                alpha=alpha,
            )
        ax.plot([], [], color=colour, lw=6, label=str(agent))
    (ox, oy), t = arena.outer, arena.wall_thickness
    ax.set(
        xlim=(-ox - t, ox + t),
        ylim=(-oy - t, oy + t),
        aspect="equal",
        xlabel="x (m)",
        ylabel="y (m)",
    )
    ax.legend(loc="upper right", fontsize=7)


def trajectories(exp: Experiment, out: Path) -> dict[str, str]:
    """Fig. 7 (an overtake, every 20 steps) and Fig. 8 (a robot–robot collision, every 10)."""
    overtake, hit, _ = pick_runs(exp)
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.6), constrained_layout=True)
    chosen = {}
    first = (
        "Fig. 7-style: an overtake"
        if overtake and overtake[3]
        else "the longest late test run (no overtake)"
    )
    for ax, pick, every, last, what in (
        (axes[0], overtake, 20, None, first),
        (axes[1], hit, 10, 60, "Fig. 8-style: a robot–robot collision"),
    ):
        if pick is None:
            ax.text(0.5, 0.5, f"{what}:\nnone in the recorded test runs", ha="center", va="center")
            ax.set_axis_off()
            continue
        trial, k, j, _, data = pick
        _draw_run(ax, trial, data, j, every, last)
        tail = "" if last is None else f", last {last} steps"
        where = f"{trial.name}, evaluation {k}, run {j}"
        ax.set_title(f"{what}\n{where}\nevery {every} steps{tail}", fontsize=9)  # fits the axes
        chosen[what] = f"{trial.name}, evaluation {k}, test run {j}"
    save(fig, out, "trajectory", svg=False)
    return chosen

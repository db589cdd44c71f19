"""`mrbench report` on tiny synthetic run stores whose numbers are known."""

from __future__ import annotations

import copy
import functools
import json
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from mrbench.config import compose
from mrbench.report.aggregate import ReportError, load
from mrbench.report.build import report
from mrbench.report.summary import REPRODUCES
from mrbench.report.verdicts import overtakes, verdicts
from mrbench.store.runs import stored_config

AGENTS = "slow,fast_1,fast_2"


@functools.cache
def _config(curriculum: str, gamma: float, world: str) -> dict:
    """The stored config of make_trial's trials, composed once per condition (Hydra's
    compose takes most of a made trial's time)."""
    overrides = [f"curriculum={curriculum}", f"agent.gamma={gamma}", "train.eval_runs=2"]
    return stored_config(compose([*overrides, f"world={world}", "seed=0"]))


def test_the_seed_alone_differs() -> None:
    """make_trial's shortcut: two seeds' stored configs differ in `seed` alone."""
    one, two = (stored_config(compose(["curriculum=slow_first", f"seed={k}"])) for k in (0, 7))
    assert {k for k in one if one[k] != two[k]} == {"seed"} and two["seed"] == 7


def make_trial(
    root: Path,
    condition: str,
    seed: int,
    wall: list[int],
    robot: list[int],
    test_steps: list[float],
    overtakes: float = 0.0,
    status: str = "complete",
    gamma: float = 0.95,
    experiment: str = "exp",
    world: str = "paper",
) -> Path:
    """A trial folder as the pipeline writes it, with the given per-window and per-eval numbers."""
    config = copy.deepcopy(_config(condition.split("=", 1)[1], gamma, world))
    config["seed"] = seed  # the only key a seed changes (test_the_seed_alone_differs)
    folder = root / experiment / condition / f"seed={seed}"
    folder.mkdir(parents=True)
    (folder / "config.yaml").write_text(yaml.safe_dump(config))
    meta = {"status": status, "steps_done": 500 * len(wall), "steps_total": 500 * len(wall)}
    (folder / "meta.json").write_text(json.dumps(meta))
    steps = [500 * (i + 1) for i in range(len(wall))]
    pd.DataFrame(
        {
            "env_step": steps,
            "multi_step": steps,
            "stage": "all",
            "present": AGENTS,
            "steps": 500,  # the window's length
            "wall": wall,
            "robot": robot,
        }
    ).to_csv(folder / "train.csv", index=False)
    rows = [
        {
            "eval": k,
            "env_step": 500 * (k + 1),
            "multi_step": 500 * (k + 1),
            "stage": "all",
            "present": AGENTS,
            "run": j,
            "steps": s,
            "end": "wall",
            "overtakes": overtakes,
        }
        for k, s in enumerate(test_steps)
        for j in range(2)
    ]
    pd.DataFrame(rows).to_csv(folder / "eval.csv", index=False)
    return folder


@pytest.fixture
def store(tmp_path: Path) -> Path:
    runs = tmp_path / "runs"
    make_trial(runs, "curriculum=none", 0, [10, 4, 2, 2], [1, 6, 8, 2], [50, 100, 150, 200])
    make_trial(runs, "curriculum=none", 1, [8, 2, 2, 0], [3, 4, 6, 0], [70, 120, 170, 220])
    make_trial(
        runs,
        "curriculum=slow_first",
        0,
        [5, 1, 1, 0],
        [2, 2, 1, 0],
        [300, 400, 450, 500],
        overtakes=1,
    )
    make_trial(
        runs,
        "curriculum=slow_first",
        1,
        [5, 1, 1, 0],
        [2, 2, 1, 0],
        [320, 420, 470, 480],
        overtakes=2,
    )
    return runs


def test_the_evaluation_noise_share_is_a_share(tmp_path: Path) -> None:
    # must catch: the ratio left unbounded (417 % of a variance), or the between-seed
    # variance taken from the last evaluations instead of the final scores
    from mrbench.report.measures import evaluation_noise_share

    for seed, last in ((0, [100, 150, 200]), (1, [200, 250, 300])):
        make_trial(tmp_path, "curriculum=none", seed, [1, 1, 1, 1], [1, 1, 1, 1], [0, *last])
    # a trial's last 3: variance of their mean 2,500 / 3; between the finals 150 and 250: 5,000
    cond = load([tmp_path])["exp"].conditions["curriculum=none"]
    assert evaluation_noise_share(cond) == pytest.approx(2500 / 3 / 5000)
    for seed, last in ((2, [100, 150, 200]), (3, [110, 160, 210])):
        make_trial(tmp_path / "close", "curriculum=none", seed, [1] * 4, [1] * 4, [0, *last])
    assert (
        evaluation_noise_share(load([tmp_path / "close"])["exp"].conditions["curriculum=none"])
        == 1.0
    )


def test_the_curriculum_is_set_against_none_on_final_scores(tmp_path: Path) -> None:
    # must catch: the two conditions swapped (P and the difference change sign) or one
    # condition's noise share reported for the other
    from mrbench.report import measures

    for seed, last in ((0, [100, 150, 200]), (1, [200, 250, 300])):
        make_trial(tmp_path, "curriculum=none", seed, [1] * 4, [1] * 4, [0, *last])
    for seed, last in ((0, [100, 150, 200]), (1, [110, 160, 210])):
        make_trial(tmp_path, "curriculum=slow_first", seed, [1] * 4, [1] * 4, [0, *last])
    exp = load([tmp_path])["exp"]
    a = measures.against(exp.with_curriculum(), exp.without_curriculum())
    # finals with 150, 160 against without 150, 250: of the 4 pairs one is higher, one tied
    assert a.comparison.probability == pytest.approx(1.5 / 4)
    assert a.power is not None and a.power.difference == pytest.approx(155 - 200)
    # without: 2,500 / 3 against 5,000 between its finals; with: the noise explains it all
    assert (a.noise_with, a.noise_without) == (1.0, pytest.approx(2500 / 3 / 5000))
    assert str(measures.final_iqm(exp.without_curriculum())).startswith("200.0 ")


def test_figure_tables_are_the_means_over_seeds(store: Path, tmp_path: Path) -> None:
    report(load([store])["exp"], tmp_path / "out")
    fig6 = pd.read_csv(tmp_path / "out" / "fig6_collisions.csv", index_col=0)
    assert fig6["wall_mean"].tolist() == [9.0, 3.0, 2.0, 1.0]
    # robot contacts: each charged to both robots in these trials, so robot / 2
    assert fig6["robot_mean"].tolist() == [1.0, 2.5, 3.5, 0.5]
    assert (fig6["wall_low"] <= fig6["wall_mean"]).all() and (
        fig6["wall_mean"] <= fig6["wall_high"]
    ).all()
    fig9 = pd.read_csv(tmp_path / "out" / "fig9_curriculum.csv")
    without = fig9[fig9["condition"] == "without curriculum"]["steps_mean"].tolist()
    assert without == [60.0, 110.0, 160.0, 210.0]
    for name in (
        "fig6_collisions.png",
        "fig6_collisions.svg",
        "fig9_curriculum.svg",
        "overtakes.png",
        "trajectory.png",
        "summary.md",
    ):
        assert (tmp_path / "out" / name).stat().st_size > 0


def test_verdicts_follow_the_data(store: Path, tmp_path: Path) -> None:
    from mrbench.report import figures, measures
    from mrbench.report.stats import detectable_difference

    exp = load([store])["exp"]
    a, b, c = verdicts(exp, figures.overtake_table(exp))
    # thirds of 4 windows: 2, 1, 1. Walls (7, 2, 2) and (5, 2, 0): first − middle 5 and 3;
    # contacts robot / 2, (1.75, 4, 1) and (1.75, 3, 0): middle − last 3 and 3
    assert a.word == "reproduced"
    assert (a.values["walls_fall"], a.values["walls_fall_low"]) == (4.0, 3.0)
    assert (a.values["robots_fall"], a.values["robots_fall_low"]) == (3.0, 3.0)
    assert b.word == "reproduced" and b.values["with curriculum_low"] == 1.0
    # n = 2 against 2 cannot reach p < 0.05 with Mann–Whitney: inconclusive, P = 1.00
    assert c.word == "inconclusive" and c.values["probability"] == 1.0 and c.values["p"] > 0.05
    with_c, without = exp.with_curriculum(), exp.without_curriculum()
    # final scores (last 3 evaluations): with 450, 456.7; without 150, 170; 2.80 × √(4.71²/2
    # + 14.14²/2) = 29.5 steps detectable with 80 % power
    finals = [measures.final_scores(cond) for cond in (with_c, without)]
    assert np.allclose(finals, [[450, 1370 / 3], [150, 170]])
    assert round(detectable_difference(*finals, 0.05, 0.8), 1) == 29.5
    # without: last evaluations 100, 150, 200 and 120, 170, 220: variance of their mean
    # 2,500 / 3 each, against 200 between the finals 150 and 170; with: (2,500 / 3 +
    # 1,033.3 / 3) / 2 = 588.9 against 22.2. The noise alone predicts more than the seeds
    # show: it explains all of it
    assert measures.evaluation_noise_share(without) == measures.evaluation_noise_share(with_c) == 1

    # the document prints each verdict as the object gives it, with the paper and criterion
    report(exp, tmp_path / "a")
    summary = (tmp_path / "a" / "summary.md").read_text()
    for v in (a, b, c):
        assert f"- {v.claim}: **{v.word}**: {v.numbers}\n  - the paper: {v.paper}\n" in summary
    assert summary.count("  - criterion: ") == 3
    assert "differ by +293.3 steps (with − without)" in summary  # the finals above
    assert "finds a difference of 29.5 steps" in summary

    flipped = tmp_path / "flipped"
    make_trial(flipped, "curriculum=none", 0, [1, 2, 8, 9], [10, 4, 2, 2], [50, 100, 150, 200])
    make_trial(flipped, "curriculum=none", 1, [1, 2, 8, 9], [10, 4, 2, 2], [50, 100, 150, 200])
    exp = load([flipped])["exp"]
    a, b, _ = verdicts(exp, figures.overtake_table(exp))
    # walls (1.5, 8, 9) rise; contacts (3.5, 1, 1) stay flat after the middle third
    assert a.word == "not reproduced (walls and robots do not fall)"
    assert a.values["walls_fall"] < 0 and a.values["robots_fall"] == 0
    assert b.word == "not reproduced"


def test_partial_and_mismatched_trials_are_named_not_pooled(store: Path, tmp_path: Path) -> None:
    make_trial(store, "curriculum=none", 2, [1], [1], [10], status="running")
    make_trial(store, "curriculum=none", 3, [1, 1, 1, 1], [1, 1, 1, 1], [10, 10, 10, 10], gamma=0.9)
    exp = load([store])["exp"]
    assert exp.conditions["curriculum=none"].seeds == [0, 1]
    excluded = dict(exp.excluded)
    assert "running at step 500 of 500" in excluded["exp/curriculum=none/seed=2"]
    assert "agent.gamma" in excluded["exp/curriculum=none/seed=3"]
    report(exp, tmp_path / "out")
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert "excluded `exp/curriculum=none/seed=3`" in summary and "not pooled" in summary


def test_the_summary_gives_the_precision_each_trial_ran_in_and_why(
    store: Path, tmp_path: Path
) -> None:
    """`agent.precision=auto` (the default) decides per machine: the summary shows what it
    took (meta.json), not the word auto, and the reason once."""
    why = "auto: the CPU has neither AVX-512 BF16 nor AMX (bf16 would be emulated)"
    for meta_path in store.glob("exp/*/seed=*/meta.json"):
        meta = json.loads(meta_path.read_text())
        meta |= {"precision": "fp32", "precision_reason": why}
        meta_path.write_text(json.dumps(meta))
    report(load([store])["exp"], tmp_path / "out")
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert summary.count("| fp32 (asked: auto) |") == 4
    assert summary.count(f"- precision fp32: {why}") == 1
    assert summary.count(REPRODUCES) == 1  # what reproduces where, beside the CPUs


def test_an_empty_folder_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(ReportError, match="no trial folders"):
        load([tmp_path])
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "mrbench.cli",
            "report",
            str(tmp_path),
            "--out",
            str(tmp_path / "r"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()


def test_the_report_is_rebuilt_identically(store: Path, tmp_path: Path) -> None:
    exp = load([store])["exp"]
    first = {p.name: p.read_bytes() for p in report(exp, tmp_path / "one")}
    second = {p.name: p.read_bytes() for p in report(load([store])["exp"], tmp_path / "two")}
    assert first == second


def test_the_table_of_measures_holds_each_trials_numbers_and_is_computed_once(
    tmp_path: Path,
) -> None:
    # must catch: a curriculum's first-stage evaluation mixed into the three-robot curve or
    # the learning area, a final score over other evaluations than the last final_evals,
    # contacts of an old trial not halved, a table computed again per question
    from mrbench.report import measures

    folder = make_trial(tmp_path, "curriculum=none", 0, [4, 2], [6, 2], [50, 100, 150, 200, 250])
    evals = pd.read_csv(folder / "eval.csv")
    evals.loc[evals["eval"] == 0, "present"] = AGENTS.split(",")[0]  # one robot alone
    evals.to_csv(folder / "eval.csv", index=False)
    cond = load([tmp_path])["exp"].conditions["curriculum=none"]
    trial = cond.trials[0]
    table = measures.of(cond)
    assert measures.of(cond) is table and tuple(table.columns) == measures.COLUMNS
    curve = measures.curve(cond, trial, measures.TEST_STEPS)
    assert curve.index.tolist() == [1, 2, 3, 4] and curve["value"].tolist() == [100, 150, 200, 250]
    assert curve["env_step"].tolist() == [1000, 1500, 2000, 2500]
    assert measures.curve(cond, trial, measures.ALONE_STEPS)["value"].tolist() == [50]
    assert measures.own(cond, trial, measures.FINAL) == 200  # the last 3 evaluations
    assert measures.own(cond, trial, measures.AREA) == 175  # the four with all robots
    assert measures.windows(cond, trial, measures.CONTACTS).tolist() == [3, 1]  # robot / 2
    assert measures.windows(cond, trial, measures.WALL).index.tolist() == [500, 1000]


def test_the_stage_tables_pool_each_seeds_stage_mean(store: Path) -> None:
    from mrbench.report import stages

    exp = load([store])["exp"]
    runs = stages.test_run_table(exp).set_index("condition")
    # seed 0: mean(50, 100, 150, 200) = 125, seed 1: 145 → 135 over the two seeds
    assert runs.loc["curriculum=none", "steps"].startswith("135.0 [")
    assert runs.loc["curriculum=none", "n"] == 2
    train = stages.training(exp)
    assert set(train["stage"]) == {"all"} and len(train) == 6  # 2 conditions × 3 robots
    axis = stages.by_axis(exp, [0, 1000, 2000]).set_index(["condition", "axis"])
    # evaluations at 500 and 1,000 fall in (0, 1,000]: seed 0 mean 75, seed 1 95 → 85
    assert axis.loc[("curriculum=none", "env_step"), "(0, 1,000]"].startswith("85.0 [")


def test_the_stage_table_credits_each_end_to_the_robots_that_made_it(tmp_path: Path) -> None:
    """One seed's 8 test runs: the slow robot ends 2 at a wall, it and fast_1 one head-on;
    the shares are of all 8, a head-on end counts for both, and `mrbench compare` reads the
    same numbers (stage_values)."""
    from mrbench.report import stages

    folder = make_trial(tmp_path / "runs", "curriculum=none", 0, [0] * 4, [0] * 4, [100] * 4)
    evals = pd.read_csv(folder / "eval.csv")
    evals["ended_by"] = ["slow", "", "fast_1+slow", "", "slow", "", "", ""]
    evals["end"] = ["wall", "max", "robot", "max", "wall", "max", "max", "max"]
    evals.to_csv(folder / "eval.csv", index=False)
    exp = load([tmp_path / "runs"])["exp"]
    row = stages.test_run_table(exp).iloc[0]
    assert (row["slow (wall) %"], row["slow (robot) %"]) == ("25.0", "12.5")
    assert (row["fast_1 (wall) %"], row["fast_1 (robot) %"], row["fast_2 (robot) %"]) == (
        "0.0",
        "12.5",
        "0.0",
    )
    assert row["lasted %"] == "62.5" and row["n"] == 1
    values = stages.stage_values(exp.trials[0])
    assert values["stage all: fast_1 ended by robot %"] == 12.5


def test_collisions_count_against_each_robots_own_learning_steps(tmp_path: Path) -> None:
    from mrbench.report import stages

    folder = make_trial(tmp_path / "runs", "curriculum=slow_first", 0, [0] * 4, [0] * 4, [100] * 4)
    train = pd.read_csv(folder / "train.csv")
    train["stage"] = ["slow_alone", "slow_alone", "slow_frozen", "all_learning"]
    train["present"] = ["slow", "slow", AGENTS, AGENTS]
    train["wall_slow"] = [6, 4, 100, 2]  # window 3: frozen, so not one of its learning windows
    train["robot_slow"] = [0, 0, 100, 3]
    train["wall_fast_1"] = [np.nan, np.nan, 8, 2]  # absent while the slow robot learns alone
    train["robot_fast_1"] = [np.nan, np.nan, 1, 3]
    train.to_csv(folder / "train.csv", index=False)
    exp = load([tmp_path / "runs"])["exp"]
    table = stages.own_learning(exp, [1000]).set_index(["robot", "its learning steps"])
    assert table.loc[("slow", "first 1,000"), "wall / window"] == "5.0"  # (6 + 4) / 2
    assert table.loc[("slow", "all"), "wall / window"] == "4.0"  # (6 + 4 + 2) / 3
    assert table.loc[("slow", "all"), "robot / window"] == "1.0"  # (0 + 0 + 3) / 3
    assert table.loc[("fast_1", "first 1,000"), "wall / window"] == "5.0"  # its two: 8, 2
    assert table.loc[("fast_1", "all"), "robot / window"] == "2.0"


@pytest.mark.parametrize("hand_over", ["last", "best"])
def test_the_hand_over_table_gives_the_frozen_network_and_the_final_scores(
    store: Path, hand_over: str
) -> None:
    from mrbench.report import stages
    from mrbench.report.measures import finals_by_seed

    folder = store / "exp" / "curriculum=slow_first" / "seed=0"
    evals = pd.read_csv(folder / "eval.csv")
    solo = evals["eval"] < 2  # evaluations 0 and 1: the slow robot alone, 300 then 400 steps
    evals.loc[solo, ["stage", "present"]] = ["slow_alone", "slow"]
    evals.loc[~solo, "stage"] = "all_learning"
    evals.loc[evals["eval"] == 0, "steps"] = 400  # its best network came first
    evals.loc[evals["eval"] == 1, "steps"] = 300
    evals.to_csv(folder / "eval.csv", index=False)
    for other in store.glob("exp/curriculum=slow_first/seed=*/config.yaml"):
        seed_config = yaml.safe_load(other.read_text())
        seed_config["curriculum"]["hand_over"] = hand_over
        other.write_text(yaml.safe_dump(seed_config))
    exp = load([store])["exp"]
    (row,) = stages.hand_over(exp, "slow", finals_by_seed(exp)).to_dict(
        "records"
    )  # seed 1 has no solo stage
    assert row["seed"] == 0
    assert row["handed over"] == ("300.0" if hand_over == "last" else "400.0")
    assert row["best before the freeze"] == "400.0"
    assert row["final"] == "475.0"  # mean(450, 500): its three-robot evaluations
    assert row["final without curriculum"] == "150.0"  # none, seed 0: mean(100, 150, 200)


def test_the_variants_are_reported_beside_the_papers_conditions(tmp_path: Path) -> None:
    runs = tmp_path / "runs"
    for condition in ("none", "slow_first", "slow_first_best", "slow_first_eps"):
        for seed in (0, 1):
            steps = [50, 100, 150, 200]
            make_trial(
                runs,
                f"curriculum={condition}",
                seed,
                [4] * 4,
                [2] * 4,
                steps,
                experiment="curriculum",
            )
    exp = load([runs])["curriculum"]
    report(exp, tmp_path / "out")
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert "(curriculum, best network frozen): 2 complete" in summary
    assert "(curriculum, ε restarted): 2 complete" in summary
    missing = [line for line in summary.splitlines() if "missing seeds" in line]
    # the paper's two conditions lack seeds 2–9; the 5-seed variants are not the paper's
    assert [line.split("`")[1] for line in missing] == ["curriculum=none", "curriculum=slow_first"]


def test_the_variants_final_scores_are_paired_with_the_same_seeds(tmp_path: Path) -> None:
    from mrbench.report import summary as summary_module
    from mrbench.report import variants
    from mrbench.report.measures import finals_by_seed

    runs = tmp_path / "runs"
    # a final score is the mean of the last 3 three-robot evaluations
    tests = {
        ("none", 0): [50, 100, 150, 200],  # 150
        ("none", 1): [50, 100, 150, 200],  # 150
        ("slow_first", 0): [0, 120, 120, 120],  # 120
        ("slow_first", 1): [0, 120, 120, 120],  # 120
        ("slow_first_eps", 0): [0, 200, 200, 200],  # 200
        ("slow_first_eps", 2): [0, 60, 60, 60],  # 60: a seed the others lack
    }
    for (condition, seed), steps in tests.items():
        make_trial(
            runs, f"curriculum={condition}", seed, [4] * 4, [2] * 4, steps, experiment="curriculum"
        )
    exp = load([runs])["curriculum"]
    table = variants.side_by_side(exp, finals_by_seed(exp))
    assert table.to_dict("records")[0] == {
        "variant": "slow_first_eps",
        "seed": 0,
        "final": 200.0,
        "none": 150.0,
        "slow_first": 120.0,
    }
    assert table["seed"].tolist() == [0, 2] and np.isnan(table["none"].iloc[1])
    # scores of only some trials (the retested ones): the variant's other seeds drop out
    some = variants.side_by_side(exp, {"curriculum=slow_first_eps": {2: 1.0}})
    assert some[["seed", "final"]].to_dict("records") == [{"seed": 2, "final": 1.0}]
    assert some[["none", "slow_first"]].isna().all(axis=None)
    pairs = variants.pairs(table)
    # only seed 0 is shared: +50 against none, +80 against slow_first, higher on it; one
    # seed: no interval, and one seed can give no p below 1
    assert [(v, c, n) for v, c, n, _ in pairs] == [
        ("slow_first_eps", "none", 1),
        ("slow_first_eps", "slow_first", 1),
    ]
    assert [(p.difference.value, p.wins, p.p_value) for *_, p in pairs] == [
        (50.0, 1, 1.0),
        (80.0, 1, 1.0),
    ]
    lines = summary_module._variant_lines(table)
    tail = (
        "higher on 1 of 1 seeds; Wilcoxon signed-rank p = 1.000 "
        "(the smallest 1 seeds can give: 1.000)"
    )
    assert lines == [
        f"- `slow_first_eps` − `none`, same seeds: 50.0 (n = 1, no interval) steps; {tail}",
        f"- `slow_first_eps` − `slow_first`, same seeds: 80.0 (n = 1, no interval) steps; {tail}",
    ]
    report(exp, tmp_path / "out")
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert "| slow_first_eps | 2 | 60.0 | – | – |" in summary


def test_the_trials_are_grouped_by_the_way_round_their_robots_drove_late(store: Path) -> None:
    from mrbench.report import stages
    from mrbench.report.measures import finals_by_seed

    ways = {("none", 0): "+++", ("none", 1): "−−−", ("slow_first", 0): "+++"}
    ways[("slow_first", 1)] = "+−+"
    for (condition, seed), way in ways.items():
        path = store / "exp" / f"curriculum={condition}" / f"seed={seed}" / "train.csv"
        train = pd.read_csv(path)
        for robot, sign in zip(("slow", "fast_1", "fast_2"), way, strict=True):
            # early windows the other way: only the late ones (the last 1/3, here 1 of 4) count
            late = 0.02 if sign == "+" else -0.02
            train[f"progress_{robot}"] = [-late, -late, -late, late]
        train.to_csv(path, index=False)
    exp = load([store])["exp"]
    rows = stages.direction(exp, finals_by_seed(exp)).to_dict("records")
    # finals: none 150 (seed 0), 170 (seed 1); slow_first 450, 456.7
    assert [(r["condition"], r["way round"], r["seeds"], r["final"]) for r in rows] == [
        ("curriculum=none", "+++", "0", "150.0"),
        ("curriculum=none", "−−−", "1", "170.0"),
        ("curriculum=slow_first", "+++", "0", "450.0"),
        ("curriculum=slow_first", "+−+", "1", "456.7"),
    ]


def test_runs_without_progress_columns_have_no_direction_table(store: Path) -> None:
    from mrbench.report import stages
    from mrbench.report.measures import finals_by_seed

    exp = load([store])["exp"]
    assert stages.direction(exp, finals_by_seed(exp)).empty


def test_the_way_round_of_the_test_runs_is_read_from_the_trajectories(store: Path) -> None:
    from omegaconf import OmegaConf

    from mrbench.report import stages
    from mrbench.sim.arena import Arena

    exp = load([store])["exp"]
    trial = exp.trials[0]
    assert stages.test_run_way(trial) == "–"  # nothing traced
    arena = Arena.from_config(OmegaConf.create(trial.config["arena"]))
    # slow and fast_2 drive along s from just before the ring's origin (so their s wraps
    # round it), fast_1 against it; 2 runs of 30 steps
    ways = {"slow": 0.01, "fast_1": -0.02, "fast_2": 0.02}
    poses = np.zeros((2, 31, 3, 3))
    for k, step in enumerate(ways.values()):
        for i in range(31):
            poses[:, i, k] = arena.centre_pose((arena.length - 0.1 + step * i) % arena.length)
    (trial.path / "trajectories").mkdir()
    np.savez(
        trial.path / "trajectories" / "eval-0003.npz",
        agents=np.array(list(ways)),
        steps=np.array([30, 30]),
        poses=poses,
    )
    assert stages.test_run_way(trial) == "+−+"


def test_verdict_a_needs_both_halves_per_seed_and_counts_contacts_once(tmp_path: Path) -> None:
    from mrbench.report.verdicts import walls_then_robots

    def verdict(walls: list[list[int]], robots: list[list[int]], name: str) -> str:
        for seed, (w, r) in enumerate(zip(walls, robots, strict=True)):
            make_trial(tmp_path / name, "curriculum=none", seed, w, r, [1, 1, 1])
        return walls_then_robots(load([tmp_path / name])["exp"].conditions["curriculum=none"]).word

    falls, flat, rises = [9, 3, 3], [4, 4, 4], [2, 6, 9]
    assert verdict([falls, falls], [[8, 8, 2], [8, 6, 0]], "both") == "reproduced"
    assert verdict([flat, flat], [[8, 8, 2], [8, 6, 0]], "walls") == (
        "not reproduced (walls do not fall)"
    )
    # robot collisions halve between the first and the middle third, not after it
    assert verdict([falls, falls], [[16, 8, 8], [12, 6, 6]], "early") == (
        "not reproduced (robots do not fall)"
    )
    # one seed falls, the other rises: the paired interval spans 0
    assert verdict([falls, rises], [[8, 8, 2], [2, 2, 8]], "mixed") == (
        "not reproduced (walls and robots do not fall)"
    )
    assert verdict([falls], [[8, 8, 2]], "one") == "inconclusive"
    # the numbers the word read: walls 9 − 3 on both seeds; contacts (robot / 2) 4 − 1, 3 − 0
    both = walls_then_robots(load([tmp_path / "both"])["exp"].conditions["curriculum=none"])
    assert (both.values["walls_fall"], both.values["robots_fall"]) == (6.0, 3.0)
    assert both.values["n"] == 2 and both.claim.startswith("(a) ")


def test_a_trial_that_counted_its_contacts_is_read_as_counted(tmp_path: Path) -> None:
    from mrbench.report.collisions import contacts

    folder = make_trial(tmp_path, "curriculum=none", 0, [1, 1], [4, 3], [1, 1])
    train = pd.read_csv(folder / "train.csv")
    train["contacts"] = [3, 3]  # e.g. charged to the maker only: 4 charged, 3 contacts
    train.to_csv(folder / "train.csv", index=False)
    trial = load([tmp_path])["exp"].trials[0]
    values, counted = contacts(trial)
    assert counted and values.tolist() == [3.0, 3.0]


def test_the_screen_sets_each_reading_beside_the_first_world_on_its_seeds(tmp_path: Path) -> None:
    runs = tmp_path / "runs"
    for seed, steps in ((0, [100, 100, 100, 100]), (1, [200, 200, 200, 200])):
        first = make_trial(
            runs,
            "curriculum=none",
            seed,
            [4, 2, 2, 2],
            [8, 8, 4, 4],
            steps,
            experiment="curriculum",
        )
        train = pd.read_csv(first / "train.csv")
        train["progress_slow"] = 0.01  # every window along s
        train.to_csv(first / "train.csv", index=False)
        folder = make_trial(
            runs,
            "curriculum=none",
            seed,
            [4, 2, 2, 2],
            [2, 2, 2, 2],
            [s + 50 for s in steps],
            experiment="screen",
        )
        train = pd.read_csv(folder / "train.csv")
        train["contacts"] = [1, 1, 1, 1]
        train["progress_slow"] = [0.01, -0.01, 0.01, 0.01]  # one window of four against s
        train.to_csv(folder / "train.csv", index=False)
    screen = runs / "screen"
    (screen / "curriculum=none").rename(screen / "curriculum=none,world=clockwise")
    experiments = load([runs])
    report(experiments["screen"], tmp_path / "out", experiments["curriculum"])
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert "## The screen: each reading of the paper's world against the first world" in summary
    rows = [
        line
        for line in summary.splitlines()
        if line.startswith("| first world") or line.startswith("| world=clockwise")
    ]
    # first world: robot / 2 = (4, 2, 2) by third; the reading counted 1 contact a window
    assert rows[0].startswith(
        "| first world (seeds of world=clockwise) | 2 | 0.0 [0.0, 0.0] | 4.0 / 2.0 / 2.0 |"
    )
    assert rows[1].startswith("| world=clockwise | 2 | 25.0 [25.0, 25.0] | 1.0 / 1.0 / 1.0 |")
    assert (
        "`world=clockwise` − first world, seeds 0, 1: final score 50.0 [50.0, 50.0] "
        "(n = 2) steps, higher on 2 of 2" in summary
    )
    assert "counterclockwise windows +25.0 percentage points" in summary


def test_a_trial_given_twice_counts_once(store: Path, tmp_path: Path) -> None:
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(store, copy)
    exp = load([store, copy, store / "exp"])["exp"]
    assert exp.conditions["curriculum=none"].seeds == [0, 1]
    assert sum("counted once" in why for _, why in exp.excluded) == 4  # the copy's 4 trials


def test_conditions_are_labelled_and_coloured_by_what_differs(store: Path, tmp_path: Path) -> None:
    from mrbench.report import figures

    variant = store / "exp" / "arena=oval,curriculum=none,robots=equal"
    (store / "exp" / "curriculum=slow_first").rename(variant)  # any trials, another name
    exp = load([store])["exp"]
    labels = {c.name: figures.label(c) for c in exp.conditions.values()}
    assert labels["curriculum=none"] == "without curriculum"  # the paper's name stays
    assert labels[variant.name] == "with curriculum, arena=oval, robots=equal"
    colours = figures.colours(exp)
    assert colours["curriculum=none"] == "tab:blue"
    assert colours[variant.name] not in (None, "tab:blue", "tab:red")
    report(exp, tmp_path / "out")
    fig9 = pd.read_csv(tmp_path / "out" / "fig9_curriculum.csv")
    assert set(fig9["condition"]) == set(labels.values())


def test_a_short_window_counts_at_its_rate_per_whole_window(tmp_path: Path) -> None:
    # must catch: a stage's short last window (its length not a multiple of train.window)
    # averaged as if whole, so it reads as fewer collisions (verdict (a), Fig. 6)
    from mrbench.report import figures, measures

    folder = make_trial(tmp_path, "curriculum=none", 0, [10, 4, 2, 1], [2, 0, 0, 1], [50] * 4)
    train = pd.read_csv(folder / "train.csv")
    train["steps"] = [500, 500, 500, 100]  # train.window=500: the last is a fifth of one
    train.to_csv(folder / "train.csv", index=False)
    cond = load([tmp_path])["exp"].conditions["curriculum=none"]
    assert measures.by_third(cond, cond.trials[0], measures.WALL).tolist() == [7.0, 2.0, 5.0]
    assert figures.fig6_table(cond)["wall_mean"].tolist() == [10.0, 4.0, 2.0, 5.0]
    assert figures.fig6_table(cond)["robot_mean"].tolist() == [1.0, 0.0, 0.0, 2.5]  # robot / 2


def test_a_users_own_curriculum_is_coloured_labelled_sized_and_tested(
    store: Path, tmp_path: Path
) -> None:
    # must catch: a curriculum without a colour drawn in matplotlib's first colour (the
    # same blue as no curriculum), its first stage called "slow robot alone", the stage
    # spans taken unscaled (first 10,000 in a toy trial), (c) read only from the paper's
    # two names, and a title that runs off the figure
    import warnings

    from mrbench.report import figures, stages

    paper = load([store])["exp"].conditions["curriculum=slow_first"]
    assert figures.alone(paper) == "slow robot"
    name = "curriculum=fast_first,arena.corridor_width=1.2,robots.diameter=0.18,train.steps=2000"
    mine = store / "exp" / name
    (store / "exp" / "curriculum=slow_first").rename(mine)
    for path in mine.glob("seed=*/config.yaml"):
        config = yaml.safe_load(path.read_text())
        config["curriculum"].update(name="fast_first", scale=0.01)
        config["curriculum"]["stages"][0].update(present=["fast_1", "fast_2"], learning=None)
        path.write_text(yaml.safe_dump(config))
    exp = load([store])["exp"]
    cond = exp.conditions[name]
    colours = figures.colours(exp)
    assert colours["curriculum=none"] == "tab:blue"
    assert colours[name] in figures.OTHER_COLOURS  # not None: matplotlib's blue
    assert figures.label(cond).startswith("fast_first, arena.corridor_width=1.2")
    assert figures.alone(cond) == "fast_1, fast_2"
    assert stages.stage_lengths(exp) == [60, 100]  # 6,000 and 10,000 times 0.01
    (c,) = [v for v in verdicts(exp, figures.overtake_table(exp)) if v.claim[:3] == "(c)"]
    assert c.claim == f"(c) the curriculum speeds learning up (`{name}`)"
    assert c.values["probability"] == 1.0  # 300+ against 50–220
    assert (c.values["n_with"], c.values["n_without"]) == (2, 2)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        report(exp, tmp_path / "out")
    assert not [w for w in caught if "constrained_layout" in str(w.message)]


@pytest.mark.parametrize(
    ("with_scores", "without_scores", "verdict"),
    [
        ([300, 310, 320, 330], [100, 110, 120, 130], "reproduced"),
        ([100, 110, 120, 130], [300, 310, 320, 330], "not reproduced"),
        ([100, 310, 120, 330], [300, 110, 320, 130], "inconclusive"),
    ],
)
def test_verdict_c_follows_the_seeds_learning_areas(
    tmp_path: Path, with_scores: list[int], without_scores: list[int], verdict: str
) -> None:
    """4 seeds against 4: Mann–Whitney's smallest two-sided p is 2/70 = 0.029 < 0.05."""
    from mrbench.report.verdicts import curriculum

    for seed in range(4):
        make_trial(tmp_path, "curriculum=slow_first", seed, [1], [1], [with_scores[seed]])
        make_trial(tmp_path, "curriculum=none", seed, [1], [1], [without_scores[seed]])
    exp = load([tmp_path])["exp"]
    got = curriculum(exp.conditions["curriculum=slow_first"], exp.conditions["curriculum=none"])
    assert got.word == verdict, got.numbers
    if verdict != "inconclusive":  # 4 against 4, all apart: P is 1 or 0, p = 2/70
        assert got.values["p"] == pytest.approx(2 / 70)
        assert got.values["probability"] == (1.0 if verdict == "reproduced" else 0.0)


@pytest.mark.parametrize(
    ("means", "lows", "verdict"),
    [
        ([0.0, 0.0, 0.9], [0.0, 0.0, 0.4], "reproduced"),  # the late third's band is above 0
        ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], "not reproduced"),  # no overtake at all
        ([0.0, 0.9, 0.3], [0.0, 0.4, -0.1], "inconclusive"),  # late: some, but the band reaches 0
    ],
)
def test_verdict_b_by_hand(means: list[float], lows: list[float], verdict: str) -> None:
    """Verdict (b) on the last third of each condition's evaluations (here the last one of
    3): reproduced only when some condition's lower band is above 0, not reproduced only
    when every mean is 0. Fails if "not reproduced" is read from the bands, or (b) from the
    early evaluations."""
    table = pd.DataFrame(
        {
            "condition": ["none"] * 3 + ["slow_first"] * 3,
            "overtakes_mean": [*means, 0.0, 0.0, 0.0],
            "overtakes_low": [*lows, 0.0, 0.0, 0.0],
        }
    )
    assert overtakes(table).word == verdict


def test_the_paper_world_is_reported_beside_the_first_world(tmp_path: Path) -> None:
    # must catch: the side-by-side in the first world's report too, both columns computed
    # from the experiment being reported, the rules read from the wrong key
    runs = tmp_path / "runs"
    for experiment, world, offset in (("curriculum", "first", 0), ("paper_world", "paper", 200)):
        for condition in ("curriculum=none", "curriculum=slow_first"):
            for seed, steps in ((0, 100), (1, 200)):
                make_trial(
                    runs,
                    condition,
                    seed,
                    [4, 2, 2, 2],
                    [8, 8, 4, 4],
                    [steps + offset] * 4,
                    experiment=experiment,
                    world=world,
                )
    experiments = load([runs])
    report(experiments["paper_world"], tmp_path / "pw", experiments["curriculum"], experiments)
    report(experiments["curriculum"], tmp_path / "cu", experiments["curriculum"], experiments)
    summary = (tmp_path / "pw" / "summary.md").read_text()
    assert "## The paper's comparison in each world (worlds.png)" in summary
    assert (
        "| rules | restart turns: road; a contact is charged to: both; Chainer pooling: false | "
        "restart turns: clockwise; a contact is charged to: maker; Chainer pooling: false |"
    ) in summary
    assert (  # IQM of the two seeds' final scores (100, 200) and (300, 400)
        "| final score, without curriculum | 150.0 [100.0, 200.0] (n = 2) | "
        "350.0 [300.0, 400.0] (n = 2) |"
    ) in summary
    assert (  # paired by seed: 300 − 100 and 400 − 200
        "- `paper_world` − `curriculum`, without curriculum, seeds 0, 1: final score "
        "200.0 [200.0, 200.0] (n = 2) steps, higher on 2 of 2"
    ) in summary
    assert (  # these trials recorded no progress: not 0 % counterclockwise
        "| three-robot training windows with a robot driving counterclockwise, % | "
        "`paper_world` | – | – | – |"
    ) in summary
    drawn = pd.read_csv(tmp_path / "pw" / "worlds.csv")
    steps = drawn[drawn["what"] == "test-run steps"].groupby("experiment")["mean"].mean()
    assert steps.to_dict() == {"curriculum": 150.0, "paper_world": 350.0}
    assert (tmp_path / "pw" / "worlds.png").is_file()
    assert not (tmp_path / "cu" / "worlds.png").exists()
    assert "each world" not in (tmp_path / "cu" / "summary.md").read_text()


def test_one_seed_per_condition_sizes_no_power_and_prints_no_nan(tmp_path: Path) -> None:
    # must catch: the power line computed from one seed (sd nan, "nan seeds per condition")
    runs = tmp_path / "runs"
    for condition, steps in (("curriculum=none", 100), ("curriculum=slow_first", 200)):
        make_trial(runs, condition, 0, [4, 2, 2, 2], [8, 8, 4, 4], [steps] * 4)
    report(load([runs])["exp"], tmp_path / "out")
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert "- power: needs at least 2 seeds per condition" in summary
    assert "sd nan" not in summary and "nan seeds" not in summary


def _staged(folder: Path, seed: int, paper: bool) -> None:
    """Give a make_trial folder four 5,000-step windows with per-robot columns: the
    curriculum's stages where it has them, and (paper world) who ended each test run."""
    train = pd.read_csv(folder / "train.csv")
    train["steps"] = 5000
    nan = np.nan
    if "slow_first" in folder.parent.name:
        train["stage"] = ["slow_alone", "slow_alone", "slow_frozen", "all_learning"]
        train["present"] = ["slow", "slow", AGENTS, AGENTS]
        train["steps"] = [2500, 2500, 5000, 5000]
        train["wall_slow"] = [
            3,
            1,
            100,
            2,
        ]  # its first 10,000 learning steps: 3, 1, 2 (frozen: 100)
        jam = 3000 if seed else 50  # seed 1's last window: wall + robot on 4,500 of 5,000 steps
        columns = {"wall_fast_1": [nan, nan, 2, 50], "wall_fast_2": [nan, nan, 4, jam]}
        train["progress_fast_1"] = [nan, nan, -1, 1]  # three-robot windows: 1 of 2 against s
    else:
        train["wall_slow"] = [6 + seed, 4 + seed, 50, 50]
        columns = {"wall_fast_1": [8, 50, 50, 50], "wall_fast_2": [4, 50, 50, 50]}
        train["progress_fast_1"] = [1, -1, 1, 1]  # 1 of 4 against s
    for name, values in columns.items():
        train[name] = values
        train[name.replace("wall", "robot")] = [v / 2 for v in values]
    for a in ("slow", "fast_2"):
        train[f"progress_{a}"] = train["progress_fast_1"].abs()
    train.to_csv(folder / "train.csv", index=False)
    if paper:
        evals = pd.read_csv(folder / "eval.csv")
        evals["end"] = "robot"
        evals["ended_by"] = ["fast_1", "fast_2+slow"] * (len(evals) // 2)  # the slow robot: 1 of 2
        evals["partner"] = ["slow", "fast_2+slow"] * (len(evals) // 2)
        evals.to_csv(folder / "eval.csv", index=False)


def _both_worlds_reported(
    tmp_path: Path,
    steps: Callable[[str, int], list[float]],
    edit: Callable[[str, Path], None] | None = None,
) -> str:
    """Staged trials of the paper's two conditions, seeds 0-1, in the first world and the
    paper's (`steps`: condition, seed → test-run steps per evaluation; `edit`: a last change
    to each folder), and the summary of the paper world's report beside the first world."""
    runs = tmp_path / "runs"
    for experiment, world in (("curriculum", "first"), ("paper_world", "paper")):
        for condition in ("curriculum=none", "curriculum=slow_first"):
            for seed in (0, 1):
                folder = make_trial(
                    runs,
                    condition,
                    seed,
                    [0] * 4,
                    [0] * 4,
                    steps(condition, seed),
                    experiment=experiment,
                    world=world,
                )
                _staged(folder, seed, world == "paper")
                if edit is not None:
                    edit(condition, folder)
    experiments = load([runs])
    report(experiments["paper_world"], tmp_path / "pw", experiments["curriculum"], experiments)
    return (tmp_path / "pw" / "summary.md").read_text()


def test_the_reasons_for_c_are_set_side_by_side_paired_by_seed(tmp_path: Path) -> None:
    # must catch: a robot's span taken from the wrong stage (6,000 for the slow robot), its
    # frozen or absent windows counted, the difference taken without − with, the first
    # world's fixed-order ends shown as if they were who made the contact
    summary = _both_worlds_reported(tmp_path, lambda condition, seed: [100 + 100 * seed] * 4)
    rows = {
        tuple(cells[1:3]): cells[3:6]
        for line in summary.splitlines()
        if line.startswith("| ") and len(cells := [c.strip() for c in line.split("|")]) == 7
    }
    first = (
        "§4.2's first reason: the slow robot's wall collisions / window, its first learning steps"
    )
    # without: (6 + 4) / 2 + seed = 5, 6; with: (3 + 1 + 2) / 3 = 2 on both seeds
    without, with_c, diff = rows[(first, "`paper_world`")]
    assert without.startswith("5.5 [") and with_c == "2.0 [2.0, 2.0] (n = 2)"
    assert diff.startswith("-3.5 [") and diff.endswith("higher on 0 of 2")
    fast = (
        "§4.2's second reason: the fast robots' wall collisions / window, their first "
        "learning steps"
    )
    # their first 6,000 learning steps: one window; without (8 + 4) / 2, with (2 + 4) / 2
    assert rows[(fast, "`curriculum`")][:2] == ["6.0 [6.0, 6.0] (n = 2)", "3.0 [3.0, 3.0] (n = 2)"]
    contacts = fast.replace("wall collisions", "robot contacts charged")
    assert rows[(contacts, "`curriculum`")][:2] == [
        "3.0 [3.0, 3.0] (n = 2)",
        "1.5 [1.5, 1.5] (n = 2)",
    ]
    ccw = "three-robot training windows with a robot driving counterclockwise, %"
    assert rows[(ccw, "`paper_world`")][:2] == [
        "25.0 [25.0, 25.0] (n = 2)",
        "50.0 [50.0, 50.0] (n = 2)",
    ]
    ended = "late three-robot test runs the slow robot ended, %"
    assert rows[(ended, "`curriculum`")] == ["–", "–", "–"]  # no `partner`: fixed order
    assert rows[(ended, "`paper_world`")][0] == "50.0 [50.0, 50.0] (n = 2)"
    jammed = "training windows jammed (a robot colliding on ≥ 90 % of their steps)"
    assert rows[(jammed, "`paper_world`")][0] == "0.0 [0.0, 0.0] (n = 2)"
    assert rows[(jammed, "`paper_world`")][1].startswith("0.5 [")  # 0 and 1 window
    area = "(c)'s measure: mean test-run steps over the three-robot evaluations"
    assert rows[(area, "`paper_world`")][2].startswith("+0.0 [")  # same steps, same seeds


def test_c_at_equal_environment_steps_leaves_the_curriculums_solo_stage_out(
    tmp_path: Path,
) -> None:
    # must catch: the window taken from every evaluation (the solo one included), from one
    # condition only, or not applied (the row equal to (c)'s measure)
    scores = {"curriculum=none": [100, 200, 300, 400], "curriculum=slow_first": [500, 10, 20, 30]}

    def solo_first(condition: str, folder: Path) -> None:
        if "slow_first" in condition:  # a solo evaluation, then three-robot ones
            evals = pd.read_csv(folder / "eval.csv")
            evals["env_step"] += 500
            evals.loc[evals["eval"] == 0, "present"] = "slow"
            evals.to_csv(folder / "eval.csv", index=False)

    summary = _both_worlds_reported(tmp_path, lambda condition, seed: scores[condition], solo_first)
    # three-robot evaluations: none at 500-2,000, curriculum at 1,500-2,500: shared 1,500-2,000
    assert "`paper_world`: 1,500 to 2,000" in summary
    row = next(
        line
        for line in summary.splitlines()
        if "at equal environment steps" in line and "`paper_world`" in line
    )
    cells = [c.strip() for c in row.split("|")][3:6]
    # none (300 + 400) / 2, curriculum (10 + 20) / 2; (c)'s own measure is 250 against 20
    assert cells[:2] == ["350.0 [350.0, 350.0] (n = 2)", "15.0 [15.0, 15.0] (n = 2)"]
    assert cells[2].startswith("-335.0 [") and cells[2].endswith("higher on 0 of 2")


def test_the_verdicts_read_the_papers_conditions_beside_a_variant_of_them(tmp_path: Path) -> None:
    # must catch: the no-curriculum condition taken as the last one with that curriculum
    # (`curriculum=none,world=first`) or the first (`arena=oval,curriculum=none` sorts before
    # `curriculum=none`), in the verdicts, the statistics or the variants' table
    runs = tmp_path / "runs"
    folders = {
        "curriculum=none": ("none", 100),
        "curriculum=slow_first": ("slow_first", 300),
        "arena=oval,curriculum=none": ("none", 400),
        "curriculum=none,world=first": ("none", 500),
    }
    for name, (curriculum, score) in folders.items():
        for seed in range(4):
            made = make_trial(
                tmp_path / "made" / name,
                f"curriculum={curriculum}",
                seed,
                [4, 2, 2, 2],
                [8, 8, 4, 4],
                [score + seed] * 4,
            )
            dest = runs / "exp" / name / f"seed={seed}"
            dest.parent.mkdir(parents=True, exist_ok=True)
            made.rename(dest)
    exp = load([runs])["exp"]
    report(exp, tmp_path / "out")
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert (
        "(c) the curriculum speeds learning up: **reproduced**: P(curriculum learns faster) = 1.00"
        in summary
    )
    assert "- P(curriculum > no curriculum) on final scores: 1.00" in summary
    # the variants beside the paper's conditions, seed 0: final 400 / 500 beside none 100
    assert "| arena=oval,curriculum=none | 0 | 400.0 | 100.0 | 300.0 |" in summary
    assert "| none,world=first | 0 | 500.0 | 100.0 | 300.0 |" in summary
    assert exp.paper("none") is exp.conditions["curriculum=none"]


def test_a_report_again_drops_the_figures_it_no_longer_draws_and_keeps_other_files(
    tmp_path: Path,
) -> None:
    # must catch: an earlier report's Fig. 6 left beside a summary that has no condition
    # without curriculum any more, or a file of the user's in the folder deleted
    first, second = tmp_path / "first", tmp_path / "second"
    for seed in (0, 1):
        for root in (first, second):
            make_trial(root, "curriculum=slow_first", seed, [4, 2, 2, 2], [8, 8, 4, 4], [300] * 4)
        make_trial(first, "curriculum=none", seed, [4, 2, 2, 2], [8, 8, 4, 4], [100] * 4)
    out = tmp_path / "out"
    report(load([first])["exp"], out)
    assert (out / "fig6_collisions.png").is_file()
    (out / "my_notes.txt").write_text("mine")
    report(load([second])["exp"], out)
    assert not list(out.glob("fig6_collisions.*"))
    assert (out / "my_notes.txt").read_text() == "mine"
    assert (out / "fig9_curriculum.png").is_file() and (out / "summary.md").is_file()


def test_a_stopped_reports_temporary_folder_goes_with_the_next_report(tmp_path: Path) -> None:
    """A report killed half way leaves `.NAME.PID.*.tmp`; the next report into NAME removes
    it once its process is gone, and leaves a running report's own (and a user's)."""
    import os

    from mrbench.report.build import _clear_stopped

    out = tmp_path / "paper_world"
    stopped = tmp_path / f".paper_world.{2**22 + 12345}.abc.tmp"  # above Linux's pid_max
    running = tmp_path / f".paper_world.{os.getpid()}.def.tmp"
    mine = tmp_path / ".paper_world.notes.tmp"
    for folder in (stopped, running, mine):
        folder.mkdir()
    _clear_stopped(out)
    assert not stopped.exists() and running.is_dir() and mine.is_dir()

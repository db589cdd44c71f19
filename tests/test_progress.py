"""What a user sees while trials run: the ETA counts the updates and evaluations to come, not a
step rate; the sweep table stays readable with long condition names."""

from __future__ import annotations

import numpy as np

from mrbench.config import compose
from mrbench.run.progress import STEP_WEIGHT, Progress, table
from mrbench.trial.loop import total_steps, update_schedule


def test_the_eta_weighs_the_updates_to_come_and_the_evaluations() -> None:
    # steps 1–50 update nothing (a warm-up), steps 51–100 one update each
    updates = np.concatenate([np.zeros(51), np.arange(1, 51)])
    p = Progress("t", 100, 1.0, updates=updates, evaluations=[25, 50, 75, 100])
    p.start, p.start_steps, p.timing = 0.0, 0, True
    p.eval_times = [1.0, 1.0, 2.0, 3.0]  # four evaluations, the later ones longer: 7 s
    # at step 50 after 12 s, 7 of them evaluating: 50 steps × 0.1 = 5 units in 5 s; the two
    # evaluations to come at the mean of the last three (2 s), not of all four (1.75 s)
    work_left = 50 + STEP_WEIGHT * 50
    assert abs(p.eta(50, 12.0) - (work_left / 1.0 + 2 * 2.0)) < 1e-9
    plain = Progress("t", 100, 1.0)
    plain.start, plain.start_steps = 0.0, 0
    assert abs(plain.eta(50, 5.0) - 5.0) < 1e-9  # without a schedule: steps at the step rate


def test_the_update_schedule_is_the_trials() -> None:
    cfg = compose(["+experiment=curriculum", "curriculum=slow_first"])
    u = update_schedule(cfg)
    assert len(u) == total_steps(cfg) + 1 == 40_001
    assert u[500] == 0 and u[501] == 1  # the slow robot, past its 500 warm-up steps
    assert u[10_500] == u[10_000] == 9_500  # frozen slow robot, fast robots warming up
    assert u[10_501] == 9_502 and u[-1] == 92_500


def test_a_sweep_table_of_long_condition_names_keys_them_and_keeps_every_name() -> None:
    """A condition named by many overrides must not push rows past a terminal's width, and
    no name may be lost. Fails on a table that prints the long names in its rows."""
    long = "curriculum=none,agent.gamma=0.9,arena=oval,reward.collision=-10,robots=equal"
    results = [
        {"trial": f"default/{long},seed_set={k}/seed={k}", "status": "done", "wall_s": 60.0}
        for k in range(3)
    ]
    text = table(results)
    rows = text.splitlines()
    assert rows[2].split()[:2] == ["#1", "done"] and len(rows) == 2 + 3 + 3
    assert all(f"#{k + 1}  default/{long},seed_set={k}/seed={k}" in rows for k in range(3))
    width = max(len(line) for line in rows[:5])
    assert width < 80
    short = table([{"trial": "smoke/curriculum=none/seed=0", "status": "done"}])
    assert short.splitlines()[2].startswith("smoke/curriculum=none/seed=0  done")

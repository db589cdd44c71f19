"""Named mutations of the world, the learner, the trial loop, the metrics and the verdicts:
each one small wrong change, applied to a copy of the tree, against the tests that should
notice it. `make mutate` runs them all and writes reports/dev/mutations.json.

A mutation survives when its tests still pass: either a test is missing, or the change
does not change behaviour (an equivalent mutant); `EQUIVALENT` names those judged so, why.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutation:
    name: str
    path: str  # relative to the repository
    old: str  # must occur exactly once
    new: str
    tests: tuple[str, ...]  # pytest node ids or files that should fail


MUTATIONS = (
    Mutation(
        "no profit sharing at a collision",
        "mrbench/learn/dqn.py",
        "            self.replay.share_profit(reward, self.ps_k, self.ps_beta)",
        "            pass",
        ("tests/test_trial.py", "tests/test_dqn.py"),
    ),
    Mutation(
        "a collision in training is never restarted",
        "mrbench/env/multi_robot.py",
        "                    self.world.restart(i)",
        "                    pass",
        ("tests/test_env.py", "tests/test_rules.py"),
    ),
    Mutation(
        "the frozen robot acts in learning mode",
        "mrbench/trial/loop.py",
        "    modes = {a: Mode.LEARNING if a in stage.learning else Mode.FROZEN for a in stage.present}",  # noqa: E501
        "    modes = {a: Mode.LEARNING for a in stage.present}",
        ("tests/test_trial.py",),
    ),
    Mutation(
        "a collision bootstraps (not terminal)",
        "mrbench/learn/dqn.py",
        "            y = rewards + self.gamma * (1.0 - dones) * best",
        "            y = rewards + self.gamma * best",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "updates start one step late",
        "mrbench/learn/dqn.py",
        "        return self.learn_steps > self.warmup",
        "        return self.learn_steps > self.warmup + 1",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "a head-on crossing counts as an overtake",
        "mrbench/trial/metrics.py",
        "                if forward[pair[0]] and forward[pair[1]]:",
        "                if True:",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "the restart turns away from the road",
        "mrbench/sim/world.py",
        "            turn = self.rotate if left > right else -self.rotate  # ties turn clockwise",
        "            turn = -self.rotate if left > right else self.rotate",
        ("tests/test_world.py",),
    ),
    Mutation(
        "the clockwise restart reads the island on the left",
        "mrbench/sim/world.py",
        "        score = np.where((left == 0) & (right > 0), road, -1e9 + right - left)",
        "        score = np.where((right == 0) & (left > 0), road, -1e9 + left - right)",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "a contact is charged to both under maker",
        "mrbench/sim/world.py",
        '                charged = makers if self.contact == "maker" else (int(i), int(j))',
        "                charged = (int(i), int(j))",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "verdict (c) reversed",
        "mrbench/report/summary.py",
        '    return ("reproduced" if comp.probability > 0.5 else "not reproduced"), numbers',
        '    return ("reproduced" if comp.probability < 0.5 else "not reproduced"), numbers',
        ("tests/test_report.py",),
    ),
    Mutation(
        "verdict (a) always reproduced",
        "mrbench/report/collisions.py",
        "    if walls and robots:",
        "    if True:",
        ("tests/test_report.py",),
    ),
    Mutation(
        "verdict (b) reproduced on any mean",
        "mrbench/report/summary.py",
        "    if (lows > 0).any():",
        "    if (means >= 0).any():",
        ("tests/test_report.py",),
    ),
    Mutation(
        "Fig. 6 counts a contact twice",
        "mrbench/report/collisions.py",
        '    return train["robot"].astype(float) / 2, False',
        '    return train["robot"].astype(float), False',
        ("tests/test_report.py",),
    ),
    Mutation(
        "γ changed in conf/",
        "mrbench/conf/agent/dqn.yaml",
        "gamma: 0.95 ",
        "gamma: 0.99 ",
        ("tests/test_config.py",),
    ),
    Mutation(
        "the target refreshes every 500 updates",
        "mrbench/conf/agent/dqn.yaml",
        "target_update: 100 ",
        "target_update: 500 ",
        ("tests/test_config.py",),
    ),
    # --- the learner ---------------------------------------------------------------------
    Mutation(
        "ε never decays",
        "mrbench/learn/dqn.py",
        "        frac = min(1.0, (self.learn_steps - self.epsilon_from) / self.eps_steps)",
        "        frac = 0.0",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "the warm-up acts greedily",
        "mrbench/learn/dqn.py",
        "(self.warming_up or self.rng.random() < self.epsilon)",
        "(self.rng.random() < self.epsilon)",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "greedy takes the worst action",
        "mrbench/learn/dqn.py",
        "        return q.argmax(dim=1).cpu().numpy()",
        "        return q.argmin(dim=1).cpu().numpy()",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "the TD target reads the online network",
        "mrbench/learn/dqn.py",
        "            best = self.target(next_obs).max(dim=1).values",
        "            best = self.q(next_obs).max(dim=1).values",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "squared loss instead of eq. 3's Huber",
        "mrbench/learn/dqn.py",
        "        loss = F.smooth_l1_loss(q, y)",
        "        loss = F.mse_loss(q, y)",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "the target network is never refreshed",
        "mrbench/learn/dqn.py",
        "            self.target.load_state_dict(self.q.state_dict())",
        "            pass",
        ("tests/test_dqn.py",),
    ),
    Mutation(
        "profit sharing weighs by β^(i−1)",
        "mrbench/learn/replay.py",
        "            self.rewards[(t - i) % self.capacity] += beta**i * reward",
        "            self.rewards[(t - i) % self.capacity] += beta ** (i - 1) * reward",
        ("tests/test_replay.py",),
    ),
    Mutation(
        "profit sharing crosses into the previous episode",
        "mrbench/learn/replay.py",
        "            if self.starts[(t - i + 1) % self.capacity] or t - i < oldest:",
        "            if t - i < oldest:",
        ("tests/test_replay.py",),
    ),
    Mutation(
        "an episode's first state pairs with the last episode's frame",
        "mrbench/learn/replay.py",
        "        slots[:, 1] = np.where(self.starts[i], j, j - 1)",
        "        slots[:, 1] = j - 1",
        ("tests/test_replay.py",),
    ),
    Mutation(
        "the newest transition is sampled before its next frame exists",
        "mrbench/learn/replay.py",
        "        newest = self.count - 2",
        "        newest = self.count - 1",
        ("tests/test_replay.py",),
    ),
    # --- the trial loop and the curriculum -----------------------------------------------
    Mutation(
        "the frozen robot keeps storing experience",
        "mrbench/trial/loop.py",
        "            for a in stage.learning:\n                done = ",
        "            for a in stage.present:\n                done = ",
        ("tests/test_trial.py",),
    ),
    Mutation(
        "the transition after a collision is not an episode start",
        "mrbench/trial/loop.py",
        "                trial.starts[a] = done",
        "                trial.starts[a] = False",
        ("tests/test_trial.py",),
    ),
    Mutation(
        "a stage's ε restart is skipped",
        "mrbench/trial/loop.py",
        "        if stage.restart_epsilon:",
        "        if False:",
        ("tests/test_trial.py", "tests/test_curriculum.py"),
    ),
    Mutation(
        "the replay stores the previous image as the state's",
        "mrbench/trial/loop.py",
        "                frame = obs[a][0]",
        "                frame = obs[a][1]",
        ("tests/test_trial.py",),
    ),
    Mutation(
        "evaluations start inside the warm-up",
        "mrbench/trial/loop.py",
        "            if trial.env_step >= warmup and trial.env_step % eval_every == 0:",
        "            if trial.env_step % eval_every == 0:",
        ("tests/test_trial.py",),
    ),
    Mutation(
        "multi_step counts the slow robot's stage too",
        "mrbench/trial/loop.py",
        "            trial.multi_step += int(full)",
        "            trial.multi_step += 1",
        ("tests/test_trial.py",),
    ),
    Mutation(
        "the curriculum's last stage counts stage 1 as three-robot steps",
        "mrbench/trial/curriculum.py",
        "        if set(present) == set(agents):\n            full_steps += steps",
        "        if True:\n            full_steps += steps",
        ("tests/test_curriculum.py",),
    ),
    # --- the world -----------------------------------------------------------------------
    Mutation(
        "the slow robot moves at full speed",
        "mrbench/sim/kinematics.py",
        "    moves = table[np.asarray(actions, dtype=np.int64)] * np.asarray(speeds)[:, None]",
        "    moves = table[np.asarray(actions, dtype=np.int64)].copy()",
        ("tests/test_kinematics.py",),
    ),
    Mutation(
        "moves in the world frame, not the robot's",
        "mrbench/sim/kinematics.py",
        "    out[:, 0] += cos * moves[:, 0] - sin * moves[:, 1]",
        "    out[:, 0] += moves[:, 0]",
        ("tests/test_kinematics.py",),
    ),
    Mutation(
        "rotations turn the other way",
        "mrbench/sim/kinematics.py",
        "    out[:, 2] = wrap_angle(poses[:, 2] + moves[:, 2])",
        "    out[:, 2] = wrap_angle(poses[:, 2] - moves[:, 2])",
        ("tests/test_kinematics.py",),
    ),
    Mutation(
        "a wall is hit only at the robot's centre",
        "mrbench/sim/world.py",
        "        wall = self.arena.clearance(proposed[:, :2]) < self.radius  # (N,)",
        "        wall = self.arena.clearance(proposed[:, :2]) < 0  # (N,)",
        ("tests/test_world.py",),
    ),
    Mutation(
        "robots touch at one radius apart",
        "mrbench/sim/world.py",
        "np.triu(gaps < 2 * self.radius)",
        "np.triu(gaps < self.radius)",
        ("tests/test_world.py", "tests/test_rules.py"),
    ),
    Mutation(
        "a colliding move is kept",
        "mrbench/sim/world.py",
        "            final = np.where(undone[:, None], self.poses, proposed)",
        "            final = proposed",
        ("tests/test_world.py",),
    ),
    Mutation(
        "the clockwise restart may keep the heading",
        "mrbench/sim/world.py",
        "        turns = np.array([k * self.rotate for k in range(1, steps)])",
        "        turns = np.array([k * self.rotate for k in range(steps)])",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "the clockwise restart ignores what lies ahead of the body",
        "mrbench/sim/world.py",
        "        score = np.where(blocked, score - 1e12, score)",
        "        score = np.where(blocked, score, score)",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "the clockwise restart counts a robot ahead as a wall",
        "mrbench/sim/world.py",
        "        wall = (row != self.road_value) & (row != self.robot_value)  # (T, columns) bool",
        "        wall = row != self.road_value  # (T, columns) bool",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "the clockwise restart's look ahead spans the whole row",
        "mrbench/sim/optics.py",
        "    return slice(max(0, math.ceil(width / 2 - half)), min(width, math.floor(width / 2 + half)))",  # noqa: E501
        "    return slice(0, width)",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "the clockwise restart's look ahead is blocked by one pixel",
        "mrbench/sim/world.py",
        "AHEAD_BLOCKED: Final[float] = 0.25",
        "AHEAD_BLOCKED: Final[float] = 0.0",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "the restart backs up forwards",
        "mrbench/sim/world.py",
        "        xy = np.stack([x - distances * math.cos(yaw), y - distances * math.sin(yaw)], axis=1)",  # noqa: E501
        "        xy = np.stack([x + distances * math.cos(yaw), y + distances * math.sin(yaw)], axis=1)",  # noqa: E501
        ("tests/test_world.py",),
    ),
    Mutation(
        "the restart backs up through a wall",
        "mrbench/sim/world.py",
        "        last = blocked[0] - 1 if len(blocked) else len(distances) - 1",
        "        last = len(distances) - 1",
        ("tests/test_world.py",),
    ),
    Mutation(
        "distance sensors read from the robot's centre",
        "mrbench/sim/world.py",
        "        start = centre[:, None] + unit * (self.radius + RAY_EPS)",
        "        start = centre[:, None] + unit * RAY_EPS",
        ("tests/test_world.py", "tests/test_env.py"),
    ),
    Mutation(
        "far when any sensor is far",
        "mrbench/env/reward.py",
        "    return bool(min(sensors) >= far_distance)",
        "    return bool(max(sensors) >= far_distance)",
        ("tests/test_reward.py",),
    ),
    Mutation(
        "the far rewards shift by one action",
        "mrbench/env/reward.py",
        "        return float(cfg.far_by_action[action])",
        "        return float(cfg.far_by_action[(action + 1) % len(cfg.far_by_action)])",
        ("tests/test_reward.py",),
    ),
    # --- the metrics ---------------------------------------------------------------------
    Mutation(
        "the slow robot passing a fast one counts",
        "mrbench/trial/metrics.py",
        "        self.pairs = [(f, s) for f in fast for s in slow]",
        "        self.pairs = [(f, s) for f in fast for s in slow] + [(s, f) for f in fast for s in slow]",  # noqa: E501
        ("tests/test_rules.py",),
    ),
    Mutation(
        "jitter across the line counts again",
        "mrbench/trial/metrics.py",
        "                self.best[pair] = level\n",
        "                pass\n",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "a contact counts once per robot in the window",
        "mrbench/trial/metrics.py",
        '            self.contacts += sum(a < other for other in infos[a]["touched"])',
        '            self.contacts += len(infos[a]["touched"])',
        ("tests/test_rules.py", "tests/test_trial.py"),
    ),
    # --- the verdicts --------------------------------------------------------------------
    Mutation(
        "verdict (a) tests walls from the middle third to the last",
        "mrbench/report/collisions.py",
        "        paired(walls[:, 0], walls[:, 1]),",
        "        paired(walls[:, 1], walls[:, 2]),",
        ("tests/test_report.py",),
    ),
    Mutation(
        "verdict (a) tests robots from the first third to the middle",
        "mrbench/report/collisions.py",
        "        paired(robots[:, 1], robots[:, 2]),",
        "        paired(robots[:, 0], robots[:, 1]),",
        ("tests/test_report.py",),
    ),
    Mutation(
        "verdict (c) ignores its p-value",
        "mrbench/report/summary.py",
        "    if np.isnan(comp.p_value) or comp.p_value >= settings().alpha:",
        "    if np.isnan(comp.p_value):",
        ("tests/test_report.py",),
    ),
    Mutation(
        "verdict (b) not reproduced while robots still overtake",
        "mrbench/report/summary.py",
        "    if (means == 0).all():",
        "    if (lows <= 0).all():",
        ("tests/test_report.py",),
    ),
    # --- numbers pinned where they are composed ------------------------------------------
    Mutation(
        "batch size changed in conf/",
        "mrbench/conf/agent/dqn.yaml",
        "batch_size: 32 ",
        "batch_size: 64 ",
        ("tests/test_config.py",),
    ),
    Mutation(
        "warm-up changed in conf/",
        "mrbench/conf/agent/dqn.yaml",
        "warmup: 500 ",
        "warmup: 1000 ",
        ("tests/test_config.py",),
    ),
    Mutation(
        "ε's schedule changed in conf/",
        "mrbench/conf/agent/dqn.yaml",
        "  steps: 12500",
        "  steps: 10000",
        ("tests/test_config.py",),
    ),
    Mutation(
        "a test run's limit changed in conf/",
        "mrbench/conf/config.yaml",
        "  max_steps: 500 ",
        "  max_steps: 1000 ",
        ("tests/test_config.py",),
    ),
    Mutation(
        "test runs per evaluation changed in conf/",
        "mrbench/conf/config.yaml",
        "  eval_runs: 10 ",
        "  eval_runs: 5 ",
        ("tests/test_config.py",),
    ),
    # --- the environment and the test runs ----------------------------------------------
    Mutation(
        "a restarted robot's state keeps its image from before the collision",
        "mrbench/env/multi_robot.py",
        "            prev = self._images[i] if restarted and collisions[i] else previous[i]",
        "            prev = previous[i]",
        ("tests/test_env.py", "tests/test_trial.py"),
    ),
    Mutation(
        "the observation's two frames swapped",
        "mrbench/env/multi_robot.py",
        "            obs[agent] = np.stack([self._images[i], prev])",
        "            obs[agent] = np.stack([prev, self._images[i]])",
        ("tests/test_env.py", "tests/test_trial.py"),
    ),
    Mutation(
        "a test run goes on after a collision",
        "mrbench/env/multi_robot.py",
        '        ended = self.mode == "test" and any(c is not None for c in collisions)',
        "        ended = False",
        ("tests/test_env.py", "tests/test_trial.py"),
    ),
    Mutation(
        "test runs restart a robot that collides",
        "mrbench/env/multi_robot.py",
        '        if self.mode == "train":\n            for i, c in enumerate(collisions):',
        "        if True:\n            for i, c in enumerate(collisions):",
        ("tests/test_env.py", "tests/test_trial.py"),
    ),
    Mutation(
        "a test run lasts one step past its limit",
        "mrbench/env/multi_robot.py",
        '        cut = self.mode == "test" and not ended and self.t >= self.max_steps',
        '        cut = self.mode == "test" and not ended and self.t > self.max_steps',
        ("tests/test_env.py", "tests/test_trial.py"),
    ),
    Mutation(
        "every evaluation starts from the first one's starts",
        "mrbench/trial/evaluate.py",
        "            o, infos = env.reset(seed=eval_seed(k, j))",
        "            o, infos = env.reset(seed=eval_seed(0, j))",
        ("tests/test_trial.py",),
    ),
    Mutation(
        "a test run ended by a contact is credited to the robot met",
        "mrbench/trial/evaluate.py",
        '        return {"ended_by": "+".join(makers), "partner": partner, "end": "robot"}',
        '        return {"ended_by": partner, "partner": "+".join(makers), "end": "robot"}',
        ("tests/test_rules.py", "tests/test_trial.py"),
    ),
    Mutation(
        "the maker rule skips the move-alone test",
        "mrbench/sim/world.py",
        "        if alone:\n            return alone",
        "        if False:\n            return alone",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "the clockwise restart ignores the road ahead",
        "mrbench/sim/world.py",
        "        score = np.where((left == 0) & (right > 0), road, -1e9 + right - left)",
        "        score = np.where((left == 0) & (right > 0), 0, -1e9 + right - left)",
        ("tests/test_rules.py",),
    ),
    Mutation(
        "a window's progress is the distance from the reset",
        "mrbench/trial/metrics.py",
        '            self.progress[a] += infos[a]["s"] - before[a]',
        '            self.progress[a] += infos[a]["s"]',
        ("tests/test_rules.py", "tests/test_trial.py"),
    ),
    Mutation(
        "the worlds' final scores all from the experiment reported",
        "mrbench/report/summary.py",
        "            c for c in world.conditions.values() if c.curriculum in settings()",
        "            c for c in exp.conditions.values() if c.curriculum in settings()",
        ("tests/test_report.py::test_the_paper_world_is_reported_beside_the_first_world",),
    ),
    Mutation(
        "a world's contact rule read from its restart's key",
        "mrbench/report/worlds.py",
        '("a contact is charged to", ("robots", "contact")),',
        '("a contact is charged to", ("robots", "restart", "turn")),',
        ("tests/test_report.py::test_the_paper_world_is_reported_beside_the_first_world",),
    ),
    Mutation(
        "the worlds side by side in the first world's report too",
        "mrbench/report/summary.py",
        "exp.name == settings().paper_experiments[0] or len(found) < 2",
        "len(found) < 2",
        ("tests/test_report.py::test_the_paper_world_is_reported_beside_the_first_world",),
    ),
    Mutation(
        "reasons for (c): a robot's span from every stage, not those it learns in",
        "mrbench/report/reasons.py",
        'if s["steps"] and stages.learns(s, a)) for a in order',
        'if s["steps"]) for a in order',
        ("tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed",),
    ),
    Mutation(
        "reasons for (c): a robot's frozen windows counted as learning",
        "mrbench/report/stages.py",
        "    tr = tr[_present(tr, robot) & learning]",
        "    tr = tr[_present(tr, robot)]",
        ("tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed",),
    ),
    Mutation(
        "reasons for (c): the difference taken without − with",
        "mrbench/report/reasons.py",
        "paired(np.array([with_c[s] for s in seeds]), np.array([without[s] for s in seeds]))",
        "paired(np.array([without[s] for s in seeds]), np.array([with_c[s] for s in seeds]))",
        ("tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed",),
    ),
    Mutation(
        "reasons for (c): fixed-order ends read as who made the contact",
        "mrbench/report/reasons.py",
        '    if "partner" not in trial.evals:',
        "    if False:",
        ("tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed",),
    ),
    Mutation(
        "(c) at equal environment steps: the window taken from every evaluation, solo ones too",
        "mrbench/report/reasons.py",
        'figures.eval_means(t).query("~solo")["env_step"] for t in without.trials + cond.trials',
        'figures.eval_means(t)["env_step"] for t in without.trials + cond.trials',
        (
            "tests/test_report.py::"
            "test_c_at_equal_environment_steps_leaves_the_curriculums_solo_stage_out",
        ),
    ),
    Mutation(
        "the paper's no-curriculum condition: the first with that curriculum, a variant too",
        "mrbench/report/aggregate.py",
        '        exact = self.conditions.get(f"curriculum={curriculum}")',
        "        exact = next((c for c in self.conditions.values()"
        " if c.curriculum == curriculum), None)",
        (
            "tests/test_report.py::"
            "test_the_verdicts_read_the_papers_conditions_beside_a_variant_of_them",
        ),
    ),
    Mutation(
        "a report again leaves an earlier report's figure it no longer draws",
        "mrbench/report/summary.py",
        "            if path.is_file() and path.stem in OWN_STEMS and path.name not in made:",
        "            if False:",
        (
            "tests/test_report.py::"
            "test_a_report_again_drops_the_figures_it_no_longer_draws_and_keeps_other_files",
        ),
    ),
    Mutation(
        "a jammed window needs more than 90 % of its steps",
        "mrbench/report/collisions.py",
        '    return float((worst >= JAMMED * train["steps"]).sum())',
        '    return float((worst > JAMMED * train["steps"]).sum())',
        ("tests/test_report.py::test_the_reasons_for_c_are_set_side_by_side_paired_by_seed",),
    ),
    Mutation(
        "no progress recorded counts as 0 % counterclockwise",
        "mrbench/report/collisions.py",
        "    if not len(rows) or progress.empty:",
        "    if not len(rows):",
        ("tests/test_report.py::test_the_paper_world_is_reported_beside_the_first_world",),
    ),
)

EQUIVALENT: dict[str, str] = {}  # mutation name → why it cannot change behaviour
# The copy itself must pass: the same harness with no change at all, on these tests.
CONTROL = Mutation(
    "control: no change",
    "mrbench/learn/dqn.py",
    "        return self.learn_steps > self.warmup",
    "        return self.learn_steps > self.warmup",
    ("tests/test_rules.py", "tests/test_config.py", "tests/test_dqn.py"),
)


def run_one(m: Mutation, python: str) -> dict[str, object]:
    """Apply `m` to a copy of mrbench/ and tests/, run its tests there, restore nothing
    (the copy goes); caught when the tests fail."""
    with tempfile.TemporaryDirectory(prefix="mrbench-mutant-") as tmp:
        for part in ("mrbench", "tests", "pyproject.toml"):
            src = ROOT / part
            (shutil.copytree if src.is_dir() else shutil.copy)(src, Path(tmp) / part)
        target = Path(tmp) / m.path
        text = target.read_text()
        if text.count(m.old) != 1:
            return {
                "name": m.name,
                "status": "stale",
                "why": f"{m.path}: the line to change is gone",
            }
        target.write_text(text.replace(m.old, m.new))
        env = os.environ | {"PYTHONPATH": tmp}
        started = time.monotonic()
        done = subprocess.run(
            [python, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *m.tests],
            cwd=tmp,
            env=env,
            capture_output=True,
            text=True,
        )
        caught = done.returncode != 0
        return {
            "name": m.name,
            "status": "caught"
            if caught
            else ("equivalent" if m.name in EQUIVALENT else "survived"),
            "tests": list(m.tests),
            "seconds": round(time.monotonic() - started, 1),
        }


def main() -> int:
    """`python tools/mutations.py [WORD]`: every mutation, or those whose name has WORD
    (then their rows of an existing mutations.json are replaced and its score recounted)."""
    only = sys.argv[1] if len(sys.argv) > 1 else None
    out = ROOT / "reports" / "dev" / "mutations.json"
    control = run_one(CONTROL, sys.executable)
    if control["status"] == "caught":
        print("the unchanged copy fails its tests: no score", file=sys.stderr)
        return 2
    rows = []
    for m in (m for m in MUTATIONS if only is None or only in m.name):
        row = run_one(m, sys.executable)
        print(f"{row['status']:>10}  {m.name}", flush=True)
        rows.append(row)
    if only is not None and out.is_file():  # merge into the last full run's rows
        fresh = {r["name"]: r for r in rows}
        kept = json.loads(out.read_text())["mutations"]
        names = {m.name for m in MUTATIONS}  # a mutation since removed drops out
        rows = [fresh.pop(r["name"], r) for r in kept if r["name"] in names]
        rows += list(fresh.values())
    caught = sum(r["status"] == "caught" for r in rows)
    judged = sum(r["status"] in ("caught", "equivalent") for r in rows)
    score = {
        "caught": caught,
        "of": len(rows),
        "caught_or_equivalent": judged,
        "control": control,
        "mutations": rows,
    }
    if only is None or out.is_file():
        out.write_text(json.dumps(score, indent=2) + "\n")
    print(f"{caught} of {len(rows)} caught ({judged} with the equivalent ones)")
    return 0 if judged == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())

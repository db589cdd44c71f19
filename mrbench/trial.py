"""One trial: one seed of one condition, trained and evaluated as §2 and §4.1 describe.

Read it top to bottom: seeding, then the curriculum's stages, then the steps of each
stage (act → env step → store with profit sharing → update → every window the training
metrics, every `eval_every` steps past the warm-up an evaluation).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
import torch
from omegaconf import DictConfig, OmegaConf

from mrbench.env import MultiRobotEnv
from mrbench.evaluate import Evaluator
from mrbench.learn.curriculum import Stage, stages
from mrbench.learn.dqn import DQNAgent, Mode
from mrbench.metrics import Overtakes, Window


@dataclass
class TrialResult:
    """Both tables of a trial. `env_step` counts every environment step (stage 1 included);
    `multi_step` counts only steps with every robot present (Fig. 9 is drawn both ways)."""

    train: pd.DataFrame  # one row per training window
    evals: pd.DataFrame  # one row per test run
    config: dict[str, Any] = field(default_factory=dict)


class Hook:
    """Called by the loop; the pipeline checkpoints and records here without changing it."""

    def on_step(self, trial: Trial, infos: dict[str, dict]) -> None: ...

    def on_window(self, trial: Trial, row: dict[str, Any]) -> None: ...

    def on_eval(self, trial: Trial, rows: list[dict[str, Any]]) -> None: ...


@dataclass
class Trial:
    """The loop's state, visible to hooks."""

    cfg: DictConfig
    learners: dict[str, DQNAgent]
    env_rng: np.random.Generator
    stage: Stage | None = None
    env: MultiRobotEnv | None = None
    env_step: int = 0
    multi_step: int = 0
    evaluations: int = 0
    train_rows: list[dict[str, Any]] = field(default_factory=list)
    eval_rows: list[dict[str, Any]] = field(default_factory=list)


def run(cfg: DictConfig, hook: Hook | None = None) -> TrialResult:
    """Train and evaluate one trial of the composed, validated `cfg`."""
    hook = hook or Hook()
    agents = list(cfg.robots.agents)
    plan = stages(cfg.curriculum, agents, int(cfg.train.steps))

    # SEEDING: every generator of the trial comes from cfg.seed, here and nowhere else.
    torch.manual_seed(cfg.seed)
    torch.use_deterministic_algorithms(True)
    torch.set_num_threads(int(cfg.threads))
    env_seed, *agent_seeds = np.random.SeedSequence(cfg.seed).spawn(1 + len(agents))
    obs_shape = (2, int(cfg.camera.height), int(cfg.camera.width))
    learners = {
        a: DQNAgent(
            cfg.agent,
            cfg.reward.profit_sharing,
            obs_shape,
            len(cfg.robots.actions),
            np.random.default_rng(s),
            device=str(cfg.device),
        )
        for a, s in zip(agents, agent_seeds, strict=True)
    }
    trial = Trial(cfg, learners, np.random.default_rng(env_seed))

    for stage in plan:
        _run_stage(trial, stage, hook)

    return TrialResult(
        train=pd.DataFrame(trial.train_rows),
        evals=pd.DataFrame(trial.eval_rows),
        config=OmegaConf.to_container(cfg, resolve=True),  # type: ignore[arg-type]
    )


def _run_stage(trial: Trial, stage: Stage, hook: Hook) -> None:
    cfg, learners = trial.cfg, trial.learners
    trial.stage = stage
    full = set(stage.present) == set(cfg.robots.agents)
    modes = {a: Mode.LEARNING if a in stage.learning else Mode.FROZEN for a in stage.present}
    env = trial.env = MultiRobotEnv(cfg, mode="train", agents=stage.present, rng=trial.env_rng)
    evaluator = Evaluator(cfg, stage.present, int(cfg.train.eval_runs))
    obs, infos = env.reset()
    overtakes = Overtakes({a: float(cfg.robots.agents[a]) for a in stage.present}, env.arena.length)
    overtakes.reset(infos)
    starts = dict.fromkeys(stage.present, True)  # the next transition begins an episode
    window = Window(stage.present)

    for _ in range(stage.steps):
        # ALGO LOGIC: act, step the world
        actions = {a: learners[a].act(obs[a], modes[a]) for a in stage.present}
        before = {a: infos[a]["s"] for a in stage.present}
        next_obs, rewards, _, _, infos = env.step(actions)

        # ALGO LOGIC: store (profit sharing at a collision) and update
        losses: dict[str, float | None] = {}
        for a in stage.learning:
            done = infos[a]["collision"] is not None  # terminal: no bootstrap
            losses[a] = learners[a].observe(obs[a][0], actions[a], rewards[a], done, starts[a])
            starts[a] = done
        obs = next_obs
        trial.env_step += 1
        trial.multi_step += int(full)
        window.add(rewards, infos, before, losses, overtakes.update(infos))
        hook.on_step(trial, infos)

        # METRICS: the training window (Fig. 6) and the evaluation (§4.1, Fig. 9)
        if trial.env_step % cfg.train.window == 0:
            _close_window(trial, window, hook)
            window = Window(stage.present)
        if trial.env_step >= cfg.agent.warmup and trial.env_step % cfg.train.eval_every == 0:
            _evaluate(trial, evaluator, hook)

    if window.steps:
        _close_window(trial, window, hook)
    for a in stage.learning:
        learners[a].replay.cut()  # the next stage resets the arena: no next frame comes
    env.close()
    evaluator.close()


def _context(trial: Trial) -> dict[str, Any]:
    stage = trial.stage
    assert stage is not None
    return {
        "env_step": trial.env_step,
        "multi_step": trial.multi_step,
        "stage": stage.name,
        "present": ",".join(stage.present),
    }


def _close_window(trial: Trial, window: Window, hook: Hook) -> None:
    row = window.row(**_context(trial))
    for a, learner in trial.learners.items():
        row[f"epsilon_{a}"] = learner.epsilon
    trial.train_rows.append(row)
    hook.on_window(trial, row)


def _evaluate(trial: Trial, evaluator: Evaluator, hook: Hook) -> None:
    k = trial.evaluations
    rows = [{"eval": k, **_context(trial), **r} for r in evaluator.run(k, trial.learners)]
    trial.evaluations += 1
    trial.eval_rows.extend(rows)
    hook.on_eval(trial, rows)

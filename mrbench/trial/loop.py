"""One trial: one seed of one condition, trained and evaluated as §2 and §4.1 describe.

Read it top to bottom: seeding, then the curriculum's stages, then the steps of each
stage (act → env step → store with profit sharing → update → every window the training
metrics, every `eval_every` steps past the warm-up an evaluation). A `Hook` sees the loop
(checkpoints, recordings, progress) without changing it; `Trial.state_dict` is everything
the loop needs to go on from a step bit-identically.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
import torch
from omegaconf import DictConfig, OmegaConf

from mrbench.config.curriculum import Stage, stages
from mrbench.env.multi_robot import MultiRobotEnv
from mrbench.learn.determinism import use_deterministic_algorithms
from mrbench.learn.dqn import DQNAgent, Mode
from mrbench.learn.group import LearnerGroup, update_all
from mrbench.learn.heap import keep_freed_memory
from mrbench.trial.evaluate import Evaluator, Trace
from mrbench.trial.metrics import Overtakes, Window, speeds_of


@dataclass
class TrialResult:
    """Both tables of a trial. `env_step` counts every environment step (stage 1 included);
    `multi_step` counts only steps with every robot present (Fig. 9 is drawn both ways)."""

    train: pd.DataFrame  # one row per training window
    evals: pd.DataFrame  # one row per test run
    config: dict[str, Any] = field(default_factory=dict)
    learners: dict[str, DQNAgent] = field(default_factory=dict, repr=False)


class Hook:
    """Called by the loop; the pipeline checkpoints, records and reports here."""

    def on_stage(self, trial: Trial) -> None: ...

    def on_step(self, trial: Trial, actions: dict[str, int], infos: dict[str, dict]) -> None: ...

    def on_window(self, trial: Trial, row: dict[str, Any]) -> None: ...

    def on_eval(self, trial: Trial, rows: list[dict[str, Any]], trace: Trace | None) -> None:
        """`trace` holds every step of the runs for the traced evaluations, else None."""

    def on_evaluate(self, trial: Trial) -> None:
        """Before an evaluation, which the state holds only once it has ended."""

    def on_checkpoint(self, trial: Trial) -> None:
        """After a step that ends a window (and its evaluation): a safe point to save."""

    def on_step_end(self, trial: Trial) -> None:
        """After each step and all it triggers: the state is whole, a point to stop at."""


@dataclass
class Trial:
    """The loop's state: counters, tables, learners, and the current stage's world."""

    cfg: DictConfig
    plan: list[Stage]
    learners: dict[str, DQNAgent]
    env_rng: np.random.Generator
    traced: frozenset[int] = frozenset()  # evaluations kept step by step
    stage_index: int = 0
    stage_step: int = 0  # steps done in the current stage
    env_step: int = 0
    multi_step: int = 0
    evaluations: int = 0
    train_rows: list[dict[str, Any]] = field(default_factory=list)
    eval_rows: list[dict[str, Any]] = field(default_factory=list)
    # The current stage (rebuilt at its start or from a checkpoint):
    env: MultiRobotEnv | None = None
    obs: dict[str, np.ndarray] = field(default_factory=dict)
    infos: dict[str, dict] = field(default_factory=dict)
    overtakes: Overtakes | None = None
    starts: dict[str, bool] = field(default_factory=dict)  # the next transition begins an episode
    window: Window | None = None  # the training window so far
    # curriculum.hand_over=best: each learning robot's best evaluation {"score", "q"} so far
    best: dict[str, dict[str, Any]] = field(default_factory=dict)

    @property
    def stage(self) -> Stage:
        return self.plan[min(self.stage_index, len(self.plan) - 1)]

    def state_dict(self) -> dict[str, Any]:
        """Everything but the config; taken between steps (`on_step`, `on_checkpoint`)."""
        state: dict[str, Any] = {
            "stage_index": self.stage_index,
            "stage_step": self.stage_step,
            "env_step": self.env_step,
            "multi_step": self.multi_step,
            "evaluations": self.evaluations,
            "train_rows": self.train_rows,
            "eval_rows": self.eval_rows,
            "env_rng": self.env_rng.bit_generator.state,
            "torch_rng": torch.get_rng_state(),
            "learners": {a: learner.state_dict() for a, learner in self.learners.items()},
            "best": self.best,
            "stage": None,
        }
        if self.env is not None and self.overtakes is not None:
            state["stage"] = {
                "env": self.env.state_dict(),
                "obs": self.obs,
                "infos": self.infos,
                "overtakes": self.overtakes.state_dict(),
                "starts": self.starts,
                "window": None if self.window is None else self.window.state_dict(),
            }
        return state


def setup(cfg: DictConfig) -> Trial:
    """SEEDING and construction: every generator of the trial comes from cfg.seed, here."""
    agents = list(cfg.robots.agents)
    torch.manual_seed(cfg.seed)
    use_deterministic_algorithms()  # without loading torch's compiler (learn/determinism.py)
    torch.set_num_threads(int(cfg.threads))
    keep_freed_memory()  # the update's buffers stay mapped: 18–27 % faster updates (learn/heap.py)
    env_seed, *agent_seeds = np.random.SeedSequence(cfg.seed).spawn(1 + len(agents))
    learners = {
        a: DQNAgent.from_config(cfg, np.random.default_rng(s))
        for a, s in zip(agents, agent_seeds, strict=True)
    }
    plan = stages(cfg.curriculum, agents, int(cfg.train.steps))
    return Trial(cfg, plan, learners, np.random.default_rng(env_seed), traced_evaluations(cfg))


def run(
    cfg: DictConfig, hook: Hook | None = None, resume: dict[str, Any] | None = None
) -> TrialResult:
    """Train and evaluate one trial of the composed, validated `cfg`.

    `resume` is a `Trial.state_dict()` taken by an earlier run of the same config; the
    trial goes on from there and ends as if it had never stopped.
    """
    hook = hook or Hook()
    trial = setup(cfg)
    stage_state = _restore(trial, resume) if resume is not None else None
    while trial.stage_index < len(trial.plan):
        _run_stage(trial, hook, stage_state)
        stage_state = None
        trial.stage_index += 1
        trial.stage_step = 0
    return TrialResult(
        train=pd.DataFrame(trial.train_rows),
        evals=pd.DataFrame(trial.eval_rows),
        config=OmegaConf.to_container(cfg, resolve=True),  # type: ignore[arg-type]
        learners=trial.learners,
    )


def total_steps(cfg: DictConfig) -> int:
    """Environment steps of the whole trial, every stage included."""
    return sum(
        s.steps for s in stages(cfg.curriculum, list(cfg.robots.agents), int(cfg.train.steps))
    )


def _run_stage(trial: Trial, hook: Hook, resume: dict[str, Any] | None) -> None:
    cfg, learners, stage = trial.cfg, trial.learners, trial.stage
    full = set(stage.present) == set(cfg.robots.agents)
    modes = {a: Mode.LEARNING if a in stage.learning else Mode.FROZEN for a in stage.present}
    trial.env = MultiRobotEnv(cfg, mode="train", agents=stage.present, rng=trial.env_rng)
    trial.overtakes = Overtakes(speeds_of(cfg.robots, stage.present), trial.env.arena.length)
    evaluator = Evaluator(cfg, stage.present, int(cfg.train.eval_runs))
    if resume is None:
        trial.obs, trial.infos = trial.env.reset()
        trial.overtakes.reset(trial.infos)
        trial.starts = dict.fromkeys(stage.present, True)
        _hand_over(trial)
        if stage.restart_epsilon:
            for a in stage.learning:
                learners[a].restart_epsilon()
    else:
        trial.env.load_state_dict(resume["env"])
        trial.overtakes.load_state_dict(resume["overtakes"])
        trial.obs, trial.infos = resume["obs"], resume["infos"]
        trial.starts = dict(resume["starts"])
    window = trial.window = Window(stage.present)
    if resume is not None and resume.get("window"):  # checkpoints at a window's end: none
        window.load_state_dict(resume["window"])
    group = together(cfg, [learners[a] for a in stage.learning])
    # read once: an OmegaConf lookup costs ≈ 10 µs, and the loop needs these at every step
    every_window, warmup = int(cfg.train.window), int(cfg.agent.warmup)
    eval_every = int(cfg.train.eval_every)
    hook.on_stage(trial)
    try:
        while trial.stage_step < stage.steps:
            # ALGO LOGIC: act, step the world
            obs = trial.obs
            actions = {a: learners[a].act(obs[a], modes[a]) for a in stage.present}
            before = {a: trial.infos[a]["s"] for a in stage.present}
            next_obs, rewards, _, _, infos = trial.env.step(actions)

            # ALGO LOGIC: store (profit sharing at a collision) and update
            for a in stage.learning:
                done = infos[a]["collision"] is not None  # terminal: no bootstrap
                frame = obs[a][0]  # (H, W) uint8: the current image of the state acted in
                learners[a].remember(frame, actions[a], rewards[a], done, trial.starts[a])
                trial.starts[a] = done
            due = [a for a in stage.learning if learners[a].update_due]  # past the warm-up
            losses: dict[str, float | None] = dict.fromkeys(stage.learning)
            losses |= dict(zip(due, update_all([learners[a] for a in due], group), strict=True))
            trial.obs, trial.infos = next_obs, infos
            trial.stage_step += 1
            trial.env_step += 1
            trial.multi_step += int(full)
            window.add(rewards, infos, before, losses, trial.overtakes.update(infos))
            hook.on_step(trial, actions, infos)

            # METRICS: the training window (Fig. 6) and the evaluation (§4.1, Fig. 9)
            window_done = trial.env_step % every_window == 0
            if window_done:
                _close_window(trial, window, hook)
                window = trial.window = Window(stage.present)
            if trial.env_step >= warmup and trial.env_step % eval_every == 0:
                _evaluate(trial, evaluator, hook)
            if window_done:
                hook.on_checkpoint(trial)
            hook.on_step_end(trial)

        if window.steps:
            _close_window(trial, window, hook)
        for a in stage.learning:
            learners[a].replay.cut()  # the next stage resets the arena: no next frame comes
    finally:
        trial.env.close()
        evaluator.close()
        trial.env, trial.overtakes, trial.window = None, None, None


def _hand_over(trial: Trial) -> None:
    """At a stage's start, `curriculum.hand_over=best`: each robot the stage freezes acts
    with the network of its best evaluation while it learned, not with its last one."""
    for a in trial.stage.frozen:
        if a in trial.best:
            q = trial.best.pop(a)["q"]
            trial.learners[a].q.load_state_dict(q)
            trial.learners[a].target.load_state_dict(q)


def together(cfg: DictConfig, learners: list[DQNAgent]) -> LearnerGroup | None:
    """`agent.update_together`: the stage's learners as one group (auto: on CUDA only)."""
    mode = str(cfg.agent.update_together)
    on = mode == "true" or (mode == "auto" and str(cfg.device).startswith("cuda"))
    return LearnerGroup(learners) if on and len(learners) > 1 else None


def _restore(trial: Trial, state: dict[str, Any]) -> dict[str, Any] | None:
    for key in ("stage_index", "stage_step", "env_step", "multi_step", "evaluations"):
        setattr(trial, key, int(state[key]))
    trial.train_rows = list(state["train_rows"])
    trial.eval_rows = list(state["eval_rows"])
    trial.env_rng.bit_generator.state = state["env_rng"]
    trial.best = dict(state.get("best", {}))  # checkpoints from before hand_over
    torch.set_rng_state(state["torch_rng"])
    for a, learner in trial.learners.items():
        learner.load_state_dict(state["learners"][a])
    return state["stage"]


def _context(trial: Trial) -> dict[str, Any]:
    return {
        "env_step": trial.env_step,
        "multi_step": trial.multi_step,
        "stage": trial.stage.name,
        "present": ",".join(trial.stage.present),
    }


def _close_window(trial: Trial, window: Window, hook: Hook) -> None:
    row = window.row(**_context(trial))
    for a, learner in trial.learners.items():
        row[f"epsilon_{a}"] = learner.epsilon
    trial.train_rows.append(row)
    hook.on_window(trial, row)


def _evaluate(trial: Trial, evaluator: Evaluator, hook: Hook) -> None:
    k = trial.evaluations
    hook.on_evaluate(trial)
    runs, trace = evaluator.run(k, trial.learners, trace=k in trial.traced)
    rows = [{"eval": k, **_context(trial), **r} for r in runs]
    if trial.cfg.curriculum.hand_over == "best":
        score = float(np.mean([r["steps"] for r in runs]))  # the greedy test runs' length
        for a in trial.stage.learning:
            if a not in trial.best or score > trial.best[a]["score"]:
                q = trial.learners[a].q.state_dict()
                trial.best[a] = {"score": score, "q": {n: t.clone() for n, t in q.items()}}
    trial.evaluations += 1
    trial.eval_rows.extend(rows)
    hook.on_eval(trial, rows, trace)


def update_schedule(cfg: DictConfig) -> np.ndarray:
    """Updates done by the end of each environment step, cumulative: one per learning robot
    and step once that robot is past its first `agent.warmup` learning steps.
    (total_steps + 1,) int64, entry 0 = before the first step."""
    warmup = int(cfg.agent.warmup)
    learned = dict.fromkeys(cfg.robots.agents, 0)
    per_step: list[np.ndarray] = []
    for stage in stages(cfg.curriculum, list(cfg.robots.agents), int(cfg.train.steps)):
        counts = np.zeros(stage.steps, np.int64)
        for a in stage.learning:
            counts[max(0, warmup - learned[a]) :] += 1
            learned[a] += stage.steps
        per_step.append(counts)
    return np.concatenate([np.zeros(1, np.int64), *per_step]).cumsum()


def evaluation_steps(cfg: DictConfig) -> list[int]:
    """The environment steps after which the trial evaluates (§4.1)."""
    every, warmup = int(cfg.train.eval_every), int(cfg.agent.warmup)
    return [s for s in range(every, total_steps(cfg) + 1, every) if s >= warmup]


def traced_evaluations(cfg: DictConfig) -> frozenset[int]:
    """The evaluations kept step by step: the first, the middle and the last."""
    n = len(evaluation_steps(cfg))
    return frozenset({0, n // 2, n - 1} if n else ())

"""The trial loop: same seed → bit-identical metrics; step counters; evaluations; learning."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
import pytest
import torch

from mrbench.config import compose
from mrbench.store.runs import from_tensors, to_tensors
from mrbench.trial import loop as trial
from mrbench.trial.evaluate import Evaluator, eval_seed
from tests.conftest import TINY, tiny


def _run(*overrides: str) -> trial.TrialResult:
    return trial.run(tiny(*overrides))


def test_same_seed_gives_bit_identical_metrics() -> None:
    first, again, other = _run("seed=5"), _run("seed=5"), _run("seed=6")
    pd.testing.assert_frame_equal(first.train, again.train, check_exact=True)
    pd.testing.assert_frame_equal(first.evals, again.evals, check_exact=True)
    assert not first.train.equals(other.train)


def test_tables_count_windows_evaluations_and_both_step_axes() -> None:
    result = _run(
        "curriculum=slow_first",
        "curriculum.scale=1",
        "curriculum.stages.0.steps=20",
        "curriculum.stages.1.steps=10",
    )
    train, evals = result.train, result.evals
    # 20 steps slow alone, 10 with slow frozen, 30 all learning (40 three-robot steps in all).
    assert train["env_step"].tolist() == [10, 20, 30, 40, 50, 60]
    assert train["multi_step"].tolist() == [0, 0, 10, 20, 30, 40]
    assert train["stage"].tolist() == ["slow_alone"] * 2 + ["slow_frozen"] + ["all_learning"] * 3
    assert train["steps"].eq(10).all()
    assert train.loc[0, "present"] == "slow" and pd.isna(train.loc[0, "wall_fast_1"])
    # Evaluations at env steps 20, 40, 60 (past the 10-step warm-up), 2 runs each.
    assert evals.groupby("eval")["env_step"].first().tolist() == [20, 40, 60]
    assert (evals.groupby("eval").size() == 2).all()
    assert evals.loc[evals["eval"] == 0, "present"].eq("slow").all()
    assert evals["steps"].between(1, 20).all()  # test.max_steps
    ended = evals[evals["end"] != "none"]
    assert ended["ended_by"].ne("").all() and ended["steps"].lt(20).all()


def test_evaluations_are_the_same_across_trials() -> None:
    """The start and jitter of test run j at evaluation k do not depend on the trial."""
    assert eval_seed(3, 1) == eval_seed(3, 1) != eval_seed(3, 2) != eval_seed(4, 1)
    cfg = compose()
    poses = []
    for _ in range(2):
        evaluator = Evaluator(cfg, list(cfg.robots.agents), 2)
        _, infos = evaluator.envs[1].reset(seed=eval_seed(7, 1))
        poses.append([infos[a]["pose"] for a in cfg.robots.agents])
        evaluator.close()
    assert poses[0] == poses[1]


def test_each_evaluation_starts_its_test_runs_from_its_own_draws() -> None:
    """Evaluation k's test run j starts from eval_seed(k, j): the same in every trial, and
    different from one evaluation to the next (else every evaluation would replay the first
    one's 10 starts). Fails on an evaluator that seeds by j only."""
    cfg = tiny()
    learners = trial.setup(cfg).learners
    evaluator = Evaluator(cfg, list(cfg.robots.agents), 2)
    try:
        starts = [evaluator.run(k, learners, trace=True)[1].poses[:, 0] for k in (0, 1)]
        _, infos = evaluator.envs[1].reset(seed=eval_seed(1, 1))
    finally:
        evaluator.close()
    assert not np.array_equal(starts[0], starts[1])
    expected = np.array([infos[a]["pose"] for a in cfg.robots.agents], np.float32)
    np.testing.assert_array_equal(starts[1][1], expected)


def test_each_test_run_feeds_every_step_to_its_pass_counter_and_closes_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """eval.csv's `passes` is the run's own `Passes` total after one update per step and a
    close at its end. Fails if the evaluator forgets the close (a crossing in progress when
    the run ends is lost) or shares one counter between runs."""
    from mrbench.trial import evaluate

    class Counting(evaluate.Passes):
        def update(self, infos: dict) -> int:
            self.counted += 1
            return 1

        def close(self, infos: dict) -> int:
            self.counted += 1000
            return 1000

    monkeypatch.setattr(evaluate, "Passes", Counting)
    cfg = tiny()
    evaluator = Evaluator(cfg, list(cfg.robots.agents), 3)
    try:
        rows, _ = evaluator.run(0, trial.setup(cfg).learners)
    finally:
        evaluator.close()
    assert [r["passes"] for r in rows] == [r["steps"] + 1000 for r in rows]


@pytest.mark.slow
def test_the_slow_robot_alone_learns_to_drive_laps() -> None:
    """The slow robot alone: after a few thousand steps its greedy test runs survive far
    longer than a random policy's and go round the corridor (measured: 500 steps, 1.5 laps)."""
    alone = "curriculum.stages=[{name: alone, steps: 9000, present: [slow], learning: [slow]}]"
    result = trial.run(compose(["seed=2", alone, "train.eval_every=1000"]))
    per_eval = result.evals.groupby("eval")[["steps", "distance_slow"]].mean().iloc[1:]
    best = per_eval.loc[per_eval["steps"].idxmax()]
    random = _random_policy_steps()
    assert best["steps"] > 3 * random, (per_eval, random)
    assert best["distance_slow"] > 6.8  # more than a lap of the ring's centre line


def _random_policy_steps() -> float:
    from mrbench.env.multi_robot import make_env

    env = make_env(mode="test", agents=["slow"])
    rng = np.random.default_rng(0)
    lengths = []
    for j in range(10):
        env.reset(seed=eval_seed(0, j))
        steps = 0
        while env.agents:
            env.step({"slow": int(rng.integers(5))})
            steps += 1
        lengths.append(steps)
    env.close()
    return float(np.mean(lengths))


class _Snapshot(trial.Hook):
    """Keeps a serialised copy of the state at the end of one step, as a run folder would
    at a checkpoint (a window's end) or on a signal (any step)."""

    def __init__(self, at: int) -> None:
        self.at, self.state = at, None

    def on_step_end(self, t: trial.Trial) -> None:
        if t.env_step == self.at:
            buffer = io.BytesIO()
            torch.save(to_tensors(t.state_dict()), buffer)
            self.state = buffer.getvalue()


@pytest.mark.parametrize(
    ("at", "curriculum"),
    [
        (25, "slow_first"),  # mid-window (a signal's checkpoint): the window so far is kept
        (20, "slow_first_best"),  # at a stage's end; the best network kept, frozen after
        # the same behaviour at other points, in `make test-all`
        pytest.param(30, "slow_first", marks=pytest.mark.slow),  # mid-stage
        pytest.param(15, "slow_first", marks=pytest.mark.slow),  # mid-window in stage 1
        pytest.param(20, "slow_first", marks=pytest.mark.slow),  # at a stage's end
        pytest.param(20, "slow_first_eps", marks=pytest.mark.slow),  # ε restarts after it
    ],
)
def test_resuming_from_a_checkpoint_is_bit_identical(at: int, curriculum: str) -> None:
    overrides = [
        *TINY,
        f"curriculum={curriculum}",
        "curriculum.scale=1",
        "curriculum.stages.0.steps=20",
        "curriculum.stages.1.steps=10",
    ]
    cfg = compose(overrides)
    snapshot = _Snapshot(at)
    whole = trial.run(cfg, snapshot)
    state = from_tensors(torch.load(io.BytesIO(snapshot.state), weights_only=True))
    resumed = trial.run(compose(overrides), resume=state)
    pd.testing.assert_frame_equal(whole.train, resumed.train, check_exact=True)
    pd.testing.assert_frame_equal(whole.evals, resumed.evals, check_exact=True)


class _Networks(trial.Hook):
    """The slow robot's network and score at each evaluation, and at each stage's start."""

    def __init__(self) -> None:
        self.evaluated: list[tuple[float, dict]] = []
        self.at_stage: dict[str, dict] = {}

    def on_eval(self, t: trial.Trial, rows: list, trace: object) -> None:
        if t.stage.name == "slow_alone":
            score = sum(r["steps"] for r in rows) / len(rows)
            self.evaluated.append((score, _params(t)))

    def on_stage(self, t: trial.Trial) -> None:
        self.at_stage[t.stage.name] = _params(t)


def _params(t: trial.Trial) -> dict:
    return {k: v.clone() for k, v in t.learners["slow"].q.state_dict().items()}


def _same(a: dict, b: dict) -> bool:
    return all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.parametrize("hand_over", ["last", "best"])
def test_the_frozen_slow_robot_acts_with_its_last_or_its_best_network(hand_over: str) -> None:
    cfg = compose(
        [
            *TINY,
            "curriculum=slow_first",
            f"curriculum.hand_over={hand_over}",
            "curriculum.scale=1",
            "curriculum.stages.0.steps=60",  # evaluations at steps 20, 40, 60
            "curriculum.stages.1.steps=10",
        ]
    )
    hook = _Networks()
    trial.run(cfg, hook)
    scores = [s for s, _ in hook.evaluated]
    assert len(scores) == 3
    first_best = scores.index(max(scores))  # ties: the earliest best
    frozen = hook.at_stage["slow_frozen"]
    want = hook.evaluated[first_best if hand_over == "best" else -1][1]
    assert _same(frozen, want)
    if hand_over == "best" and first_best != 2:
        assert not _same(frozen, hook.evaluated[-1][1])


@pytest.mark.parametrize("contact", ["both", "maker"])
def test_a_collision_in_training_shares_its_reward_back_and_starts_an_episode(
    contact: str,
) -> None:
    """The loop's wiring, read back from each learner's replay memory (capacity 100 > 80
    steps: nothing is overwritten). Wrong wirings this catches: no profit sharing at a
    collision, the next transition not marked as an episode's start, a collision not
    stored as terminal."""
    cfg = tiny(f"robots.contact={contact}", "train.steps=80")
    result = trial.run(cfg)
    base = {*map(float, cfg.reward.far_by_action), float(cfg.reward.otherwise)}
    beta = float(cfg.reward.profit_sharing.beta)
    collisions = 0
    for learner in result.learners.values():
        memory = learner.replay
        n = memory.count
        for j in np.flatnonzero(memory.dones[:n]):
            collisions += 1
            assert memory.rewards[j] == cfg.reward.collision  # D, and terminal
            if j + 1 < n:
                assert memory.starts[j + 1]  # the restart begins a new episode
            if j >= 1 and not memory.starts[j]:  # the step before, in the same episode
                shared = memory.rewards[j - 1] - beta * cfg.reward.collision
                assert float(memory.rewards[j - 1]) not in base
                assert any(abs(shared - b) < 1e-4 for b in base), memory.rewards[j - 1]
    assert collisions >= 3  # the tiny trial's robots do collide


def test_each_curriculum_stage_in_the_loop_acts_stores_and_updates_as_the_paper_says() -> None:
    """slow_first (tiny: slow alone 20 steps, frozen 12, then all): in stage 2 the slow
    robot acts greedily with its stage-1 network, stores nothing, updates nothing, and its
    ε does not move; the fast robots learn; in stage 3 everyone learns. Wrong wirings this
    catches: a frozen robot exploring, storing or updating; a fast robot not learning."""

    class Watch(trial.Hook):
        def __init__(self) -> None:
            self.rows: list[dict] = []
            self.before: dict = {}  # the observations the step's actions were chosen from

        def on_stage(self, t: trial.Trial) -> None:
            self.before = t.obs

        def on_step(self, t: trial.Trial, actions: dict, infos: dict) -> None:
            slow = t.learners["slow"]
            greedy = int(slow.greedy(self.before["slow"][None])[0]) if "slow" in actions else -1
            self.rows.append(
                {
                    "stage": t.stage.name,
                    "slow_stored": slow.replay.count,
                    "slow_updates": slow.updates,
                    "slow_epsilon": slow.epsilon,
                    "slow_weights": float(sum(p.detach().sum() for p in slow.q.parameters())),
                    "slow_greedy": actions.get("slow", -1) == greedy,
                    "slow_draws": str(slow.rng.bit_generator.state["state"]),  # ε's coin
                    "fast_stored": t.learners["fast_1"].replay.count,
                }
            )
            self.before = t.obs

    watch = Watch()
    trial.run(tiny("curriculum=slow_first"), watch)
    rows = pd.DataFrame(watch.rows)
    frozen = rows[rows["stage"] == "slow_frozen"]
    assert len(frozen) == 12
    for column in ("slow_stored", "slow_updates", "slow_epsilon", "slow_weights", "slow_draws"):
        assert frozen[column].nunique() == 1, column  # nothing of the slow robot moves
    assert frozen["slow_greedy"].all()
    assert frozen["fast_stored"].is_monotonic_increasing and frozen["fast_stored"].nunique() == 12
    last = rows[rows["stage"] == "all_learning"]
    assert last["slow_stored"].is_monotonic_increasing and last["slow_stored"].nunique() == len(
        last
    )


@pytest.mark.parametrize("curriculum", ["slow_first", "slow_first_eps"])
def test_a_stage_that_restarts_epsilon_restarts_it_inside_the_loop(curriculum: str) -> None:
    """slow_first_eps's last stage starts its learners' ε schedules again (ε = start at its
    first step); slow_first's goes on from where each robot's stood (the slow robot's 20
    solo learning steps of 40 have taken it halfway). Fails if the loop skips the stage's
    restart, or restarts ε in every stage."""

    class Watch(trial.Hook):
        def __init__(self) -> None:
            self.at_start: dict[str, dict[str, float]] = {}

        def on_stage(self, t: trial.Trial) -> None:
            self.at_start[t.stage.name] = {a: t.learners[a].epsilon for a in t.stage.learning}

    watch = Watch()
    trial.run(tiny(f"curriculum={curriculum}", "agent.epsilon.steps=40"), watch)
    last = watch.at_start["all_learning"]
    if curriculum == "slow_first_eps":
        assert last == {"slow": 0.1, "fast_1": 0.1, "fast_2": 0.1}
    else:
        assert last["slow"] == pytest.approx(0.05)  # 20 of 40 steps
        assert last["fast_1"] == pytest.approx(0.1 - 0.1 * 12 / 40)  # stage 2's 12 steps
    first = watch.at_start["slow_frozen"]  # the fast robots' first learning step
    assert first == {"fast_1": 0.1, "fast_2": 0.1}


def test_the_replay_stores_the_image_each_action_was_chosen_from() -> None:
    """A transition's frame is the current image of the state the robot acted in (obs[0]),
    not the one before it (obs[1]): the replay rebuilds the state as (f_j, f_j-1). Fails on
    a loop that stores obs[1], or the image after the move."""

    class Watch(trial.Hook):
        def __init__(self) -> None:
            self.before: dict = {}
            self.checked = self.differ = 0

        def on_stage(self, t: trial.Trial) -> None:
            self.before = t.obs

        def on_step(self, t: trial.Trial, actions: dict, infos: dict) -> None:
            for a in t.stage.learning:
                memory = t.learners[a].replay
                stored = memory.frames[(memory.count - 1) % (memory.capacity + 1)]
                assert np.array_equal(stored, self.before[a][0]), (a, t.env_step)
                self.checked += 1
                self.differ += int(not np.array_equal(self.before[a][0], self.before[a][1]))
            self.before = t.obs

    watch = Watch()
    trial.run(tiny("train.steps=20"), watch)
    assert watch.checked == 60 and watch.differ > 30  # the two frames do differ


def test_no_evaluation_falls_inside_the_warm_up() -> None:
    """§4.1: evaluations come after the warm-up, then every eval_every steps. With a warm-up
    of 30 steps and eval_every 20, the tiny trial evaluates after step 40 only. Fails on a
    loop that evaluates at step 20, inside the warm-up."""
    cfg = tiny("agent.warmup=30")
    result = trial.run(cfg)
    assert sorted(result.evals["env_step"].unique()) == [40] == trial.evaluation_steps(cfg)


def test_a_trials_first_steps_do_not_depend_on_how_long_it_runs() -> None:
    """The confirmatory plan (docs/preregistration.md) reads a 40,000-step no-curriculum
    trial's first 30,000 steps as the 30,000-step condition: every row up to the shorter
    length is the same, bit for bit. Fails if anything in the loop (ε, the replay, the
    evaluations) were scheduled on `train.steps`."""
    short, long = _run("train.steps=40"), _run("train.steps=70")
    prefix = long.train[long.train["env_step"] <= 40].reset_index(drop=True)
    pd.testing.assert_frame_equal(short.train, prefix, check_exact=True)
    evals = long.evals[long.evals["env_step"] <= 40].reset_index(drop=True)
    pd.testing.assert_frame_equal(short.evals, evals, check_exact=True)
    assert len(long.evals) > len(short.evals)

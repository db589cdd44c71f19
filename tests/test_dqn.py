"""One robot's learner: ε schedule, warm-up, target refresh, terminal transitions, bf16."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from mrbench.config import ConfigError, compose
from mrbench.learn.dqn import DQNAgent, Mode

SMALL = [
    "agent.replay_capacity=200",
    "agent.batch_size=4",
    "agent.warmup=10",
    "agent.target_update=3",
]


def _agent(*overrides: str) -> DQNAgent:
    cfg = compose([*SMALL, *overrides])
    torch.manual_seed(0)
    return DQNAgent.from_config(cfg, np.random.default_rng(0))


def _obs(rng: np.random.Generator) -> np.ndarray:
    return rng.integers(0, 256, (2, 27, 48), dtype=np.uint8)


def test_epsilon_falls_linearly_over_12500_learning_steps() -> None:
    agent = _agent()
    for steps, eps in [(0, 0.1), (6_250, 0.05), (12_500, 0.0), (20_000, 0.0)]:
        agent.learn_steps = steps
        assert agent.epsilon == pytest.approx(eps)


def test_warm_up_acts_uniformly_and_does_not_update() -> None:
    agent = _agent("agent.warmup=600")
    rng = np.random.default_rng(1)
    actions = [agent.act(_obs(rng), Mode.LEARNING) for _ in range(500)]
    counts = np.bincount(actions, minlength=5)
    assert counts.min() > 70  # uniform: ~100 each
    for a in actions[:50]:
        assert agent.observe(_obs(rng)[0], a, 10.0, False, False) is None
    assert agent.updates == 0


def test_updates_start_after_warm_up_and_target_refreshes_every_c() -> None:
    agent = _agent()
    rng = np.random.default_rng(2)
    losses = [agent.observe(_obs(rng)[0], 0, 10.0, False, t == 0) for t in range(12)]
    assert losses[:10] == [None] * 10 and all(x is not None for x in losses[10:])
    assert agent.updates == 2
    q, target = agent.q.state_dict(), agent.target.state_dict()
    assert not all(torch.equal(q[k], target[k]) for k in q)  # not refreshed yet
    agent.observe(_obs(rng)[0], 0, 10.0, False, False)  # update 3 = C
    q, target = agent.q.state_dict(), agent.target.state_dict()
    assert all(torch.equal(q[k], target[k]) for k in q)


def test_a_collision_is_terminal_no_bootstrap() -> None:
    agent = _agent("agent.warmup=1000")
    rng = np.random.default_rng(3)
    for t in range(40):
        agent.observe(_obs(rng)[0], t % 5, -20.0, True, True)  # every transition a collision
    with torch.no_grad():
        agent.target.head[-1].bias.fill_(1e6)  # any bootstrap would dominate the loss
    state = agent.rng.bit_generator.state
    batch = agent.replay.sample(4, agent.rng)
    agent.rng.bit_generator.state = state  # update() draws the same batch
    with torch.no_grad():
        q = agent.q(batch.obs, bf16=agent.bf16).gather(1, batch.actions[:, None]).squeeze(1)
    expected = F.smooth_l1_loss(q, batch.rewards)
    assert agent.update() == pytest.approx(float(expected), rel=1e-6)


def test_the_td_target_bootstraps_from_the_target_network() -> None:
    """Eq. 2: y = r + γ max_a' Q_target(s', a'). Fails if y reads the online network (its
    values are near 0, the target's here near 50) or if γ is dropped."""
    agent = _agent("agent.warmup=1000")
    rng = np.random.default_rng(5)
    for t in range(40):
        agent.observe(_obs(rng)[0], t % 5, 10.0, False, t == 0)  # no collision: bootstraps
    with torch.no_grad():
        agent.target.head[-1].bias.copy_(torch.arange(5.0) + 50.0)  # action 4 is the best
    state = agent.rng.bit_generator.state
    batch = agent.replay.sample(4, agent.rng)
    agent.rng.bit_generator.state = state  # update() draws the same batch
    with torch.no_grad():
        q = agent.q(batch.obs, bf16=agent.bf16).gather(1, batch.actions[:, None]).squeeze(1)
        best = agent.target(batch.next_obs).max(dim=1).values
        assert float(best.min()) > 50.0  # the target's values, not the online network's
    expected = F.smooth_l1_loss(q, batch.rewards + 0.95 * best)
    assert agent.update() == pytest.approx(float(expected), rel=1e-6)


def test_frozen_and_greedy_act_on_the_argmax_without_drawing() -> None:
    agent = _agent()
    obs = _obs(np.random.default_rng(4))
    state = agent.rng.bit_generator.state
    best = int(agent.q(torch.from_numpy(obs[None])).argmax())
    assert agent.act(obs, Mode.FROZEN) == best == agent.act(obs, Mode.GREEDY)
    assert agent.rng.bit_generator.state == state


def test_bf16_updates_keep_fp32_weights() -> None:
    cfg = compose(["agent.precision=bf16", "agent.replay_capacity=100", "agent.batch_size=4"])
    agent = DQNAgent.from_config(cfg, np.random.default_rng(0))
    rng = np.random.default_rng(1)
    for t in range(8):
        agent.replay.add(rng.integers(0, 256, (27, 48), dtype=np.uint8), 0, 10.0, False, t == 0)
    assert np.isfinite(agent.update())
    assert all(p.dtype.is_floating_point and p.dtype.itemsize == 4 for p in agent.q.parameters())


def test_an_unknown_precision_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"agent\.precision"):
        compose(["agent.precision=fp16"])


def test_bf16_is_the_online_networks_update_only() -> None:
    """agent.precision=bf16: acting and TD targets stay fp32 (all-bf16 learned worse)."""
    cfg = compose(["agent.precision=bf16", "agent.replay_capacity=100", "agent.batch_size=8"])
    agent = DQNAgent.from_config(cfg, np.random.default_rng(0))
    rng = np.random.default_rng(1)
    for t in range(20):
        agent.replay.add(rng.integers(0, 256, (27, 48), dtype=np.uint8), t % 5, 1.0, False, t == 0)
    obs = rng.integers(0, 256, (4, 2, 27, 48), dtype=np.uint8)
    with torch.no_grad():
        fp32 = agent.q(torch.from_numpy(obs)).argmax(dim=1).numpy()
    np.testing.assert_array_equal(agent.greedy(obs), fp32)
    state = agent.rng.bit_generator.state
    b = agent.replay.sample(8, agent.rng)
    agent.rng.bit_generator.state = state  # update() draws the same batch
    with torch.no_grad():
        q = agent.q(b.obs, bf16=True).gather(1, b.actions[:, None]).squeeze(1)
        y = b.rewards + cfg.agent.gamma * (1 - b.dones) * agent.target(b.next_obs).max(1).values
        expected = float(F.smooth_l1_loss(q, y))
        all_bf16 = agent.target(b.next_obs, bf16=True).max(1).values
    assert agent.update() == pytest.approx(expected, rel=1e-6)
    assert not torch.equal(all_bf16, agent.target(b.next_obs).max(1).values)  # it would differ


def test_restarting_epsilon_starts_the_schedule_again_and_survives_a_checkpoint() -> None:
    agent = _agent()
    agent.learn_steps = 10_000  # the slow robot after curriculum stage 1: ε = 0.02
    assert agent.epsilon == pytest.approx(0.02)
    agent.restart_epsilon()
    assert agent.epsilon == pytest.approx(0.1)
    agent.learn_steps += 6_250
    assert agent.epsilon == pytest.approx(0.05)
    state = agent.state_dict()
    fresh = _agent()
    fresh.load_state_dict(state)
    assert fresh.epsilon == pytest.approx(0.05)
    del state["epsilon_from"]  # a checkpoint written before the key existed
    fresh.load_state_dict(state)
    assert fresh.epsilon == 0.0  # 16,250 steps since the start: the schedule is over


def test_a_collision_shares_its_reward_over_the_papers_five_steps_back() -> None:
    # eq. 4 where the learner calls it, with the paper's K = 5 and β = 0.7 from the config
    # (§4.1): must catch the call made with K − 1 or K + 1, another β, or not made at all
    agent = _agent()
    rng = np.random.default_rng(2)
    for step in range(8):
        agent.remember(_obs(rng)[0], 2, 10.0, done=False, start=step == 0)
    agent.remember(_obs(rng)[0], 0, -20.0, done=True, start=False)
    shared = [10.0 - 20.0 * 0.7**i for i in (5, 4, 3, 2, 1)]  # steps 3..7, then the collision
    assert agent.replay.rewards[:9].tolist() == pytest.approx([10.0] * 3 + shared + [-20.0])

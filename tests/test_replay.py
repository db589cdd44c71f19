"""Replay memory: frames stored once, reconstruction at the wrap, eq. 4, episode boundaries."""

from __future__ import annotations

import numpy as np
import pytest

from mrbench.learn.replay import ReplayMemory


def frame(t: int) -> np.ndarray:
    return np.full((27, 48), t % 256, np.uint8)


def fill(
    memory: ReplayMemory, n: int, starts: set[int] = frozenset(), dones: set[int] = frozenset()
) -> None:
    for t in range(n):
        memory.add(frame(t), t % 5, float(t), t in dones, t == 0 or t in starts)


def test_a_full_memory_stays_near_130_mb() -> None:
    memory = ReplayMemory(100_000, (27, 48))
    assert memory.frames.shape == (100_001, 27, 48)
    assert 129e6 < memory.nbytes < 132e6  # one frame per transition, not two per side


def test_capacity_keeps_only_the_newest() -> None:
    memory = ReplayMemory(10, (27, 48))
    fill(memory, 25)
    assert len(memory) == 10 and memory.count == 25
    batch = memory.sample(500, np.random.default_rng(0))
    stored = batch.obs[:, 0, 0, 0].numpy()
    # Sampleable: transitions 15..23 (24 still waits for its next frame).
    assert set(stored.tolist()) == set(range(15, 24))


def test_states_are_rebuilt_from_single_frames_across_the_wrap() -> None:
    memory = ReplayMemory(10, (27, 48))
    fill(memory, 23)  # wrapped more than twice
    batch = memory.sample(400, np.random.default_rng(1))
    cur = batch.obs[:, 0, 0, 0].numpy().astype(int)
    prev = batch.obs[:, 1, 0, 0].numpy().astype(int)
    nxt = batch.next_obs[:, 0, 0, 0].numpy().astype(int)
    nxt_prev = batch.next_obs[:, 1, 0, 0].numpy().astype(int)
    assert np.all(prev == cur - 1) and np.all(nxt == cur + 1) and np.all(nxt_prev == cur)
    assert np.all(batch.actions.numpy() == cur % 5)
    assert np.all(batch.rewards.numpy() == cur)
    assert cur.min() == 13  # the oldest: its previous frame (12) is still in the ring


def test_an_episode_start_repeats_its_first_frame() -> None:
    memory = ReplayMemory(50, (27, 48))
    fill(memory, 20, starts={7}, dones={6})
    batch = memory.sample(2000, np.random.default_rng(2))
    cur = batch.obs[:, 0, 0, 0].numpy()
    prev = batch.obs[:, 1, 0, 0].numpy()
    assert np.all(prev[cur == 7] == 7) and np.all(prev[cur == 0] == 0)
    assert np.all(prev[cur == 8] == 7)
    assert np.all(batch.dones.numpy()[cur == 6] == 1) and np.all(batch.dones.numpy()[cur != 6] == 0)


def test_profit_sharing_by_hand() -> None:
    """Eq. 4 with K = 5, β = 0.7: r(t−i) += 0.7^i · (−20)."""
    memory = ReplayMemory(100, (27, 48))
    for t in range(10):
        memory.add(frame(t), 0, 10.0, False, t == 0)
    memory.add(frame(10), 0, -20.0, True, False)
    memory.share_profit(-20.0, k=5, beta=0.7)
    expected = [10.0] * 5 + [10 - 20 * 0.7**i for i in (5, 4, 3, 2, 1)] + [-20.0]
    np.testing.assert_allclose(memory.rewards[:11], expected, rtol=1e-6)
    # by hand: 10 - 14 = -4.0, 10 - 9.8 = 0.2, 10 - 6.86 = 3.14, 10 - 4.802, 10 - 3.3614
    np.testing.assert_allclose(memory.rewards[5:10], [6.6386, 5.198, 3.14, 0.2, -4.0], atol=1e-5)


def test_profit_sharing_stops_at_the_episode_start() -> None:
    memory = ReplayMemory(100, (27, 48))
    for t in range(6):
        memory.add(frame(t), 0, 10.0, t == 2, t in (0, 3))  # episode 2 starts at t = 3
    memory.add(frame(6), 0, -20.0, True, False)
    memory.share_profit(-20.0, k=5, beta=0.7)
    np.testing.assert_allclose(
        memory.rewards[:7], [10, 10, 10, 10 - 20 * 0.7**3, 10 - 14 * 0.7, -4.0, -20], atol=1e-5
    )


def test_profit_sharing_on_an_episodes_first_step_changes_nothing_before() -> None:
    memory = ReplayMemory(100, (27, 48))
    memory.add(frame(0), 0, 10.0, False, True)
    memory.add(frame(1), 0, -20.0, True, True)
    memory.share_profit(-20.0, k=5, beta=0.7)
    assert memory.rewards[0] == 10.0


def test_profit_sharing_never_crosses_the_wrap() -> None:
    memory = ReplayMemory(4, (27, 48))
    for t in range(6):
        memory.add(frame(t), 0, 10.0, False, t == 0)
    memory.add(frame(6), 0, -20.0, True, False)  # stored: 3, 4, 5, 6
    memory.share_profit(-20.0, k=5, beta=0.7)
    by_t = {t: memory.rewards[t % 4] for t in range(3, 7)}
    assert by_t[3] == pytest.approx(10 - 20 * 0.7**3)
    assert by_t[5] == pytest.approx(-4.0)
    assert by_t[6] == -20.0  # slot 6 % 4 = 2 was not touched by i = 4, 5 (t = 2, 1 are gone)


def test_a_cut_transition_is_never_sampled() -> None:
    memory = ReplayMemory(20, (27, 48))
    fill(memory, 8)
    memory.cut()  # transition 7 has no next frame: the stage ended
    fill_from = 8
    for t in range(fill_from, 12):
        memory.add(frame(t), 0, 0.0, False, t == fill_from)
    cur = memory.sample(3000, np.random.default_rng(3)).obs[:, 0, 0, 0].numpy()
    assert 7 not in cur and set(cur.tolist()) == set(range(11)) - {7}


def test_state_dict_round_trips() -> None:
    a, b = ReplayMemory(10, (27, 48)), ReplayMemory(10, (27, 48))
    fill(a, 14)
    b.load_state_dict(a.state_dict())
    x, y = a.sample(8, np.random.default_rng(4)), b.sample(8, np.random.default_rng(4))
    for u, v in zip(x, y, strict=True):
        assert u.equal(v)


def test_samples_reuse_one_set_of_buffers() -> None:
    """The hot path allocates no batch: each sample overwrites the same tensors."""
    memory = ReplayMemory(50, (27, 48))
    fill(memory, 30)
    first = memory.sample(8, np.random.default_rng(0))
    pointers = [t.data_ptr() for t in first]
    second = memory.sample(8, np.random.default_rng(1))
    assert [t.data_ptr() for t in second] == pointers
    cur = second.obs[:, 0, 0, 0].numpy().astype(int)
    assert np.all(second.next_obs[:, 0, 0, 0].numpy() == cur + 1)

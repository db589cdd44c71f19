"""Learners updated together (one vmap) give the separate updates' results."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from mrbench.config import compose
from mrbench.learn.dqn import DQNAgent
from mrbench.learn.group import LearnerGroup, update_all
from mrbench.trial import loop as trial
from tests.conftest import tiny

# fp32: the exact reference, so together and one by one agree to rounding (bf16 convolutions
# under vmap round differently, ≈ 1e-4)
SMALL = [
    "agent.replay_capacity=200",
    "agent.batch_size=4",
    "agent.warmup=10",
    "agent.precision=fp32",
]
NO_GPU = not torch.cuda.is_available()
DEVICES = ["cpu", pytest.param("cuda", marks=pytest.mark.skipif(NO_GPU, reason="no CUDA"))]


def _learners(*overrides: str, device: str = "cpu") -> list[DQNAgent]:
    cfg = compose([*SMALL, *overrides, f"device={device}"])
    learners = []
    for k in range(3):
        torch.manual_seed(k)
        rng = np.random.default_rng(k)
        agent = DQNAgent.from_config(cfg, rng)
        rng = np.random.default_rng(10 + k)
        for t in range(30):
            frame = rng.integers(0, 256, (27, 48), dtype=np.uint8)
            agent.remember(frame, t % 5, float(rng.normal()), t % 9 == 8, t % 9 == 0)
        learners.append(agent)
    return learners


@pytest.mark.parametrize("device", DEVICES)
def test_together_equals_one_by_one(device: str) -> None:
    apart = _learners("agent.target_update=3", device=device)
    together = _learners("agent.target_update=3", device=device)
    group = LearnerGroup(together)
    for _ in range(4):  # past a target refresh (C = 3)
        expected = [a.update() for a in apart]
        got = update_all(together, group)
        np.testing.assert_allclose(got, expected, rtol=1e-4, atol=1e-6)
    for a, b in zip(apart, together, strict=True):
        assert a.updates == b.updates == 4
        for key, value in a.q.state_dict().items():
            torch.testing.assert_close(b.q.state_dict()[key], value, rtol=1e-4, atol=1e-6)
        for key, value in a.target.state_dict().items():
            torch.testing.assert_close(b.target.state_dict()[key], value, rtol=1e-4, atol=1e-6)
        # the checkpointed optimizer state is the group's (views of its slices)
        state_a, state_b = a.optimizer.state_dict(), b.optimizer.state_dict()
        for i, s in state_a["state"].items():
            torch.testing.assert_close(state_b["state"][i]["n"], s["n"], rtol=1e-4, atol=1e-9)


def test_bf16_together_is_one_by_one_up_to_bf16_rounding() -> None:
    apart, together = _learners("agent.precision=bf16"), _learners("agent.precision=bf16")
    group = LearnerGroup(together)
    assert group.bf16  # the group runs the online network's update in bf16 too
    for _ in range(3):
        expected = [a.update() for a in apart]
        np.testing.assert_allclose(update_all(together, group), expected, rtol=1e-2)


def test_a_group_needs_the_same_learners_and_two_of_them() -> None:
    learners = _learners()
    group = LearnerGroup(learners[:2])
    before = [a.updates for a in learners]
    update_all(learners, group)  # not the group's learners: one by one
    assert [a.updates for a in learners] == [b + 1 for b in before]
    with pytest.raises(ValueError, match="two or more"):
        LearnerGroup(learners[:1])


def test_a_trial_can_update_together_on_the_cpu() -> None:
    fp32 = "agent.precision=fp32"
    together = trial.run(tiny(fp32, "agent.update_together=true"))
    apart = trial.run(tiny(fp32, "agent.update_together=false"))
    assert all(learner.updates == 40 - 10 for learner in together.learners.values())
    losses = together.train.filter(like="loss_")
    assert list(losses.columns) == ["loss_slow", "loss_fast_1", "loss_fast_2"]
    assert losses.iloc[0].isna().all() and losses.iloc[1:].notna().all().all()  # warm-up first
    # the first window after the warm-up: the same losses up to rounding
    np.testing.assert_allclose(losses.iloc[1], apart.train.filter(like="loss_").iloc[1], rtol=1e-5)


def test_a_grouped_learners_checkpoint_holds_its_own_slice_only() -> None:
    import io

    from mrbench.store.runs import to_tensors

    learners = _learners()
    LearnerGroup(learners).update()
    alone = _learners()[0]
    alone.update()  # an optimizer state too
    sizes = []
    for agent in (learners[0], alone):
        buffer = io.BytesIO()
        torch.save(to_tensors(agent.state_dict()), buffer)
        sizes.append(len(buffer.getvalue()))
    assert sizes[0] == pytest.approx(sizes[1], rel=0.01)

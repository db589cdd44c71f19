"""The PettingZoo environment: API, seeding, both modes of §4.1."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from mrbench.config import ConfigError
from mrbench.env.multi_robot import make_env
from tests.conftest import NOISE_OFF


def _rollout(seed: int, steps: int = 150, mode: str = "train") -> list:
    env = make_env(mode=mode)
    actions = np.random.default_rng(123).integers(0, 5, size=(steps, 3))
    obs, infos = env.reset(seed=seed)
    trace = [(obs, infos)]
    for row in actions:
        if not env.agents:
            break
        trace.append(env.step(dict(zip(env.agents, row.tolist(), strict=True))))
    env.close()
    return trace


def _equal(a: object, b: object) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return np.array_equal(a, b)
    return a == b


@pytest.mark.parametrize("mode", ["train", "test"])
def test_parallel_api(mode: str) -> None:
    env = make_env(mode=mode)
    parallel_api_test(env, num_cycles=300)
    env.close()


def test_same_seed_same_rollout_other_seed_another() -> None:
    first, again, other = _rollout(7), _rollout(7), _rollout(8)
    assert _equal(first, again)
    assert not _equal(first, other)


def test_observation_is_current_and_previous_image() -> None:
    env = make_env(NOISE_OFF, agents=["fast_1"])
    obs, _ = env.reset(seed=0)
    assert obs["fast_1"].shape == (2, 27, 48) and obs["fast_1"].dtype == np.uint8
    assert np.array_equal(obs["fast_1"][0], obs["fast_1"][1])  # first frame repeats
    first = obs["fast_1"][0]
    obs, *_ = env.step({"fast_1": 0})
    assert np.array_equal(obs["fast_1"][1], first)
    env.close()


def test_infos_carry_pose_sensors_far_and_progress() -> None:
    env = make_env(NOISE_OFF, agents=["fast_1"])
    _, infos = env.reset(seed=0)
    info = infos["fast_1"]
    assert set(info) >= {"pose", "collision", "sensors", "far", "s"}
    assert len(info["sensors"]) == 8
    assert info["far"] and info["collision"] is None and info["s"] == 0.0
    for _ in range(3):
        _, rewards, _, _, infos = env.step({"fast_1": 0})
        assert rewards["fast_1"] == 15  # case A: far, straight high
    # Heading along the centre line within the ±3° jitter: progress 3 × 4.8 cm × cos(≤ 3°).
    assert infos["fast_1"]["s"] == pytest.approx(3 * 0.048, abs=3 * 0.048 * (1 - math.cos(0.06)))
    env.close()


def test_train_mode_collision_restarts_and_goes_on() -> None:
    env = make_env(NOISE_OFF, agents=["fast_1"])
    env.reset(seed=0)
    seen = None
    for _ in range(40):  # turning left on the spot-ish: reaches the outer wall
        obs, rewards, terms, truncs, infos = env.step({"fast_1": 4})
        if infos["fast_1"]["collision"]:
            seen = infos["fast_1"]["collision"]
            assert rewards["fast_1"] == -20  # case D
            assert np.array_equal(obs["fast_1"][0], obs["fast_1"][1])  # a new episode
            break
    assert seen == "wall"
    assert not terms["fast_1"] and not truncs["fast_1"] and env.agents == ["fast_1"]
    env.close()


def test_test_mode_ends_everyone_at_the_first_collision() -> None:
    env = make_env(NOISE_OFF, mode="test")
    env.reset(seed=0)
    for _ in range(60):
        _, _, terms, truncs, infos = env.step({a: 4 for a in env.agents})
        if any(terms.values()):
            break
    assert all(terms.values()) and not any(truncs.values())
    assert any(info["collision"] for info in infos.values())
    assert env.agents == []
    env.close()


def test_a_test_run_ends_where_the_robot_hit_without_a_restart() -> None:
    """In a test run the collision ends the run and the robot stays where its undone move
    left it (the trace's last pose), no backing up or turning. Fails if test runs restart."""
    env = make_env(NOISE_OFF, mode="test")
    env.reset(seed=0)
    for _ in range(60):
        before = {a: env.scene.poses[i].copy() for i, a in enumerate(env.agents)}
        _, _, terms, _, infos = env.step({a: 4 for a in env.agents})
        if any(terms.values()):
            break
    hit = [a for a, info in infos.items() if info["collision"]]
    assert hit
    for a in hit:
        np.testing.assert_array_equal(infos[a]["pose"], before[a])  # the move undone, no more
    env.close()


def test_test_mode_truncates_after_max_steps() -> None:
    env = make_env([*NOISE_OFF, "test.max_steps=4"], mode="test")
    env.reset(seed=0)
    for _ in range(4):
        _, _, terms, truncs, _ = env.step({a: 2 for a in env.agents})
    assert all(truncs.values()) and not any(terms.values()) and env.agents == []
    env.close()


def test_test_starts_are_the_fig5_points_with_jitter() -> None:
    env = make_env(mode="test")
    starts = env.arena.start_poses()
    _, infos = env.reset(seed=3)
    poses = np.array([infos[a]["pose"] for a in env.agents])
    nearest = np.argmin(np.linalg.norm(poses[:, None, :2] - starts[None, :, :2], axis=-1), axis=1)
    assert sorted(nearest) == [0, 1, 2]  # each robot at its own start point
    offset = poses - starts[nearest]
    assert np.all(np.abs(offset[:, :2]) <= 0.02) and np.all(np.abs(offset[:, 2]) <= math.radians(3))
    env.close()


def test_test_heading_turns_the_test_starts_only() -> None:
    """test.heading=counterclockwise: the same draws, each test start turned by 180°; a
    training reset still starts as in Fig. 5."""
    poses = {}
    for heading in ("clockwise", "counterclockwise"):
        for mode in ("test", "train"):
            env = make_env([f"test.heading={heading}"], mode=mode)
            _, infos = env.reset(seed=3)
            poses[heading, mode] = np.array([infos[a]["pose"] for a in env.agents])
            env.close()
    cw, ccw = poses["clockwise", "test"], poses["counterclockwise", "test"]
    np.testing.assert_array_equal(ccw[:, :2], cw[:, :2])
    turn = np.angle(np.exp(1j * (ccw[:, 2] - cw[:, 2])))  # wrapped to (−π, π]
    np.testing.assert_allclose(np.abs(turn), math.pi, atol=1e-6)
    np.testing.assert_array_equal(poses["counterclockwise", "train"], poses["clockwise", "train"])


def test_bad_mode_and_unknown_agent_are_refused() -> None:
    with pytest.raises(ConfigError, match="mode"):
        make_env(mode="eval")
    with pytest.raises(ConfigError, match=r"robots\.agents has slow, fast_1, fast_2"):
        make_env(agents=["fast_3"])


def test_the_learner_takes_the_frame_stack_the_env_gives_at_any_camera_size() -> None:
    import torch

    from mrbench.config import compose
    from mrbench.env.spaces import FRAMES
    from mrbench.learn.dqn import DQNAgent, Mode

    overrides = ["camera.width=64", "camera.height=36", "agent.replay_capacity=100"]
    env = make_env(overrides, mode="test")
    obs, _ = env.reset(seed=0)
    assert env.observation_space("slow").shape == (FRAMES, 36, 64) == obs["slow"].shape
    torch.manual_seed(0)
    agent = DQNAgent.from_config(compose(overrides), np.random.default_rng(0))
    assert agent.replay.frames.shape[1:] == (36, 64)
    assert 0 <= agent.act(obs["slow"], Mode.GREEDY) < env.action_space("slow").n
    env.close()


def test_wrong_actions_and_steps_out_of_an_episode_are_refused() -> None:
    """Integers in [0, 5) of any integer type are actions; -1, 5, 1.5, "0", True, a
    missing or an unknown agent are a ValueError naming the agent and value; a step before
    reset or after a test run ended is a RuntimeError saying to reset. Fails on
    `int(actions[a])` (it takes -1 as action 4 through indexing, 1.5 as 1 and "0" as 0,
    and ignores an unknown agent)."""
    env = make_env([*NOISE_OFF, "test.max_steps=1"], mode="test")
    with pytest.raises(RuntimeError, match=r"call reset\(\) first"):
        env.step({a: 2 for a in env.possible_agents})
    env.reset(seed=0)
    ok = {"slow": 0, "fast_1": np.int8(4), "fast_2": np.array(2, dtype=np.uint64)}
    for agent, bad in (("slow", -1), ("slow", 5), ("fast_1", 1.5), ("fast_2", "0"), ("slow", True)):
        with pytest.raises(ValueError, match=rf"actions\['{agent}'\]=.* an integer in \[0, 5\)"):
            env.step(ok | {agent: bad})
    with pytest.raises(ValueError, match="unknown agent 'fast_3'"):
        env.step(ok | {"fast_3": 0})
    with pytest.raises(ValueError, match="no action for 'fast_2'"):
        env.step({"slow": 0, "fast_1": 1})
    env.step(ok)  # the one step of test.max_steps=1: the run ends
    assert env.agents == []
    with pytest.raises(RuntimeError, match="no live agents"):
        env.step(ok)
    env.close()

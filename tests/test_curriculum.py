"""Curricula resolve to stages: who is present, who learns, for how long (§2.3, §4.2)."""

from __future__ import annotations

import pytest

from mrbench.config import ConfigError, compose
from mrbench.config.curriculum import stages

AGENTS = ["slow", "fast_1", "fast_2"]


def _plan(*overrides: str) -> list:
    cfg = compose(list(overrides))
    return stages(cfg.curriculum, list(cfg.robots.agents), cfg.train.steps)


def test_none_is_one_stage_of_all_robots_learning() -> None:
    (stage,) = _plan()
    assert stage.steps == 30_000
    assert stage.present == stage.learning == tuple(AGENTS) and stage.frozen == ()


def test_slow_first_is_the_papers_three_stages() -> None:
    alone, frozen, together = _plan("curriculum=slow_first")
    assert (alone.steps, alone.present, alone.learning) == (10_000, ("slow",), ("slow",))
    assert (frozen.steps, frozen.present) == (6_000, tuple(AGENTS))
    assert frozen.learning == ("fast_1", "fast_2") and frozen.frozen == ("slow",)
    assert together.steps == 24_000 and together.learning == tuple(AGENTS)
    # Both conditions get 30,000 steps with all three robots.
    assert frozen.steps + together.steps == 30_000


def test_the_rest_follows_train_steps() -> None:
    *_, last = _plan("curriculum=slow_first", "train.steps=8000")
    assert last.steps == 2_000


def test_a_curriculum_naming_missing_robots_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"curriculum\.stages\.0\.present: unknown robot 'slow'"):
        _plan("robots=equal", "curriculum=slow_first")


def test_learning_robots_must_be_present() -> None:
    with pytest.raises(
        ConfigError, match=r"curriculum\.stages\.0\.learning: unknown robot 'fast_1'"
    ):
        _plan("curriculum=slow_first", "curriculum.stages.0.learning=[fast_1]")


def test_too_few_steps_for_the_last_stage_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"curriculum\.stages\.2\.steps"):
        _plan("curriculum=slow_first", "train.steps=6000")


def test_the_variants_change_only_the_hand_over_or_stage_3s_epsilon() -> None:
    plain = _plan("curriculum=slow_first")
    assert _plan("curriculum=slow_first_best") == plain
    assert compose(["curriculum=slow_first_best"]).curriculum.hand_over == "best"
    assert compose(["curriculum=slow_first"]).curriculum.hand_over == "last"
    eps = _plan("curriculum=slow_first_eps")
    assert [s.restart_epsilon for s in eps] == [False, False, True]
    assert [(s.steps, s.present, s.learning) for s in eps] == [
        (s.steps, s.present, s.learning) for s in plain
    ]


def test_a_bad_hand_over_is_refused_with_the_allowed_values() -> None:
    with pytest.raises(ConfigError, match=r"curriculum\.hand_over='worst' .*last.*best"):
        compose(["curriculum.hand_over=worst"])

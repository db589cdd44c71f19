"""The typed config: one dataclass per section, each key's type, its allowed values (a
`Rule` in the field's metadata, which `check_rules` applies) and, for a key added after
trials were stored, the value older trials ran with (`PREDATES`). The values themselves
live in conf/; a key's checks that read other keys are in `config.checks`."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Final

from omegaconf import MISSING

from mrbench.config.curriculum import HAND_OVER
from mrbench.errors import ConfigError
from mrbench.sim.arena import HEADINGS
from mrbench.sim.rules import CONTACTS, ISLAND_PIXEL, RESTART_TURNS

DEVICES: Final = ("cpu", "cuda")
TOGETHER: Final = ("auto", "true", "false")  # agent.update_together; auto: on CUDA only
PRECISIONS: Final = ("auto", "fp32", "bf16")  # auto: mrbench/machine/__init__.py decides
ARENA_KINDS: Final = ("ring", "oval")
CAMERA_BACKENDS: Final = ("pybullet", "raycast")

# Keys the schema gained after trials were stored, and the value that keeps what those
# trials computed: the schema's default, and what `store.runs.upgrade` fills into an older
# trial's config so its folder still resumes and pools with newer trials.
PREDATES: Final[dict[str, Any]] = {
    "test.heading": HEADINGS[0],  # clockwise
    "robots.restart.turn": RESTART_TURNS[0],  # toward the road
    "robots.contact": CONTACTS[0],  # both robots charged
    "camera.pixels.island": ISLAND_PIXEL,  # 63
    "agent.network.cover_all": False,  # pooling with floor
    "curriculum.hand_over": HAND_OVER[0],  # the last network
    "curriculum.stages.restart_epsilon": False,  # each stage's; ε runs on
}


@dataclass(frozen=True)
class Rule:
    """What a key allows: `ok(value)`, and the words the refusal gives."""

    ok: Callable[[Any], bool]
    allowed: str


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


POSITIVE: Final = Rule(lambda v: v > 0 and math.isfinite(v), "must be > 0")
UNIT: Final = Rule(lambda v: 0 <= v < 1, "in [0, 1)")
PROBABILITY: Final = Rule(lambda v: 0 <= v <= 1, "a probability in [0, 1]")
PIXEL: Final = Rule(lambda v: 0 <= v <= 255, "in [0, 255]")


def at_least(low: float, allowed: str | None = None) -> Rule:
    return Rule(lambda v: v >= low, allowed or f">= {low}")


def one_of(options: tuple[str, ...], allowed: str | None = None) -> Rule:
    return Rule(lambda v: v in options, allowed or f"one of {options}")


COUNT: Final = at_least(1, "an integer >= 1")


def key(rule: Rule | None = None, default: Any = MISSING) -> Any:
    """A schema field: its default (MISSING: conf/ must give it) and its rule."""
    return field(default=default, metadata={"rule": rule} if rule else {})


@dataclass
class ArenaCfg:
    kind: str = key(one_of(ARENA_KINDS))
    outer_length: float = key(POSITIVE)
    outer_width: float = key(POSITIVE)
    island_length: float = key(POSITIVE)
    island_width: float = key(POSITIVE)
    wall_height: float = key(POSITIVE)
    wall_thickness: float = key(POSITIVE)
    origin: float = key()


@dataclass
class NoiseCfg:
    translation: float = key(at_least(0, ">= 0 (0 turns it off)"))
    rotation_deg: float = key(at_least(0, ">= 0 (0 turns it off)"))


@dataclass
class SensorsCfg:
    count: int = key(at_least(1))
    range: float = key(POSITIVE)


@dataclass
class RestartCfg:
    backup: float = key(at_least(0))
    rotate_deg: float = key()  # its range depends on `turn` (config.checks)
    turn: str = key(one_of(RESTART_TURNS), PREDATES["robots.restart.turn"])


@dataclass
class RobotsCfg:
    diameter: float = key(POSITIVE)
    height: float = key(POSITIVE)
    agents: dict[str, float] = field(default_factory=dict)
    actions: list[list[float]] = field(default_factory=list)
    noise: NoiseCfg = field(default_factory=NoiseCfg)
    sensors: SensorsCfg = field(default_factory=SensorsCfg)
    restart: RestartCfg = field(default_factory=RestartCfg)
    contact: str = key(one_of(CONTACTS), PREDATES["robots.contact"])


@dataclass
class ProfitSharingCfg:
    k: int = key(at_least(0, "an integer >= 0"))
    beta: float = key(UNIT)


@dataclass
class RewardCfg:
    far_distance: float = key(POSITIVE)
    far_by_action: list[float] = field(default_factory=list)
    collision: float = key()
    otherwise: float = key()
    profit_sharing: ProfitSharingCfg = field(default_factory=ProfitSharingCfg)


@dataclass
class CameraPixelsCfg:
    road: int = key(PIXEL)
    robot: int = key(PIXEL)
    other: int = key(PIXEL)
    island: int = key(PIXEL, PREDATES["camera.pixels.island"])  # `other` in the DQN's input


@dataclass
class CameraCfg:
    backend: str = key(one_of(CAMERA_BACKENDS, str(CAMERA_BACKENDS)))
    width: int = key(POSITIVE)
    height: int = key(POSITIVE)
    hfov_deg: float = key(Rule(lambda v: 0 < v < 180, "in (0, 180)"))
    mount_height: float = key(POSITIVE)
    mount_gap: float = key(Rule(lambda v: v > 0, "> 0 (outside the body)"))
    pitch_deg: float = key()
    near: float = key(POSITIVE)
    far: float = key(POSITIVE)
    pixels: CameraPixelsCfg = field(default_factory=CameraPixelsCfg)


@dataclass
class EpsilonCfg:
    start: float = key(PROBABILITY)
    end: float = key(PROBABILITY)
    steps: int = key(COUNT)


@dataclass
class OptimizerCfg:
    lr: float = key(POSITIVE)
    alpha: float = key(UNIT)
    momentum: float = key(at_least(0))
    eps: float = key(POSITIVE)


@dataclass
class NetworkCfg:
    filters: int = key(at_least(1))
    kernel: int = key(at_least(1))
    pool: int = key(at_least(1))
    hidden: int = key(at_least(1))
    cover_all: bool = key(None, PREDATES["agent.network.cover_all"])


@dataclass
class AgentCfg:
    gamma: float = key(UNIT)
    target_update: int = key(COUNT)
    batch_size: int = key(COUNT)
    replay_capacity: int = key(at_least(2))
    warmup: int = key(COUNT)
    precision: str = key(one_of(PRECISIONS))
    update_together: str = key()  # a YAML bool arrives as "True": config.checks reads it
    epsilon: EpsilonCfg = field(default_factory=EpsilonCfg)
    optimizer: OptimizerCfg = field(default_factory=OptimizerCfg)
    network: NetworkCfg = field(default_factory=NetworkCfg)


@dataclass
class StageCfg:
    name: str = MISSING
    steps: int | None = None
    present: list[str] | None = None
    learning: list[str] | None = None
    restart_epsilon: bool = PREDATES["curriculum.stages.restart_epsilon"]


@dataclass
class CurriculumCfg:
    name: str = MISSING
    scale: float = key(Rule(lambda v: _number(v) and v > 0, "a number > 0"))
    hand_over: str = key(one_of(HAND_OVER), PREDATES["curriculum.hand_over"])
    stages: list[StageCfg] = field(default_factory=list)  # config.curriculum resolves them


@dataclass
class TrainCfg:
    steps: int = key(COUNT)
    window: int = key(COUNT)
    eval_every: int = key(COUNT)
    eval_runs: int = key(COUNT)


@dataclass
class TestCfg:
    max_steps: int = key(at_least(1))
    jitter_xy: float = key(at_least(0))
    jitter_yaw_deg: float = key(at_least(0))
    heading: str = key(one_of(HEADINGS), PREDATES["test.heading"])


@dataclass
class RunCfg:
    experiment: str = key(
        Rule(lambda v: "/" not in v and v not in ("", ".", ".."), "a folder name")
    )
    dir: str = key(Rule(lambda v: str(v).strip() != "", "a folder (e.g. runs)"))
    checkpoint_every: int = key()  # a multiple of train.window (config.checks)
    fresh: bool = MISSING
    progress_every: float = MISSING
    record_every: int = key(at_least(0, ">= 0 (0: no recording)"))
    peak_every: int = key(at_least(0, ">= 0 (0: no samples)"))
    stop_at: int | None = MISSING  # null or a multiple of train.window (config.checks)
    other_code: bool = MISSING


SCHEMAS: Final[dict[str, type]] = {
    "arena": ArenaCfg,
    "robots": RobotsCfg,
    "reward": RewardCfg,
    "camera": CameraCfg,
    "agent": AgentCfg,
    "curriculum": CurriculumCfg,
    "train": TrainCfg,
    "test": TestCfg,
    "run": RunCfg,
}


def check_rules(schema: type, node: Any, prefix: str) -> None:
    """Apply every field's Rule in `schema` (and its sections) to the typed `node`."""
    for f in dataclasses.fields(schema):
        value = node[f.name]
        rule = f.metadata.get("rule")
        if rule is not None and not rule.ok(value):
            raise ConfigError(f"{prefix}.{f.name}={value!r} is not allowed: {rule.allowed}")
        inner = f.default_factory
        if isinstance(inner, type) and dataclasses.is_dataclass(inner):
            check_rules(inner, value, f"{prefix}.{f.name}")

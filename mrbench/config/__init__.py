"""Compose `conf/` with Hydra and check it against typed schemas, with one-line errors.

Every bad value is refused here, before a world is built or anything is written, with a
`ConfigError` that names the key, the value and what is allowed.
"""

from __future__ import annotations

import copy
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.errors import HydraException
from omegaconf import MISSING, DictConfig, OmegaConf, open_dict
from omegaconf.errors import OmegaConfBaseException

from mrbench.config.curriculum import HAND_OVER, stages
from mrbench.errors import ConfigError
from mrbench.sim.arena import HEADINGS, START_POINTS
from mrbench.sim.rules import CONTACTS, ISLAND_PIXEL, RESTART_TURNS

CONF_DIR: Final[Path] = Path(__file__).resolve().parent.parent / "conf"  # shipped in the wheel


# --- schemas: types and the set of allowed keys (the values live in conf/ only) --------


@dataclass
class ArenaCfg:
    kind: str = MISSING
    outer_length: float = MISSING
    outer_width: float = MISSING
    island_length: float = MISSING
    island_width: float = MISSING
    wall_height: float = MISSING
    wall_thickness: float = MISSING
    origin: float = MISSING


@dataclass
class NoiseCfg:
    translation: float = MISSING
    rotation_deg: float = MISSING


@dataclass
class SensorsCfg:
    count: int = MISSING
    range: float = MISSING


@dataclass
class RestartCfg:
    backup: float = MISSING
    rotate_deg: float = MISSING
    turn: str = RESTART_TURNS[0]  # trials stored before the key turned toward the road


@dataclass
class RobotsCfg:
    diameter: float = MISSING
    height: float = MISSING
    agents: dict[str, float] = field(default_factory=dict)
    actions: list[list[float]] = field(default_factory=list)
    noise: NoiseCfg = field(default_factory=NoiseCfg)
    sensors: SensorsCfg = field(default_factory=SensorsCfg)
    restart: RestartCfg = field(default_factory=RestartCfg)
    contact: str = CONTACTS[0]  # trials stored before the key charged both robots


@dataclass
class ProfitSharingCfg:
    k: int = MISSING
    beta: float = MISSING


@dataclass
class RewardCfg:
    far_distance: float = MISSING
    far_by_action: list[float] = field(default_factory=list)
    collision: float = MISSING
    otherwise: float = MISSING
    profit_sharing: ProfitSharingCfg = field(default_factory=ProfitSharingCfg)


@dataclass
class CameraPixelsCfg:
    road: int = MISSING
    robot: int = MISSING
    other: int = MISSING
    island: int = ISLAND_PIXEL  # the raw image's island walls; `other` in the DQN's input


@dataclass
class CameraCfg:
    backend: str = MISSING
    width: int = MISSING
    height: int = MISSING
    hfov_deg: float = MISSING
    mount_height: float = MISSING
    mount_gap: float = MISSING
    pitch_deg: float = MISSING
    near: float = MISSING
    far: float = MISSING
    pixels: CameraPixelsCfg = field(default_factory=CameraPixelsCfg)


@dataclass
class EpsilonCfg:
    start: float = MISSING
    end: float = MISSING
    steps: int = MISSING


@dataclass
class OptimizerCfg:
    lr: float = MISSING
    alpha: float = MISSING
    momentum: float = MISSING
    eps: float = MISSING


@dataclass
class NetworkCfg:
    filters: int = MISSING
    kernel: int = MISSING
    pool: int = MISSING
    hidden: int = MISSING
    cover_all: bool = False  # trials stored before the key pooled with floor


@dataclass
class AgentCfg:
    gamma: float = MISSING
    target_update: int = MISSING
    batch_size: int = MISSING
    replay_capacity: int = MISSING
    warmup: int = MISSING
    precision: str = MISSING
    update_together: str = MISSING
    epsilon: EpsilonCfg = field(default_factory=EpsilonCfg)
    optimizer: OptimizerCfg = field(default_factory=OptimizerCfg)
    network: NetworkCfg = field(default_factory=NetworkCfg)


@dataclass
class StageCfg:
    name: str = MISSING
    steps: int | None = None
    present: list[str] | None = None
    learning: list[str] | None = None
    restart_epsilon: bool = False


@dataclass
class CurriculumCfg:
    name: str = MISSING
    scale: float = MISSING
    hand_over: str = HAND_OVER[0]
    stages: list[StageCfg] = field(default_factory=list)


@dataclass
class TrainCfg:
    steps: int = MISSING
    window: int = MISSING
    eval_every: int = MISSING
    eval_runs: int = MISSING


@dataclass
class TestCfg:
    max_steps: int = MISSING
    jitter_xy: float = MISSING
    jitter_yaw_deg: float = MISSING
    heading: str = HEADINGS[0]  # trials stored before the key started clockwise


@dataclass
class RunCfg:
    experiment: str = MISSING
    dir: str = MISSING
    checkpoint_every: int = MISSING
    fresh: bool = MISSING
    progress_every: float = MISSING
    record_every: int = MISSING
    peak_every: int = MISSING
    stop_at: int | None = MISSING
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
DEVICES: Final = ("cpu", "cuda")
TOGETHER: Final = ("auto", "true", "false")  # agent.update_together; auto: on CUDA only
PRECISIONS: Final = ("auto", "fp32", "bf16")  # auto: mrbench/machine/__init__.py decides
ARENA_KINDS: Final = ("ring", "oval")
CAMERA_BACKENDS: Final = ("pybullet", "raycast")


# --- composition -----------------------------------------------------------------------


def search_dirs(overrides: list[str] | tuple[str, ...] = ()) -> list[Path]:
    """The config folders a composition reads: the package's, then each a user added with
    `hydra.searchpath=[DIR, file://DIR, …]` (what `mrbench run --config-dir DIR` becomes)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    dirs = [CONF_DIR]
    for item in overrides:
        if item.lstrip("+").partition("=")[0] != "hydra.searchpath":
            continue
        try:  # Hydra's own parser: a sweep's jobs escape the ':' of file://
            value = OverridesParser.create().parse_override(item.lstrip("+")).value()
        except HydraException:
            continue  # Hydra's compose refuses it with its own message
        for entry in value if isinstance(value, list) else [value]:
            entry = str(entry)
            if entry and not entry.startswith("pkg://"):  # a package's: Hydra finds those
                dirs.append(Path(entry.removeprefix("file://")).expanduser())
    return dirs


def group_options(group: str, dirs: list[Path] | None = None) -> list[str]:
    """The options a user may pick for a config group in `dirs` (the package's by default;
    files starting with `_` are parts)."""
    found = {
        p.stem
        for d in dirs or [CONF_DIR]
        for p in (d / group).glob("*.yaml")
        if not p.stem.startswith("_")
    }
    return sorted(found)


def groups_help() -> str:
    """`mrbench run --help`'s groups, one line each, without the `_` parts Hydra lists."""
    groups = sorted(p.name for p in CONF_DIR.iterdir() if p.is_dir() and p.name != "report")
    return "\n".join(f"{g}: {', '.join(group_options(g))}" for g in groups)


# ${pid:} makes two commands started in the same second use two Hydra output folders;
# ${mrbench_groups:} is the help's list of groups and their options.
OmegaConf.register_new_resolver(
    "pid", os.getpid, replace=True, use_cache=True
)  # workers: the cache travels with the config
OmegaConf.register_new_resolver("mrbench_groups", groups_help, replace=True)


def _check_group_choices(overrides: list[str]) -> None:
    dirs = search_dirs(overrides)
    for item in overrides:
        key, sep, value = item.lstrip("+~").partition("=")
        if not sep or "." in key or "/" in key or not any((d / key).is_dir() for d in dirs):
            continue
        allowed = group_options(key, dirs)
        if value not in allowed:
            raise ConfigError(f"{key}: unknown option {value!r}; allowed: {', '.join(allowed)}")


def compose(overrides: list[str] | None = None, hydra: bool = False) -> DictConfig:
    """Compose `conf/config.yaml` with Hydra's compose API, then validate it.

    `hydra=True` keeps Hydra's own node (launcher, sweeper, mode) in the result. Hydra reads
    and merges every YAML file at each call (≈ 0.17 s, most of a unit test's time), so
    each process keeps its last `COMPOSED` results without Hydra's node and hands out
    copies (≈ 5 ms); `conf/` is package data and does not change while a process runs.
    Hydra's node holds the working directory, so those are composed each time; their job
    part (the config without that node, as Hydra's compose API makes it) is kept.
    """
    key = tuple(overrides or [])
    if hydra:
        cfg = _compose(key, hydra=True)
        job = copy.deepcopy(cfg)
        with open_dict(job):
            del job["hydra"]  # what Hydra's compose API returns without its node
        _keep(key, job)  # `mrbench run` checks the job right after reading Hydra's mode
        return cfg
    return copy.deepcopy(_KEPT[key] if key in _KEPT else _keep(key, _compose(key, hydra=False)))


COMPOSED: Final[int] = 128  # configs a process keeps composed
_KEPT: dict[tuple[str, ...], DictConfig] = {}  # the validated configs, oldest first


def _keep(key: tuple[str, ...], cfg: DictConfig) -> DictConfig:
    """Keep `cfg` as the config of overrides `key`, forgetting the oldest past COMPOSED."""
    _KEPT.pop(key, None)
    _KEPT[key] = cfg
    while len(_KEPT) > COMPOSED:
        del _KEPT[next(iter(_KEPT))]
    return cfg


def _compose(overrides: tuple[str, ...], hydra: bool) -> DictConfig:
    _check_group_choices(list(overrides))
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
            cfg = hydra_compose(
                config_name="config", overrides=list(overrides), return_hydra_config=hydra
            )
    except (HydraException, OmegaConfBaseException) as err:
        raise ConfigError(_unknown_key(overrides, _first_line(err))) from None
    _check_dict_overrides(overrides, cfg)
    return validate(cfg)


def _unknown_key(overrides: tuple[str, ...], message: str) -> str:
    """Hydra's "Could not override 'a.b': Key 'b' is not in struct" with the keys `a` has."""
    found = re.match(r"Could not override '([\w.]+)': Key '\w+' is not in struct", message)
    if not found or "." not in found.group(1):
        return message
    key = found.group(1)
    parent = key.rsplit(".", 1)[0]
    rest = tuple(o for o in overrides if o.split("=", 1)[0].lstrip("+~") != key)
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
            node = OmegaConf.select(
                hydra_compose(config_name="config", overrides=list(rest)), parent
            )
    except (HydraException, OmegaConfBaseException):
        return message
    if not isinstance(node, DictConfig):
        return message
    return f"{key}: no such key; {parent} has: {', '.join(map(str, node.keys()))}"


def _check_dict_overrides(overrides: tuple[str, ...], cfg: DictConfig) -> None:
    """Hydra merges a dict value into the node it names (`robots.agents={}` changes
    nothing): refuse one that does not leave the node equal to it."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    try:
        parsed = OverridesParser.create().parse_overrides(list(overrides))
    except HydraException:
        return  # Hydra's compose has already accepted them; its own message stands
    for o in parsed:
        value = o.value() if not o.is_delete() and not o.is_sweep_override() else None
        if not isinstance(value, dict):
            continue
        key = o.key_or_group
        node = OmegaConf.select(cfg, key)
        now = OmegaConf.to_container(node) if isinstance(node, DictConfig) else node
        if now != value:
            raise ConfigError(
                f"{o.input_line}: Hydra merges a dict into {key} (it stays {now}); set its "
                f"entries one by one ({key}.NAME=VALUE) or delete one with ~{key}.NAME"
            )


def _first_line(err: BaseException | None) -> str:
    """Hydra nests its messages; join the first line of each cause into one line."""
    lines: list[str] = []
    while err is not None:
        text = [t.strip() for t in str(err).strip().splitlines() if t.strip()]
        line = text[0].rstrip(".") if text else type(err).__name__
        if line.endswith(":") and len(text) > 1:  # "… while composing config:" + the cause
            line = f"{line} {text[1]}"
        if line not in lines:
            lines.append(line)
        err = err.__cause__
    return ": ".join(lines)


# --- validation ------------------------------------------------------------------------


TOP_KEYS: Final = (*SCHEMAS, "seed", "device", "threads", "hydra")  # all a config may hold
SEED_LIMIT: Final[int] = 2**63  # numpy's SeedSequence wants >= 0; torch's seed, < 2**64


def validate(cfg: DictConfig) -> DictConfig:
    """Type-check each section against its schema and the world's geometry; return cfg."""
    unknown = [str(k) for k in cfg if k not in TOP_KEYS]
    if unknown:
        raise ConfigError(
            f"{unknown[0]}: not a config key (a typo, or `+` on a new key?); the config's "
            f"keys are {', '.join(TOP_KEYS[:-1])} and what they hold (`mrbench run --cfg job`)"
        )
    for name, schema in SCHEMAS.items():
        if name not in cfg:
            if name != "run":  # the run settings are not part of a stored trial's config
                raise ConfigError(f"{name}: missing (deleted with ~{name}?); it is required")
            continue
        try:
            typed = OmegaConf.merge(OmegaConf.structured(schema), cfg[name])
        except OmegaConfBaseException as err:
            key = f"{name}.{err.full_key}" if getattr(err, "full_key", None) else name
            raise ConfigError(f"{key}: {_first_line(err)}") from None
        missing = sorted(OmegaConf.missing_keys(typed))
        if missing:
            raise ConfigError(
                f"{name}.{missing[0]}: missing (deleted with ~{name}.{missing[0]}?); "
                "it needs a value"
            )
        with open_dict(cfg):
            cfg[name] = typed
    if "seed" not in cfg:
        raise ConfigError("seed: missing (deleted with ~seed?); an integer in [0, 2**63)")
    seed = cfg.seed
    _require(
        isinstance(seed, int) and not isinstance(seed, bool) and 0 <= seed < SEED_LIMIT,
        "seed",
        seed,
        "an integer in [0, 2**63)",
    )
    _check_arena(cfg.arena, cfg.robots.diameter)
    _check_robots(cfg.robots)
    _check_reward(cfg.reward, len(cfg.robots.actions))
    _check_camera(cfg.camera)
    if cfg.camera.backend == "raycast":  # its 2.5-D model: the camera below every top
        top = min(float(cfg.robots.height), float(cfg.arena.wall_height))
        _require(
            cfg.camera.mount_height < top,
            "camera.mount_height",
            cfg.camera.mount_height,
            f"< {top} (robots.height, arena.wall_height) with camera.backend=raycast; "
            "camera=pybullet renders any mount",
        )
    _check_test(cfg.test)
    _check_agent(cfg.agent)
    _check_train(cfg.train)
    _check_memory(cfg)
    if "run" in cfg:
        _check_run(cfg.run, int(cfg.train.window))
    _require(str(cfg.device).split(":")[0] in DEVICES, "device", cfg.device, f"one of {DEVICES}")
    if str(cfg.device).startswith("cuda"):
        drivers = ("/proc/driver/nvidia", "/dev/nvidiactl", "/dev/dxg")  # Linux, WSL2
        no_driver = not any(Path(d).exists() for d in drivers)
        if no_driver:  # no NVIDIA driver: refuse without loading torch (seconds)
            _require(False, "device", cfg.device, "cpu here (no NVIDIA driver on this machine)")
        import torch

        _require(
            torch.cuda.is_available(), "device", cfg.device, "cpu here (torch sees no CUDA device)"
        )
    threads = cfg.get("threads", 1)
    _require(isinstance(threads, int) and threads >= 1, "threads", threads, "an integer >= 1")
    scale = cfg.curriculum.scale
    _require(
        isinstance(scale, int | float) and scale > 0, "curriculum.scale", scale, "a number > 0"
    )
    hand_over = cfg.curriculum.hand_over
    _require(hand_over in HAND_OVER, "curriculum.hand_over", hand_over, f"one of {HAND_OVER}")
    stages(cfg.curriculum, list(cfg.robots.agents), int(cfg.train.steps))
    return cfg


def _require(ok: bool, key: str, value: Any, allowed: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={value!r} is not allowed: {allowed}")


def _positive(section: Any, prefix: str, *keys: str) -> None:
    for key in keys:
        value = section[key]
        _require(value > 0 and math.isfinite(value), f"{prefix}.{key}", value, "must be > 0")


def _check_arena(arena: Any, diameter: float) -> None:
    _require(arena.kind in ARENA_KINDS, "arena.kind", arena.kind, f"one of {ARENA_KINDS}")
    _positive(arena, "arena", "outer_length", "outer_width", "island_length", "island_width")
    _positive(arena, "arena", "wall_height", "wall_thickness")
    min_width = 2 * diameter
    for axis in ("length", "width"):
        outer, island = arena[f"outer_{axis}"], arena[f"island_{axis}"]
        _require(
            island < outer,
            f"arena.island_{axis}",
            island,
            f"the island must lie inside the outer wall: < arena.outer_{axis}={outer}",
        )
        corridor = (outer - island) / 2
        if outer - 2 * min_width <= 0:  # no island makes room: the robots are too big
            _require(
                corridor >= min_width - 1e-12,
                "robots.diameter",
                diameter,
                f"2 robot diameters must fit across the corridor ({corridor:.3f} m along "
                f"arena.outer_{axis}={outer}): <= {corridor / 2:.3f}",
            )
        _require(
            corridor >= min_width - 1e-12,
            f"arena.island_{axis}",
            island,
            f"the corridor ({corridor:.3f} m) must be at least 2 robot diameters "
            f"({min_width:.2f} m): <= {outer - 2 * min_width:.3f}, or "
            f"robots.diameter <= {corridor / 2:.3f}",
        )
    if arena.kind == "oval":
        straight = arena.outer_length - arena.outer_width
        _require(straight >= 0, "arena.outer_length", arena.outer_length, ">= arena.outer_width")
        island_straight = arena.island_length - arena.island_width
        _require(
            abs(island_straight - straight) < 1e-9,
            "arena.island_length",
            arena.island_length,
            f"an oval's stadiums are concentric: island_width + {straight:.3f} "
            f"= {arena.island_width + straight:.3f}",
        )


def _check_robots(robots: Any) -> None:
    _positive(robots, "robots", "diameter", "height")
    _require(
        1 <= len(robots.agents) <= START_POINTS,
        "robots.agents",
        dict(robots.agents),
        f"1 to {START_POINTS} agents (Fig. 5 has {START_POINTS} start points)",
    )
    for name, speed in robots.agents.items():
        _require(0 < speed <= 1, f"robots.agents.{name}", speed, "a speed factor in (0, 1]")
    _require(len(robots.actions) >= 1, "robots.actions", robots.actions, "at least one action")
    for i, action in enumerate(robots.actions):
        _require(len(action) == 3, f"robots.actions.{i}", list(action), "[forward, left, deg]")
    for key in ("translation", "rotation_deg"):
        value = robots.noise[key]
        _require(value >= 0, f"robots.noise.{key}", value, ">= 0 (0 turns it off)")
    _require(robots.sensors.count >= 1, "robots.sensors.count", robots.sensors.count, ">= 1")
    _positive(robots.sensors, "robots.sensors", "range")
    _require(robots.restart.backup >= 0, "robots.restart.backup", robots.restart.backup, ">= 0")
    turn = robots.restart.turn
    _require(turn in RESTART_TURNS, "robots.restart.turn", turn, f"one of {RESTART_TURNS}")
    rotate = robots.restart.rotate_deg
    low = 0 if turn == "road" else 1
    _require(
        low <= rotate <= 180,
        "robots.restart.rotate_deg",
        rotate,
        f"in [{low}, 180] degrees" + (" (the clockwise restart steps by it)" if low else ""),
    )
    _require(robots.contact in CONTACTS, "robots.contact", robots.contact, f"one of {CONTACTS}")


def _check_reward(reward: Any, n_actions: int) -> None:
    _require(
        len(reward.far_by_action) == n_actions,
        "reward.far_by_action",
        list(reward.far_by_action),
        f"one reward per action ({n_actions})",
    )
    _positive(reward, "reward", "far_distance")
    ps = reward.profit_sharing
    _require(ps.k >= 0, "reward.profit_sharing.k", ps.k, "an integer >= 0")
    _require(0 <= ps.beta < 1, "reward.profit_sharing.beta", ps.beta, "in [0, 1)")


def _check_camera(camera: Any) -> None:
    _require(
        camera.backend in CAMERA_BACKENDS, "camera.backend", camera.backend, str(CAMERA_BACKENDS)
    )
    _positive(camera, "camera", "width", "height", "mount_height", "near", "far")
    _require(0 < camera.hfov_deg < 180, "camera.hfov_deg", camera.hfov_deg, "in (0, 180)")
    _require(camera.mount_gap > 0, "camera.mount_gap", camera.mount_gap, "> 0 (outside the body)")
    for key in ("road", "robot", "other", "island"):
        value = camera.pixels[key]
        _require(0 <= value <= 255, f"camera.pixels.{key}", value, "in [0, 255]")
    px = camera.pixels
    _require(
        px.island not in (px.road, px.robot, px.other),
        "camera.pixels.island",
        px.island,
        f"a value other than road, robot and other ({px.road}, {px.robot}, {px.other})",
    )


def _check_test(test: Any) -> None:
    _require(test.max_steps >= 1, "test.max_steps", test.max_steps, ">= 1")
    _require(test.jitter_xy >= 0, "test.jitter_xy", test.jitter_xy, ">= 0")
    _require(test.jitter_yaw_deg >= 0, "test.jitter_yaw_deg", test.jitter_yaw_deg, ">= 0")
    _require(test.heading in HEADINGS, "test.heading", test.heading, f"one of {HEADINGS}")


def _check_agent(agent: Any) -> None:
    _require(0 <= agent.gamma < 1, "agent.gamma", agent.gamma, "in [0, 1)")
    for key in ("target_update", "batch_size", "replay_capacity"):
        _require(agent[key] >= 1, f"agent.{key}", agent[key], "an integer >= 1")
    _require(agent.replay_capacity >= 2, "agent.replay_capacity", agent.replay_capacity, ">= 2")
    _require(
        agent.replay_capacity >= agent.batch_size,
        "agent.replay_capacity",
        agent.replay_capacity,
        f">= agent.batch_size={agent.batch_size} (a batch is drawn from it)",
    )
    _require(agent.warmup >= 1, "agent.warmup", agent.warmup, "an integer >= 1")
    _require(
        agent.precision in PRECISIONS, "agent.precision", agent.precision, f"one of {PRECISIONS}"
    )
    agent.update_together = str(agent.update_together).lower()  # a YAML bool arrives "True"
    _require(
        agent.update_together in TOGETHER,
        "agent.update_together",
        agent.update_together,
        f"one of {TOGETHER}",
    )
    eps = agent.epsilon
    for key in ("start", "end"):
        _require(0 <= eps[key] <= 1, f"agent.epsilon.{key}", eps[key], "a probability in [0, 1]")
    _require(eps.steps >= 1, "agent.epsilon.steps", eps.steps, "an integer >= 1")
    opt = agent.optimizer
    _positive(opt, "agent.optimizer", "lr", "eps")
    _require(0 <= opt.alpha < 1, "agent.optimizer.alpha", opt.alpha, "in [0, 1)")
    _require(opt.momentum >= 0, "agent.optimizer.momentum", opt.momentum, ">= 0")
    for key in ("filters", "kernel", "pool", "hidden"):
        _require(agent.network[key] >= 1, f"agent.network.{key}", agent.network[key], ">= 1")


def _check_train(train: Any) -> None:
    for key in ("steps", "window", "eval_every", "eval_runs"):
        _require(train[key] >= 1, f"train.{key}", train[key], "an integer >= 1")


def _check_memory(cfg: Any) -> None:
    """Refuse sizes whose arrays cannot fit in this machine's memory: a replay memory per
    robot (a frame and a few bytes per transition) and the step schedules (8 bytes a step)."""
    pages = os.sysconf("SC_PHYS_PAGES") if hasattr(os, "sysconf") else -1
    if pages <= 0:
        return
    memory = pages * os.sysconf("SC_PAGE_SIZE")
    frame = int(cfg.camera.width) * int(cfg.camera.height)
    replay = (frame + 16) * int(cfg.agent.replay_capacity) * len(cfg.robots.agents)
    steps = 16 * int(cfg.train.steps)
    for key, value, need in (
        ("agent.replay_capacity", cfg.agent.replay_capacity, replay),
        ("train.steps", cfg.train.steps, steps),
    ):
        _require(
            need < memory,
            key,
            value,
            f"a size that fits in memory (it needs ≈ {need / 2**30:,.0f} GiB, "
            f"this machine has {memory / 2**30:,.0f} GiB)",
        )


def _check_run(run: Any, window: int) -> None:
    _require(str(run.dir).strip() != "", "run.dir", run.dir, "a folder (e.g. runs)")
    every = run.checkpoint_every
    _require(
        every >= 1 and every % window == 0,
        "run.checkpoint_every",
        every,
        f"a positive multiple of train.window={window}",
    )
    stop = run.stop_at
    _require(
        stop is None or (isinstance(stop, int) and stop >= 1 and stop % window == 0),
        "run.stop_at",
        stop,
        f"null (run to the end) or a positive multiple of train.window={window}",
    )
    _require(run.record_every >= 0, "run.record_every", run.record_every, ">= 0 (0: no recording)")
    _require(run.peak_every >= 0, "run.peak_every", run.peak_every, ">= 0 (0: no samples)")
    _require(
        "/" not in run.experiment and run.experiment not in ("", ".", ".."),
        "run.experiment",
        run.experiment,
        "a folder name",
    )

"""A composed config checked whole: each section typed by its schema and its keys' rules
(`config.schema`), then what one key allows given others (the corridor's width given the
robots' diameter, a checkpoint given the window, a replay memory given this machine's)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Final

from omegaconf import DictConfig, OmegaConf, open_dict
from omegaconf.errors import OmegaConfBaseException

from mrbench.config.curriculum import stages
from mrbench.config.schema import DEVICES, SCHEMAS, TOGETHER, check_rules
from mrbench.errors import ConfigError
from mrbench.sim.arena import START_POINTS

TOP_KEYS: Final = (*SCHEMAS, "seed", "device", "threads", "hydra")  # all a config may hold
SEED_LIMIT: Final[int] = 2**63  # numpy's SeedSequence wants >= 0; torch's seed, < 2**64


def first_line(err: BaseException | None) -> str:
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


def check_seed(seed: Any) -> None:
    """The one key a sweep's jobs differ in (`compose` copies a config for another seed)."""
    require(
        isinstance(seed, int) and not isinstance(seed, bool) and 0 <= seed < SEED_LIMIT,
        "seed",
        seed,
        "an integer in [0, 2**63)",
    )


def validate(cfg: DictConfig) -> DictConfig:
    """Type-check each section against its schema and its rules, then the keys that
    depend on others; return cfg."""
    unknown = [str(k) for k in cfg if k not in TOP_KEYS]
    if unknown:
        raise ConfigError(
            f"{unknown[0]}: not a config key (a typo, or `+` on a new key?); the config's "
            f"keys are {', '.join(TOP_KEYS[:-1])} and what they hold (`mrbench run --cfg job`)"
        )
    if "seed" not in cfg:
        raise ConfigError("seed: missing (deleted with ~seed?); an integer in [0, 2**63)")
    check_seed(cfg.seed)
    for name, schema in SCHEMAS.items():
        if name not in cfg:
            if name != "run":  # the run settings are not part of a stored trial's config
                raise ConfigError(f"{name}: missing (deleted with ~{name}?); it is required")
            continue
        try:
            typed = OmegaConf.merge(OmegaConf.structured(schema), cfg[name])
        except OmegaConfBaseException as err:
            key = f"{name}.{err.full_key}" if getattr(err, "full_key", None) else name
            raise ConfigError(f"{key}: {first_line(err)}") from None
        missing = sorted(OmegaConf.missing_keys(typed))
        if missing:
            raise ConfigError(
                f"{name}.{missing[0]}: missing (deleted with ~{name}.{missing[0]}?); "
                "it needs a value"
            )
        with open_dict(cfg):
            cfg[name] = typed
    for name, schema in SCHEMAS.items():
        if name in cfg:
            check_rules(schema, cfg[name], name)
    _check_arena(cfg.arena, cfg.robots.diameter)
    _check_robots(cfg.robots)
    _check_reward(cfg.reward, len(cfg.robots.actions))
    _check_camera(cfg.camera, cfg)
    _check_agent(cfg.agent)
    _check_memory(cfg)
    if "run" in cfg:
        _check_run(cfg.run, int(cfg.train.window))
    _check_device(str(cfg.device))
    threads = cfg.get("threads", 1)
    require(isinstance(threads, int) and threads >= 1, "threads", threads, "an integer >= 1")
    stages(cfg.curriculum, list(cfg.robots.agents), int(cfg.train.steps))
    return cfg


def require(ok: bool, key: str, value: Any, allowed: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={value!r} is not allowed: {allowed}")


def _check_arena(arena: Any, diameter: float) -> None:
    min_width = 2 * diameter
    for axis in ("length", "width"):
        outer, island = arena[f"outer_{axis}"], arena[f"island_{axis}"]
        require(
            island < outer,
            f"arena.island_{axis}",
            island,
            f"the island must lie inside the outer wall: < arena.outer_{axis}={outer}",
        )
        corridor = (outer - island) / 2
        if outer - 2 * min_width <= 0:  # no island makes room: the robots are too big
            require(
                corridor >= min_width - 1e-12,
                "robots.diameter",
                diameter,
                f"2 robot diameters must fit across the corridor ({corridor:.3f} m along "
                f"arena.outer_{axis}={outer}): <= {corridor / 2:.3f}",
            )
        require(
            corridor >= min_width - 1e-12,
            f"arena.island_{axis}",
            island,
            f"the corridor ({corridor:.3f} m) must be at least 2 robot diameters "
            f"({min_width:.2f} m): <= {outer - 2 * min_width:.3f}, or "
            f"robots.diameter <= {corridor / 2:.3f}",
        )
    if arena.kind == "oval":
        straight = arena.outer_length - arena.outer_width
        require(straight >= 0, "arena.outer_length", arena.outer_length, ">= arena.outer_width")
        island_straight = arena.island_length - arena.island_width
        require(
            abs(island_straight - straight) < 1e-9,
            "arena.island_length",
            arena.island_length,
            f"an oval's stadiums are concentric: island_width + {straight:.3f} "
            f"= {arena.island_width + straight:.3f}",
        )


def _check_robots(robots: Any) -> None:
    require(
        1 <= len(robots.agents) <= START_POINTS,
        "robots.agents",
        dict(robots.agents),
        f"1 to {START_POINTS} agents (Fig. 5 has {START_POINTS} start points)",
    )
    for name, speed in robots.agents.items():
        require(0 < speed <= 1, f"robots.agents.{name}", speed, "a speed factor in (0, 1]")
    require(len(robots.actions) >= 1, "robots.actions", robots.actions, "at least one action")
    for i, action in enumerate(robots.actions):
        require(len(action) == 3, f"robots.actions.{i}", list(action), "[forward, left, deg]")
    turn, rotate = robots.restart.turn, robots.restart.rotate_deg
    low = 0 if turn == "road" else 1
    require(
        low <= rotate <= 180,
        "robots.restart.rotate_deg",
        rotate,
        f"in [{low}, 180] degrees" + (" (the clockwise restart steps by it)" if low else ""),
    )


def _check_reward(reward: Any, n_actions: int) -> None:
    require(
        len(reward.far_by_action) == n_actions,
        "reward.far_by_action",
        list(reward.far_by_action),
        f"one reward per action ({n_actions})",
    )


def _check_camera(camera: Any, cfg: Any) -> None:
    px = camera.pixels
    require(
        px.island not in (px.road, px.robot, px.other),
        "camera.pixels.island",
        px.island,
        f"a value other than road, robot and other ({px.road}, {px.robot}, {px.other})",
    )
    if camera.backend == "raycast":  # its 2.5-D model: the camera below every top
        top = min(float(cfg.robots.height), float(cfg.arena.wall_height))
        require(
            camera.mount_height < top,
            "camera.mount_height",
            camera.mount_height,
            f"< {top} (robots.height, arena.wall_height) with camera.backend=raycast; "
            "camera=pybullet renders any mount",
        )


def _check_agent(agent: Any) -> None:
    require(
        agent.replay_capacity >= agent.batch_size,
        "agent.replay_capacity",
        agent.replay_capacity,
        f">= agent.batch_size={agent.batch_size} (a batch is drawn from it)",
    )
    agent.update_together = str(agent.update_together).lower()  # a YAML bool arrives "True"
    require(
        agent.update_together in TOGETHER,
        "agent.update_together",
        agent.update_together,
        f"one of {TOGETHER}",
    )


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
        require(
            need < memory,
            key,
            value,
            f"a size that fits in memory (it needs ≈ {need / 2**30:,.0f} GiB, "
            f"this machine has {memory / 2**30:,.0f} GiB)",
        )


def _check_run(run: Any, window: int) -> None:
    every = run.checkpoint_every
    require(
        every >= 1 and every % window == 0,
        "run.checkpoint_every",
        every,
        f"a positive multiple of train.window={window}",
    )
    stop = run.stop_at
    require(
        stop is None or (isinstance(stop, int) and stop >= 1 and stop % window == 0),
        "run.stop_at",
        stop,
        f"null (run to the end) or a positive multiple of train.window={window}",
    )


def _check_device(device: str) -> None:
    require(device.split(":")[0] in DEVICES, "device", device, f"one of {DEVICES}")
    if not device.startswith("cuda"):
        return
    drivers = ("/proc/driver/nvidia", "/dev/nvidiactl", "/dev/dxg")  # Linux, WSL2
    if not any(Path(d).exists() for d in drivers):  # refuse without loading torch (seconds)
        require(False, "device", device, "cpu here (no NVIDIA driver on this machine)")
    import torch

    require(torch.cuda.is_available(), "device", device, "cpu here (torch sees no CUDA device)")

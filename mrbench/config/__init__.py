"""The config in one place: `conf/` composed with Hydra here, typed and ranged by
`schema`, checked whole by `checks`, the curriculum resolved into stages by `curriculum`.

Every bad value is refused before a world is built or anything is written, with a
`ConfigError` that names the key, the value and what is allowed.
"""

from __future__ import annotations

import copy
import os
import re
from pathlib import Path
from typing import Final

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf, open_dict
from omegaconf.errors import OmegaConfBaseException

from mrbench.config.checks import check_seed, first_line, validate
from mrbench.config.schema import CAMERA_BACKENDS, PREDATES, SCHEMAS, TestCfg
from mrbench.errors import ConfigError

__all__ = [
    "CAMERA_BACKENDS",
    "CONF_DIR",
    "PREDATES",
    "SCHEMAS",
    "ConfigError",
    "TestCfg",
    "compose",
    "group_options",
    "validate",
]

CONF_DIR: Final[Path] = Path(__file__).resolve().parent.parent / "conf"  # shipped in the wheel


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
    part (the config without that node, as Hydra's compose API makes it) is kept. A sweep's
    jobs differ in `seed=N` alone: one kept for another seed is copied with this seed set.
    """
    key = tuple(overrides or [])
    if hydra:
        cfg = _compose(key, hydra=True)
        job = copy.deepcopy(cfg)
        with open_dict(job):
            del job["hydra"]  # what Hydra's compose API returns without its node
        _keep(key, job)  # `mrbench run` checks the job right after reading Hydra's mode
        return cfg
    if key not in _KEPT:
        _keep(key, _reseeded(key) or _compose(key, hydra=False))
    return copy.deepcopy(_KEPT[key])


COMPOSED: Final[int] = 128  # configs a process keeps composed
_KEPT: dict[tuple[str, ...], DictConfig] = {}  # the validated configs, oldest first


def _keep(key: tuple[str, ...], cfg: DictConfig) -> DictConfig:
    """Keep `cfg` as the config of overrides `key`, forgetting the oldest past COMPOSED."""
    _KEPT.pop(key, None)
    _KEPT[key] = cfg
    while len(_KEPT) > COMPOSED:
        del _KEPT[next(iter(_KEPT))]
    return cfg


SEED: Final = re.compile(r"seed=(0|[1-9][0-9]*)")  # a plain `seed=N`, as Hydra reads an int


def _reseeded(key: tuple[str, ...]) -> DictConfig | None:
    """The config of overrides `key` from a kept one whose overrides differ only in the value
    of `key`'s one `seed=N`, at the same place: what Hydra composes, as that override sets
    the top-level `seed` and nothing else (an interpolation of it reads the new value).
    None where none is kept (a copy, ≈ 10 ms, instead of ≈ 0.3 s for Hydra's compose and
    the checks)."""
    at = [i for i, item in enumerate(key) if item.lstrip("+~").partition("=")[0] == "seed"]
    given = SEED.fullmatch(key[at[0]]) if len(at) == 1 else None
    if given is None:
        return None
    i = at[0]
    for other, cfg in reversed(_KEPT.items()):
        rest = len(other) == len(key) and other[:i] == key[:i] and other[i + 1 :] == key[i + 1 :]
        if rest and SEED.fullmatch(other[i]):
            found = copy.deepcopy(cfg)
            found.seed = int(given.group(1))
            check_seed(found.seed)  # the rest was checked with the config it came from
            return found
    return None


def _compose(overrides: tuple[str, ...], hydra: bool) -> DictConfig:
    _check_group_choices(list(overrides))
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
            cfg = hydra_compose(
                config_name="config", overrides=list(overrides), return_hydra_config=hydra
            )
    except (HydraException, OmegaConfBaseException) as err:
        raise ConfigError(_unknown_key(overrides, first_line(err))) from None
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

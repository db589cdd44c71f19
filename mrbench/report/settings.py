"""The report's choices, read from `conf/report/paper.yaml` (thresholds, windows, labels),
with a user's `mrbench report --set KEY=VALUE` on top."""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from mrbench.config import CONF_DIR
from mrbench.errors import ConfigError

_OVERRIDES: list[tuple[str, ...]] = [()]  # the active `--set` items (one slot: module state)


@dataclass(frozen=True)
class ReportSettings:
    target_steps: float
    final_evals: int
    late_part: int
    alpha: float
    power: float
    paper_experiments: list[str]
    paper_seeds: int
    paper_conditions: list[str]
    labels: dict[str, str]
    colours: dict[str, str]

    def late(self, n: int) -> int:
        """How many of n evaluations are late: the last 1/late_part (at least one)."""
        return max(1, n // self.late_part)


def configure(overrides: list[str] | tuple[str, ...] = ()) -> ReportSettings:
    """Use `overrides` (KEY=VALUE, dotted into labels and colours) for every later
    `settings()`; a ConfigError naming the key for one the settings do not have."""
    keys = {f.name for f in dataclasses.fields(ReportSettings)}
    for item in overrides:
        key, sep, _ = item.partition("=")
        if not sep:
            raise ConfigError(f"--set {item}: no '='; KEY=VALUE with KEY one of {sorted(keys)}")
        if key.split(".")[0] not in keys:
            raise ConfigError(
                f"--set {item}: not a report setting; KEY=VALUE with KEY one of {sorted(keys)}"
            )
    chosen = _settings(tuple(overrides))  # refused here leaves the settings as they were
    _OVERRIDES[0] = tuple(overrides)
    return chosen


def settings() -> ReportSettings:
    return _settings(_OVERRIDES[0])


@functools.cache
def _settings(overrides: tuple[str, ...]) -> ReportSettings:
    base = OmegaConf.load(CONF_DIR / "report" / "paper.yaml")
    try:
        data = OmegaConf.to_container(
            OmegaConf.merge(base, OmegaConf.from_dotlist(list(overrides)))
        )
    except OmegaConfBaseException as err:
        raise ConfigError(f"--set: {str(err).splitlines()[0]}") from None
    assert isinstance(data, dict)
    typed = ReportSettings(**data)  # type: ignore[arg-type]
    for field in dataclasses.fields(ReportSettings):
        value = getattr(typed, field.name)
        kind = {"float": (int, float), "int": (int,), "str": (str,)}.get(str(field.type))
        if kind and (not isinstance(value, kind) or isinstance(value, bool)):
            raise ConfigError(f"--set {field.name}={value!r}: {field.type} expected")
    for key, ok, allowed in (
        ("final_evals", typed.final_evals >= 1, ">= 1"),
        ("late_part", typed.late_part >= 1, ">= 1"),
        ("paper_seeds", typed.paper_seeds >= 1, ">= 1"),
        (
            "paper_experiments",
            isinstance(typed.paper_experiments, list) and len(typed.paper_experiments) >= 1,
            "a list of one or more experiment names, e.g. [curriculum]",
        ),
        (
            "paper_conditions",
            isinstance(typed.paper_conditions, list)
            and len(typed.paper_conditions) == 2
            and all(isinstance(c, str) and c for c in typed.paper_conditions),
            "two curriculum names, without curriculum first, e.g. [none, slow_first]",
        ),
        ("labels", isinstance(typed.labels, dict), "a mapping, e.g. {none: without curriculum}"),
        ("colours", isinstance(typed.colours, dict), "a mapping, e.g. {none: C0}"),
        ("alpha", 0 < typed.alpha < 1, "in (0, 1)"),
        ("power", 0 < typed.power < 1, "in (0, 1)"),
    ):
        if not ok:
            raise ConfigError(f"--set {key}={getattr(typed, key)!r} is not allowed: {allowed}")
    return typed

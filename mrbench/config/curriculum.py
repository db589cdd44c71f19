"""Curricula as lists of stages (§2.3, §4.2): who is in the arena, who learns, for how long."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Final

from mrbench.errors import ConfigError

# curriculum.hand_over: the network a robot acts with when a stage freezes it, its last
# (the default, as the paper experiment's trials ran) or its best-evaluated one
HAND_OVER: Final = ("last", "best")


@dataclass(frozen=True)
class Stage:
    name: str
    steps: int
    present: tuple[str, ...]  # robots in the arena
    learning: tuple[str, ...]  # robots that learn; the other present ones are frozen
    restart_epsilon: bool = False  # its learning robots' ε schedules start again from `start`

    @property
    def frozen(self) -> tuple[str, ...]:
        return tuple(a for a in self.present if a not in self.learning)


def stages(curriculum: Any, agents: list[str], total_steps: int) -> list[Stage]:
    """Resolve `cfg.curriculum` against the robots config and `train.steps`.

    `present: null` means every robot, `learning: null` every robot present. A stage's
    `steps: null` (last stage only) is what remains of `total_steps`, counting only the
    stages where every robot is present, so with and without curriculum both have
    `total_steps` steps with all robots. `curriculum.scale` multiplies the fixed lengths.
    """
    raw = list(curriculum.stages)
    if not raw:
        raise ConfigError("curriculum.stages=[] is not allowed: at least one stage")
    out: list[Stage] = []
    full_steps = 0
    for k, stage in enumerate(raw):
        key = f"curriculum.stages.{k}"
        present = _names(stage.get("present"), agents, f"{key}.present", agents)
        learning = _names(stage.get("learning"), present, f"{key}.learning", agents)
        steps = stage.get("steps")
        if steps is None:
            if k != len(raw) - 1:
                raise ConfigError(
                    f"{key}.steps=None is not allowed: only the last stage may be null"
                )
            steps = total_steps - full_steps
        elif isinstance(steps, int):
            steps = round(steps * float(curriculum.get("scale", 1.0)))
        if not isinstance(steps, int) or steps <= 0:
            raise ConfigError(
                f"{key}.steps={steps!r} is not allowed: a positive integer "
                "(is train.steps large enough?)"
            )
        restart = stage.get("restart_epsilon", False)
        if not isinstance(restart, bool):
            raise ConfigError(f"{key}.restart_epsilon={restart!r} is not allowed: true or false")
        if set(present) == set(agents):
            full_steps += steps
        name = str(stage.get("name", f"stage_{k}"))
        out.append(Stage(name, steps, present, learning, restart))
    return out


def _names(
    value: Any, default: list[str] | tuple[str, ...], key: str, agents: list[str]
) -> tuple[str, ...]:
    if value is None:
        return tuple(default)
    names = tuple(str(v) for v in value)
    for name in names:
        if name not in default:
            where = (
                "robots.agents" if list(default) == list(agents) else "the stage's present robots"
            )
            raise ConfigError(f"{key}: unknown robot {name!r}; {where}: {', '.join(default)}")
    if not names and key.endswith("present"):
        raise ConfigError(f"{key}=[] is not allowed: at least one robot")
    return names

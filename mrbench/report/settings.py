"""The report's choices, read from `conf/report/paper.yaml` (thresholds, windows, labels)."""

from __future__ import annotations

import functools
from dataclasses import dataclass

from omegaconf import OmegaConf

from mrbench.config import CONF_DIR


@dataclass(frozen=True)
class ReportSettings:
    target_steps: float
    final_evals: int
    late_part: int
    alpha: float
    power: float
    paper_experiment: str
    paper_seeds: int
    paper_conditions: list[str]
    labels: dict[str, str]
    colours: dict[str, str]

    def late(self, n: int) -> int:
        """How many of n evaluations are late: the last 1/late_part (at least one)."""
        return max(1, n // self.late_part)


@functools.cache
def settings() -> ReportSettings:
    data = OmegaConf.to_container(OmegaConf.load(CONF_DIR / "report" / "paper.yaml"))
    assert isinstance(data, dict)
    return ReportSettings(**data)  # type: ignore[arg-type]

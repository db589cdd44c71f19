"""What a user sees while trials run: a progress line per trial, and a table at the end.

Progress lines go to stderr only when it is a terminal, one line at a time, so several
trial processes printing at once stay readable. The table comes from the results that
each trial appends to its sweep's `mrbench_results.jsonl` (read by a Hydra callback).
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path
from typing import Any, Final

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

RESULTS: Final = "mrbench_results.jsonl"
EXIT_CODES: Final = {"failed": 1, "refused": 2, "busy": 3, "interrupted": 130}


# An environment step's cost in updates, for the ETA only (bench: ≈ 4.5 against ≈ 42 ms).
STEP_WEIGHT: Final[float] = 0.1
# Evaluations to come are priced at the mean of this many last ones: test runs lengthen as
# the robots learn. Replayed on the 20 archived trials' eval.csv (an evaluation's cost taken
# as its test-run steps), the evaluations left were underestimated by a median 53 % at the
# mean of all so far, 23 % at the mean of the last 3 (10th–90th percentile −76 … +9 %).
RECENT_EVALS: Final[int] = 3


class Progress:
    """Prints `[name] steps/total, steps/s, ETA` every `every` seconds, one plain line each
    (no carriage return), on a terminal and in a log file or a cluster's job output alike.

    The ETA is not a plain step rate: the warm-up and the solo stage are cheap, later steps
    carry up to one update per robot. It divides the work left (updates to come, from the
    trial's `updates` schedule, plus STEP_WEIGHT per step) by the work rate so far, and adds
    the evaluations to come at the mean time the last RECENT_EVALS evaluations took."""

    def __init__(
        self,
        name: str,
        total: int,
        every: float,
        done: int = 0,
        updates: Any = None,
        evaluations: list[int] | None = None,
        note: str = "",
    ) -> None:
        self.name, self.total, self.every = name, total, every
        self.enabled = every > 0
        self.start, self.start_steps = time.monotonic(), done
        self.last = self.start
        self.timing = False  # the clock starts at the first step, after the world is built
        self.updates = updates  # (total + 1,) cumulative updates, or None: a plain rate
        self.evaluations = sorted(evaluations or [])
        self.eval_times: list[float] = []  # each evaluation's seconds
        self.step_time = self.start
        self.note = note  # printed once, before the first progress line

    def evaluated(self) -> None:
        """An evaluation just ended: the time since the last step was spent on it."""
        now = time.monotonic()
        if self.timing:
            self.eval_times.append(now - self.step_time)

    def _work(self, steps: int) -> float:
        """Work done by `steps`, in updates; without a schedule, in steps."""
        if self.updates is None:
            return float(steps)
        return float(self.updates[steps]) + STEP_WEIGHT * steps

    def eta(self, steps: int, now: float) -> float:
        """Seconds left: the work to come at the rate so far, and the evaluations to come."""
        busy = max(now - self.start - sum(self.eval_times), 1e-9)
        rate = (self._work(steps) - self._work(self.start_steps)) / busy
        if rate <= 0:
            return float("inf")
        left = (self._work(self.total) - self._work(steps)) / rate
        if self.eval_times:
            recent = self.eval_times[-RECENT_EVALS:]
            to_come = sum(1 for s in self.evaluations if s > steps)
            left += to_come * sum(recent) / len(recent)
        return left

    def update(self, steps: int) -> None:
        if not self.enabled:
            return
        now = self.step_time = time.monotonic()
        if not self.timing:
            self.start = self.last = now
            self.start_steps, self.timing = steps, True
            if self.note:
                print(f"[{self.name}] {self.note}", file=sys.stderr, flush=True)
            return
        if now - self.last < self.every and steps < self.total:
            return
        self.last = now
        rate = (steps - self.start_steps) / max(now - self.start, 1e-9)
        eta = self.eta(steps, now)
        print(
            f"[{self.name}] {steps:,}/{self.total:,} steps ({100 * steps / self.total:.0f}%) "
            f"{rate:.1f} steps/s ETA {_duration(eta)}",
            file=sys.stderr,
            flush=True,
        )


def _duration(seconds: float) -> str:
    if seconds == float("inf"):
        return "?"
    minutes, secs = divmod(int(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}h{minutes:02d}m" if hours else f"{minutes}m{secs:02d}s"


def append_result(folder: Path, result: dict[str, Any]) -> None:
    """One JSON line per trial; O_APPEND keeps concurrent writers' lines whole."""
    folder.mkdir(parents=True, exist_ok=True)
    line = (json.dumps(result, sort_keys=True) + "\n").encode()
    fd = os.open(folder / RESULTS, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    try:
        os.write(fd, line)
    finally:
        os.close(fd)


def table(results: list[dict[str, Any]]) -> str:
    """trial, status, final mean test-run steps, collisions in the last window, wall time."""
    header = ("trial", "status", "final test steps", "last-window collisions", "wall time")
    rows = [
        (
            r["trial"],
            r["status"],
            "-" if r.get("final_test_steps") is None else f"{r['final_test_steps']:.1f}",
            "-" if r.get("last_collisions") is None else str(r["last_collisions"]),
            "-" if r.get("wall_s") is None else _duration(r["wall_s"]),
        )
        for r in sorted(results, key=lambda r: r["trial"])
    ]
    errors = [f"  {r['trial']}: {r['error']}" for r in results if r.get("error")]
    return "\n".join([format_table(header, rows, rule=True), *errors])


# A first column wider than this (a condition named by many overrides) is keyed: its
# entries become #1, #2, … in the table, spelled out one per line below it, so no row runs
# past a terminal's width.
NAME_WIDTH: Final[int] = 60


def format_table(header: tuple[str, ...], rows: list[tuple], rule: bool = False) -> str:
    """Left-aligned columns two spaces apart; `rule` draws a line under the header."""
    legend: list[str] = []
    if any(len(str(row[0])) > NAME_WIDTH for row in rows):
        keys = [f"#{k}" for k in range(1, len(rows) + 1)]
        legend = [f"{key}  {row[0]}" for key, row in zip(keys, rows, strict=True)]
        rows = [(key, *row[1:]) for key, row in zip(keys, rows, strict=True)]
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows, strict=True)]
    lines = [
        "  ".join(str(x).ljust(w) for x, w in zip(line, widths, strict=True)).rstrip()
        for line in [header, *rows]
    ]
    if rule:
        lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join([*lines, *legend])


class SweepSummary(Callback):
    """Hydra callback: after a run or a sweep, print the table; exit 1 if a trial failed."""

    def on_run_end(self, config: DictConfig, **kwargs: Any) -> None:
        self._report(Path(config.hydra.run.dir))

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        self._report(Path(config.hydra.sweep.dir))

    @staticmethod
    def _report(folder: Path) -> None:
        path = folder / RESULTS
        if not path.exists():
            return
        results = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
        print(table(results), flush=True)
        code = max((EXIT_CODES.get(r["status"], 0) for r in results), default=0)
        if code:
            sys.exit(code)

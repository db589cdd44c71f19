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


class Progress:
    """Prints `[name] steps/total, steps/s, ETA` every `every` seconds on a terminal."""

    def __init__(self, name: str, total: int, every: float, done: int = 0) -> None:
        self.name, self.total, self.every = name, total, every
        self.enabled = every > 0 and sys.stderr.isatty()
        self.start, self.start_steps = time.monotonic(), done
        self.last = self.start
        self.timing = False  # the clock starts at the first step, after the world is built

    def update(self, steps: int) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if not self.timing:
            self.start = self.last = now
            self.start_steps, self.timing = steps, True
            return
        if now - self.last < self.every and steps < self.total:
            return
        self.last = now
        rate = (steps - self.start_steps) / max(now - self.start, 1e-9)
        eta = (self.total - steps) / rate if rate > 0 else float("inf")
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


def format_table(header: tuple[str, ...], rows: list[tuple], rule: bool = False) -> str:
    """Left-aligned columns two spaces apart; `rule` draws a line under the header."""
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows, strict=True)]
    lines = [
        "  ".join(str(x).ljust(w) for x, w in zip(line, widths, strict=True)).rstrip()
        for line in [header, *rows]
    ]
    if rule:
        lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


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

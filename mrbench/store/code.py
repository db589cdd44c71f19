"""Which code trains a trial: identified by what it is, so a resume cannot mix two programs
in one trial in silence.

`code` is a hash of the package's own source files (`mrbench/**/*.py` and its configs),
the same in a checkout and an installed package; `commit` and `dirty` say where it came
from, `dirty` looking only at the package's files (an output left in the repository's root
is not a change of code).
"""

from __future__ import annotations

import hashlib
import json
import subprocess
from functools import cache
from pathlib import Path
from typing import Any, Final

PACKAGE: Final = Path(__file__).resolve().parents[1]  # mrbench/
SOURCES: Final = (".py", ".yaml")
STAMP: Final = "BUILD_COMMIT"  # setup.py writes it into a built package


class CodeMismatch(ValueError):
    """A trial would resume with code other than the code that trained it."""


@cache
def code_hash() -> str:
    """sha256 over the package's source files, by relative path and content."""
    digest = hashlib.sha256()
    for path in sorted(p for p in PACKAGE.rglob("*") if p.suffix in SOURCES and p.is_file()):
        if "__pycache__" in path.parts:
            continue
        digest.update(path.relative_to(PACKAGE).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def _git(*args: str) -> str:
    try:
        out = subprocess.run(["git", *args], cwd=PACKAGE.parent, capture_output=True, text=True)
    except OSError:  # no git on this machine
        return ""
    return out.stdout.strip() if out.returncode == 0 else ""


def identity() -> dict[str, Any]:
    """{"commit", "dirty", "code"[, "from": "build"]} of the code that runs now: the
    checkout's commit, or for an installed package the one stamped into it at build time;
    commit None for neither."""
    stamp = PACKAGE / STAMP
    if stamp.is_file():
        try:
            built = json.loads(stamp.read_text())
        except (OSError, ValueError):
            built = {}
        return {
            "commit": built.get("commit"),
            "dirty": built.get("dirty"),
            "from": "build",
            "code": code_hash(),
        }
    commit = _git("rev-parse", "HEAD")
    changed = _git("status", "--porcelain", "--untracked-files=all", "--", PACKAGE.name)
    return {
        "commit": commit or None,
        "dirty": bool(changed) if commit else None,
        "code": code_hash(),
    }


def _name(git: dict[str, Any] | None) -> str:
    git = git or {}
    commit = str(git.get("commit") or "no commit")[:7]
    dirty = " with changes" if git.get("dirty") else ""
    code = f", code {str(git['code'])[:12]}" if git.get("code") else ""
    return f"{commit}{dirty}{code}"


def same_code(before: dict[str, Any] | None, now: dict[str, Any]) -> bool:
    """Whether `before` (a meta.json's `git`) is the code of `now`: by the source hash where
    both have it; for a trial from before the hash, by a clean commit."""
    before = before or {}
    if before.get("code") and now.get("code"):
        return before["code"] == now["code"]
    return (
        before.get("commit") is not None
        and before.get("commit") == now.get("commit")
        and not before.get("dirty")
        and not now.get("dirty")
    )


def resume_segments(
    meta: dict[str, Any], now: dict[str, Any], step: int, allow: bool, where: str
) -> list[dict[str, Any]] | None:
    """Resuming the trial of `meta` at `step` with the code `now`: None where nothing
    changed (or nothing was trained yet), else the trial's code segments with this one
    added; a `CodeMismatch` naming both unless `allow` (run.other_code=true)."""
    segments = meta.get("segments")
    if not step or same_code(meta.get("git"), now):
        return None
    if not allow:
        raise CodeMismatch(
            f"{where} was trained up to step {step:,} by {_name(meta.get('git'))}; this is "
            f"{_name(now)}: resume it with that code, add run.other_code=true to go on and "
            "record both in meta.json, or run.fresh=true to start it over"
        )
    segments = list(segments or [{"from_step": 0, "git": meta.get("git")}])
    return [*segments, {"from_step": step, "git": now}]

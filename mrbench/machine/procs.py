"""This machine's processes, read from Linux's /proc (elsewhere none is found): whether one
is alive, and which children of a process would take a signal."""

from __future__ import annotations

import contextlib
from pathlib import Path


def children(parent: int, signum: int, but: int | None = None) -> list[int]:
    """The living child processes of `parent` (other than `but`) that do not ignore
    `signum` (Linux's /proc; none found elsewhere): the resource trackers of joblib and
    multiprocessing ignore SIGTERM, and so does a worker that has stopped."""
    found = []
    for proc in Path("/proc").glob("[0-9]*"):
        with contextlib.suppress(OSError, IndexError, ValueError):
            state, ppid = stat(proc)[:2]
            if ppid != str(parent) or proc.name == str(but) or state == "Z":
                continue
            status = (proc / "status").read_text()
            ignored = int(status.split("SigIgn:")[1].split()[0], 16)
            if not ignored >> (signum - 1) & 1:
                found.append(int(proc.name))
    return found


def alive(pid: int) -> bool:
    """Running, not a zombie waiting to be reaped."""
    try:
        return stat(Path(f"/proc/{pid}"))[0] != "Z"
    except (OSError, IndexError):
        return False


def stat(proc: Path) -> list[str]:
    """/proc/PID/stat's fields after "(comm)": state, parent's pid, …"""
    return (proc / "stat").read_text().rsplit(")", 1)[1].split()

"""Keep finished trials in the repository: each complete trial's small files (tables, traces,
`mrbench retest` results) and its final networks (`checkpoints/final.pt`, so a clone can
`mrbench retest` it), copied into a folder laid out as runs/
(<experiment>/<condition>/seed=<k>/), so `mrbench report` reads it exactly as it reads a
run store. Resumable checkpoints and recordings stay behind (tens of MBs each).

The archive only ever adds or overwrites the files it copies: it deletes nothing, so a
file that lives only in the archive (a retest table, a note) stays, and is named.
"""

from __future__ import annotations

from pathlib import Path
from typing import Final

from mrbench.errors import ConfigError
from mrbench.store.runs import RETEST_DIR, TRACES, atomic_write, complete, trial_folders

FILES: Final = ("config.yaml", "overrides.yaml", "meta.json", "train.csv", "eval.csv")
NETWORKS: Final = "checkpoints/final.pt"  # the final networks (`mrbench retest`)
FOLDERS: Final = (TRACES, RETEST_DIR)


def manifest(src: Path) -> list[str]:
    """The files of a trial folder the archive copies, relative to it."""
    names = [f for f in (*FILES, NETWORKS) if (src / f).is_file()]
    for folder in FOLDERS:
        names += sorted(str(p.relative_to(src)) for p in (src / folder).rglob("*") if p.is_file())
    return names


def _overlap(a: Path, b: Path) -> bool:
    a, b = a.resolve(), b.resolve()
    return a == b or a in b.parents or b in a.parents


def archive(runs_dir: Path, dest: Path, replace: bool = False) -> list[tuple[str, str]]:
    """Copy every complete trial under runs_dir into dest; returns (trial, what happened).
    A trial already archived with other contents is refused unless `replace`."""
    if not runs_dir.is_dir():
        raise ConfigError(f"RUNS_DIR {runs_dir}: no such folder")
    if dest.exists() and not dest.is_dir():
        raise ConfigError(f"DEST {dest}: a file, not a folder")
    if _overlap(runs_dir, dest):
        raise ConfigError(
            f"DEST {dest}: the same folder as RUNS_DIR {runs_dir} or one inside the other; "
            "archive into a folder of its own (e.g. results)"
        )
    folders = trial_folders(runs_dir)
    done = [f for f in folders if complete(f)]
    if not done:
        raise ConfigError(f"RUNS_DIR {runs_dir}: no complete trial to archive")
    # the archive's layout is <experiment>/<condition>/seed=<k>: the last three parts
    name = {f: Path(*f.parts[-3:]) for f in folders}
    plan: dict[Path, tuple[list[str], list[str]]] = {}  # src → (to copy, differing)
    for src in done:
        dst = dest / name[src]
        new, differ = [], []
        for rel in manifest(src):
            data = (src / rel).read_bytes()
            if not (dst / rel).is_file():
                new.append(rel)
            elif (dst / rel).read_bytes() != data:
                differ.append(rel)
        plan[src] = (new + differ, differ)
    clashes = [f"{name[s]} ({', '.join(d)})" for s, (_, d) in plan.items() if d]
    if clashes and not replace:
        raise ConfigError(
            f"DEST {dest}: {'; '.join(clashes)} already archived with other contents; "
            "add --replace to overwrite those files"
        )
    rows = []
    for src, (copy, differ) in plan.items():
        dst = dest / name[src]
        existed = dst.is_dir()
        for rel in copy:
            atomic_write(dst / rel, (src / rel).read_bytes())
        extra = sorted(
            str(p.relative_to(dst))
            for p in dst.rglob("*")
            if p.is_file() and str(p.relative_to(dst)) not in manifest(src)
        )
        what = (
            "unchanged"
            if not copy
            else "archived"
            if not existed
            else (
                f"updated {len(copy)} file{'s' if len(copy) != 1 else ''}"
                + (f" (replaced {', '.join(differ)})" if differ else "")
            )
        )
        if extra:
            what += f"; kept {len(extra)} only in the archive: {', '.join(extra)}"
        rows.append((str(name[src]), what))
    return rows + [(str(name[f]), "not complete, left out") for f in folders if f not in plan]

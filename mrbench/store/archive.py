"""Keep finished trials in the repository: each complete trial's small files (tables, traces,
`mrbench retest` results), copied into a folder laid out as runs/
(<experiment>/<condition>/seed=<k>/), so `mrbench report` reads it exactly as it reads a
run store. Checkpoints and recordings stay behind (MBs each)."""

from __future__ import annotations

import filecmp
import shutil
from pathlib import Path
from typing import Final

from mrbench.errors import ConfigError
from mrbench.store.runs import RETEST_DIR, TRACES, atomic_write, complete, trial_folders

FILES: Final = ("config.yaml", "overrides.yaml", "meta.json", "train.csv", "eval.csv")
FOLDERS: Final = (TRACES, RETEST_DIR)


def _same(src: Path, dst: Path) -> bool:
    """Whether the archived copy dst already holds exactly src's small files."""
    names = [*FILES, *(str(p.relative_to(src)) for d in FOLDERS for p in (src / d).rglob("*"))]
    return all((dst / n).is_file() and filecmp.cmp(src / n, dst / n, False) for n in names)


def archive(runs_dir: Path, dest: Path, replace: bool = False) -> list[tuple[str, str]]:
    """Copy every complete trial under runs_dir into dest; returns (trial, what happened).
    A trial already archived with other contents is refused unless `replace`."""
    if not runs_dir.is_dir():
        raise ConfigError(f"RUNS_DIR {runs_dir}: no such folder")
    folders = trial_folders(runs_dir)
    done = [f for f in folders if complete(f)]
    if not done:
        raise ConfigError(f"RUNS_DIR {runs_dir}: no complete trial to archive")
    # the archive's layout is <experiment>/<condition>/seed=<k>: the last three parts
    name = {f: Path(*f.parts[-3:]) for f in folders}
    same = {f: (dest / name[f]).exists() and _same(f, dest / name[f]) for f in done}
    clashes = [str(name[f]) for f in done if (dest / name[f]).exists() and not same[f]]
    if clashes and not replace:
        raise ConfigError(
            f"DEST {dest}: {', '.join(clashes)} already archived with other contents; "
            "add --replace to overwrite"
        )
    for src in (f for f in done if not same[f]):
        dst = dest / name[src]
        if dst.exists():
            shutil.rmtree(dst)
        for file in FILES:
            if (src / file).is_file():
                atomic_write(dst / file, (src / file).read_bytes())
        for folder in FOLDERS:
            if (src / folder).is_dir():
                shutil.copytree(src / folder, dst / folder)
    out = [(str(name[f]), "unchanged" if same[f] else "archived") for f in done]
    return out + [(str(name[f]), "not complete, left out") for f in folders if f not in same]

"""Which code trained a trial: a resume with other code is refused, or recorded when asked."""

from __future__ import annotations

import json
from pathlib import Path

from mrbench.config import compose
from mrbench.store import code
from mrbench.store.runs import TrialFolder
from tests.conftest import TINY

NOW = {"commit": "b" * 40, "dirty": False, "code": "2" * 64}
BEFORE = {"commit": "a" * 40, "dirty": False, "code": "1" * 64}


def test_the_code_is_named_by_its_files_not_by_outputs_beside_it() -> None:
    """An untracked output in the repository's root (the README's `run.mp4`) does not make
    the code dirty, nor change its hash. Fails with `git status --porcelain` over the
    whole checkout."""
    before = code.identity()
    output = code.PACKAGE.parent / "test-code-output.mp4"
    output.write_bytes(b"not code")
    try:
        after = code.identity()
    finally:
        output.unlink()
    assert after == before
    assert len(before["code"]) == 64


def test_same_code_by_hash_else_by_a_clean_commit() -> None:
    assert code.same_code(NOW, dict(NOW))
    assert not code.same_code(BEFORE, NOW)
    # the same commit, other files: the hash decides
    assert not code.same_code(BEFORE | {"commit": NOW["commit"]}, NOW)
    old = {"commit": NOW["commit"], "dirty": False}  # a trial from before the hash
    assert code.same_code(old, NOW) and not code.same_code(old | {"dirty": True}, NOW)
    assert not code.same_code({"commit": None}, NOW | {"commit": None})
    assert code.resume_segments({"git": BEFORE}, NOW, 0, False, "x") is None  # nothing trained


def test_a_resume_with_other_code_is_refused_or_recorded(tmp_path: Path) -> None:
    """A tiny trial stopped at step 20, its meta.json saying another program trained it:
    the resume is refused, naming both and the key; with run.other_code=true it runs to the
    end and meta.json keeps both segments. Fails if the resume overwrites `git` in silence
    (the old code's record is lost)."""
    from mrbench.run.job import execute

    def run(*more: str) -> dict:
        return execute(compose([*TINY, f"run.dir={tmp_path}", *more]), [])

    first = run("run.stop_at=20")
    folder = TrialFolder(Path(first["trial"]))
    meta = json.loads((folder.path / "meta.json").read_text())
    (folder.path / "meta.json").write_text(json.dumps(meta | {"git": BEFORE}))
    refused = run()
    assert refused["status"] == "refused"
    assert "trained up to step 20 by aaaaaaa, code 111111111111; this is " in refused["error"]
    assert "run.other_code=true" in refused["error"]
    assert folder.meta()["git"] == BEFORE and folder.meta()["status"] == "stopped"
    done = run("run.other_code=true")
    assert done["status"] == "complete", done
    segments = folder.meta()["segments"]
    assert [s["from_step"] for s in segments] == [0, 20]
    assert segments[0]["git"] == BEFORE and segments[1]["git"] == code.identity()
    from mrbench.report.summary import _commit  # the report's "where the trials ran"

    assert _commit(folder.meta()).startswith("**2 versions of the code**: aaaaaaa from step 0, ")

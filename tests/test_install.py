"""The package as a cluster node installs it: every import declared, conf/ in the wheel, and
(slow) a wheel installed without extras into a fresh venv runs a trial and a report."""

from __future__ import annotations

import ast
import json
import re
import subprocess
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "mrbench"


def _name(requirement: str) -> str:
    return re.split(r"[<>=!~;\[ ]", requirement, maxsplit=1)[0].lower().replace("_", "-")


def imported_modules() -> set[str]:
    """The top-level modules that mrbench's source imports (lazy imports included)."""
    found = set()
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                found.add(node.module.split(".")[0])
    return found - set(sys.stdlib_module_names) - {"mrbench", "__future__"}


def test_every_third_party_import_is_a_declared_dependency() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    declared = {_name(r) for r in project["dependencies"]}
    owners = metadata.packages_distributions()
    missing = {}
    for module in sorted(imported_modules()):
        dists = {d.lower().replace("_", "-") for d in owners.get(module, [module])}
        if not dists & declared:
            missing[module] = sorted(dists)
    assert not missing, f"imported but not in [project.dependencies]: {missing}"
    assert {"torch", "pybullet", "rerun", "cv2", "pettingzoo"} <= imported_modules()


def test_the_configs_and_py_typed_are_package_data() -> None:
    setuptools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    patterns = setuptools["package-data"]["mrbench"]
    shipped = {p for pattern in patterns for p in PACKAGE.glob(pattern)}
    assert PACKAGE / "py.typed" in shipped
    assert set(PACKAGE.glob("conf/**/*.yaml")) <= shipped
    assert PACKAGE / "conf" / "experiment" / "curriculum.yaml" in shipped


@pytest.mark.slow
def test_a_wheel_without_extras_runs_a_trial_and_a_report_outside_the_clone(
    tmp_path: Path,
) -> None:
    wheels = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", wheels, ROOT],
        check=True,
        capture_output=True,
    )
    (wheel,) = wheels.glob("mrbench-*.whl")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", venv], check=True)
    pip = subprocess.run(
        [venv / "bin" / "pip", "install", "-q", wheel], capture_output=True, text=True
    )
    assert pip.returncode == 0, pip.stderr[-2000:]
    work = tmp_path / "elsewhere"
    work.mkdir()
    mrbench = str(venv / "bin" / "mrbench")
    tiny = [
        "train.steps=20",
        "train.window=10",
        "train.eval_every=10",
        "train.eval_runs=1",
        "test.max_steps=10",
        "agent.warmup=5",
        "agent.replay_capacity=50",
        "agent.batch_size=4",
        "run.checkpoint_every=10",
        "run.experiment=w",
    ]
    run = subprocess.run(
        [mrbench, "run", *tiny], cwd=work, capture_output=True, text=True, check=False
    )
    assert run.returncode == 0, run.stderr[-2000:]
    assert len(list((work / "runs" / "w").glob("*/seed=0/eval.csv"))) == 1
    # the installed package records the commit it was built from, not null
    (meta,) = (work / "runs" / "w").glob("*/seed=0/meta.json")
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    assert json.loads(meta.read_text())["git"]["commit"] == head.stdout.strip()
    report = subprocess.run(
        [mrbench, "report", "runs", "--out", "reports"], cwd=work, capture_output=True, text=True
    )
    assert report.returncode == 0, report.stderr[-2000:]
    assert (work / "reports" / "w" / "summary.md").is_file()


def test_the_report_and_the_recorder_do_not_load_the_simulator() -> None:
    code = (
        "import sys, mrbench.report.summary, mrbench.report.figures, mrbench.view.record, "
        "mrbench.store.archive, mrbench.view.video; "
        "print(sorted(m for m in ('pybullet', 'mrbench.env.multi_robot', 'mrbench.sim.scene') "
        "if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_a_built_package_carries_the_commit_it_was_built_from(tmp_path: Path) -> None:
    """setup.py stamps mrbench/BUILD_COMMIT; the checkout itself holds none (it is ignored)."""
    import zipfile

    pip = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q"]
    done = subprocess.run(
        [*pip, "-w", str(tmp_path), str(ROOT)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    (wheel,) = tmp_path.glob("mrbench-*.whl")
    stamp = json.loads(zipfile.ZipFile(wheel).read("mrbench/BUILD_COMMIT"))
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    assert stamp["commit"] == head.stdout.strip()
    assert not (ROOT / "mrbench" / "BUILD_COMMIT").exists()

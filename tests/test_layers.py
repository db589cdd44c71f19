"""The package's layers: every import points down `LAYERS`, and there is no import cycle,
hidden or not (imports inside functions count)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import mrbench

ROOT = Path(mrbench.__file__).parent

# The package's layers, lowest first: a module imports only from its own layer or below.
# Each entry is a top-level module or folder of mrbench/ (docs/usage.md's code map).
LAYERS: list[set[str]] = [
    {"errors", "machine"},  # the machine: CPU, matmul peak, processes
    {"sim"},  # the pybullet world, its camera and arena
    {"config"},  # the typed config and the curriculum's stages
    {"env"},  # the PettingZoo environment
    {"learn"},  # one robot's DQN
    {"trial"},  # one trial's loop, evaluation, metrics
    {"store"},  # run folders: tables, checkpoints, meta.json, archives
    {"view"},  # recordings, pictures, videos
    {"report"},  # reports over trials
    {"run", "retest"},  # the run and retest commands
    {"bench"},  # the benchmark, which runs trials and projects experiments
    {"cli"},  # the typer app
]


def _module(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """mrbench module → the mrbench modules it imports anywhere in its source."""
    modules = {_module(p): p for p in ROOT.rglob("*.py")}
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [f"{node.module}.{a.name}" for a in node.names] + [node.module]
            for target in targets:
                if target in modules and target != name and target != "mrbench":
                    graph[name].add(target)
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as the list of its modules, or None (depth-first search)."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return [*path[path.index(nxt) :], nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        state[node] = 2
        path.pop()
        return None

    for start in sorted(graph):
        if start not in state and (cycle := visit(start)):
            return cycle
    return None


def layer(module: str) -> int:
    """The index in LAYERS of an mrbench module (`mrbench.report.summary` → report's)."""
    top = module.split(".")[1]
    (found,) = [k for k, names in enumerate(LAYERS) if top in names] or [None]
    assert found is not None, f"{top} is in no layer of LAYERS: place it"
    return found


def upward(graph: dict[str, set[str]]) -> list[str]:
    """Every import from a lower layer to a higher one, as `a → b`."""
    return sorted(f"{a} → {b}" for a, bs in graph.items() for b in bs if layer(b) > layer(a))


def test_the_layer_check_finds_an_import_that_points_up() -> None:
    # must catch: a check that only finds cycles (store → report is no cycle) or that
    # compares names, not layers
    graph = {"mrbench.store.runs": {"mrbench.report.summary", "mrbench.sim.arena"}}
    assert upward(graph) == ["mrbench.store.runs → mrbench.report.summary"]
    assert (
        upward({"mrbench.cli": {"mrbench.errors"}, "mrbench.run.job": {"mrbench.run.stop"}}) == []
    )


def test_every_import_points_down_the_layers() -> None:
    graph = import_graph()
    assert "mrbench.config.schema" in graph["mrbench.store.runs"]  # the graph sees imports
    assert upward(graph) == []


def test_the_cycle_finder_finds_a_hidden_cycle() -> None:
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set(), "c": {"a", "b"}}) is None


def test_no_module_of_mrbench_imports_itself_round_a_cycle() -> None:
    graph = import_graph()
    assert find_cycle(graph) is None, " → ".join(find_cycle(graph) or [])


# The report's modules that write a document (mrbench/report/__init__.py); the others compute.
WRITERS = {"summary", "confirm", "passes", "fresh_seeds", "compare"}


def test_only_the_reports_writers_hold_its_headings() -> None:
    """A markdown heading in a computing module of report/ is a document's prose left outside
    the module that writes it. Fails with a section writer back in screen.py or worlds.py."""
    found = [
        p.name
        for p in (ROOT / "report").glob("*.py")
        if p.stem not in WRITERS and re.search(r"\"#{1,4} ", p.read_text())
    ]
    assert found == []
    assert re.search(r"\"#{1,4} ", (ROOT / "report" / "summary.py").read_text())  # it sees one


def code_map() -> dict[str, str]:
    """docs/usage.md's code map: `mrbench/<folder>/` → what its row says."""
    text = (ROOT.parent / "docs" / "usage.md").read_text()
    return dict(re.findall(r"^\| `mrbench/(\w+)/` \|(.*)$", text, re.MULTILINE))


def test_the_code_map_names_every_module_of_every_folder() -> None:
    """A newcomer finds each module from the README's code map. Fails on a module added to
    a folder without a word in its row, or on a folder with no row."""
    rows = code_map()
    folders = [p.parent for p in ROOT.glob("*/__init__.py")]
    assert {"report", "run", "config"} <= set(rows)  # the parser reads the table
    unnamed = [
        f"{folder.name}/{p.stem}"
        for folder in folders
        for p in folder.glob("*.py")
        if p.stem != "__init__" and f"`{p.stem}`" not in rows.get(folder.name, "")
    ]
    assert sorted(f.name for f in folders if f.name not in rows) == []
    assert unnamed == []

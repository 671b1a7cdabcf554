"""No import cycles (issue 11 §4): the library's module graph, read from the source, and every
``heuristics.rating`` module imported first in a fresh interpreter."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("heuristics", "ssl_env", "agents", "train")


def _modules() -> dict[str, Path]:
    mods = {}
    for pkg in PACKAGES:
        for f in (ROOT / pkg).rglob("*.py"):
            parts = f.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            mods[name] = f
    return mods


def _graph(type_checking: bool) -> dict[str, set[str]]:
    """Module -> the library modules it imports at module level (``if TYPE_CHECKING:`` blocks
    included when ``type_checking``; imports inside functions are not module edges)."""
    mods = _modules()

    def resolve(name: str) -> str | None:
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    graph: dict[str, set[str]] = {}
    for name, path in mods.items():
        deps: set[str] = set()
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]

        def visit(body: list[ast.stmt], deps: set[str] = deps, package: str = package) -> None:
            for node in body:
                if isinstance(node, ast.Import):
                    deps.update(r for a in node.names if (r := resolve(a.name)))
                elif isinstance(node, ast.ImportFrom):
                    base = node.module or ""
                    if node.level:
                        up = package
                        for _ in range(node.level - 1):
                            up = up.rpartition(".")[0]
                        base = f"{up}.{base}" if base else up
                    for a in node.names:
                        r = resolve(f"{base}.{a.name}") if f"{base}.{a.name}" in mods else None
                        r = r or resolve(base)
                        if r:
                            deps.add(r)
                elif isinstance(node, ast.If):
                    guarded = "TYPE_CHECKING" in ast.unparse(node.test)
                    if type_checking or not guarded:
                        visit(node.body)
                    visit(node.orelse)
                elif isinstance(node, ast.Try):
                    visit(node.body)

        visit(ast.parse(path.read_text()).body)
        deps.discard(name)
        graph[name] = deps
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            strong(v)
    return found


def test_the_graph_reader_sees_a_cycle() -> None:
    # (the check can fail: a made-up two-module cycle is found)
    assert _cycles({"a": {"b"}, "b": {"a"}, "c": {"a"}}) == [["a", "b"]]


def test_heuristics_has_no_import_cycle_even_for_type_checking() -> None:
    graph = _graph(type_checking=True)
    assert "heuristics.rating.context" in graph
    assert "heuristics.rating.configs" in graph["heuristics.rating.context"]
    cycles = [c for c in _cycles(graph) if any(m.startswith("heuristics") for m in c)]
    assert cycles == []


def test_library_has_no_runtime_import_cycle() -> None:
    assert _cycles(_graph(type_checking=False)) == []


# Cycles that exist only through ``if TYPE_CHECKING:`` imports of a type (issue 11 §4, open):
# each side needs the other's class for an annotation. No new one may appear; remove an entry
# when its cycle goes (ssl_env.assignment <-> ssl_env.decision went with is_free into behaviours).
KNOWN_TYPE_CHECKING_CYCLES = [
    ["ssl_env.env", "ssl_env.team_agents"],
    ["ssl_env.episode", "ssl_env.replan"],
    ["ssl_env.scenarios", "ssl_env.starts"],
]


def test_library_has_no_new_import_cycle_for_type_checking() -> None:
    cycles = sorted(sorted(c) for c in _cycles(_graph(type_checking=True)))
    assert cycles == KNOWN_TYPE_CHECKING_CYCLES


RATING_MODULES = sorted(
    m for m in _modules() if m.startswith("heuristics.rating.") and m.rsplit(".")[-1][0] != "_"
)


@pytest.mark.parametrize("module", RATING_MODULES)
def test_each_rating_module_imports_first_in_a_fresh_interpreter(module: str) -> None:
    code = f"import {module}"
    run = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert run.returncode == 0, run.stderr[-2000:]

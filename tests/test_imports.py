"""Imports go one way: train → agents → ssl_env → heuristics (DESIGN.md), and the light packages
stay light: ``heuristics`` needs no torch / pymunk / pygame, ``ssl_env`` no torch / pygame."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ("heuristics", "ssl_env", "agents", "train")
"""Lowest first: a package may import only packages listed before it."""


def _imported_packages(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


@pytest.mark.parametrize("layer", LAYERS)
def test_imports_point_down_the_layers(layer: str) -> None:
    forbidden = set(LAYERS[LAYERS.index(layer) + 1 :])
    files = sorted((ROOT / layer).rglob("*.py"))
    assert files, f"no sources found for {layer}"
    offenders = {
        str(f.relative_to(ROOT)): sorted(_imported_packages(f) & forbidden)
        for f in files
        if _imported_packages(f) & forbidden
    }
    assert not offenders, f"{layer} must not import {sorted(forbidden)}: {offenders}"


def test_the_layer_check_detects_an_upward_import(tmp_path: Path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text("import numpy\nfrom agents.base import Agent\n")
    assert "agents" in _imported_packages(bad)


def _modules_loaded_by(code: str) -> set[str]:
    probe = code + "\nimport sys\nprint(' '.join(sorted({m.split('.')[0] for m in sys.modules})))"
    out = subprocess.run(
        [sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return set(out.stdout.split())


def test_heuristics_imports_without_torch_pymunk_pygame() -> None:
    modules = sorted(
        "heuristics." + ".".join(p.relative_to(ROOT / "heuristics").with_suffix("").parts)
        for p in (ROOT / "heuristics").rglob("*.py")
        if p.name != "__init__.py"
    )
    code = "import heuristics\n" + "\n".join(f"import {m}" for m in modules)
    loaded = _modules_loaded_by(code)
    assert "heuristics" in loaded
    assert not loaded & {"torch", "pymunk", "pygame", "ssl_env", "agents", "train"}


def test_ssl_env_imports_without_torch_and_pygame() -> None:
    loaded = _modules_loaded_by("import ssl_env\nimport ssl_env.wrappers")
    assert "pymunk" in loaded  # the simulation is part of the env
    assert not loaded & {"torch", "pygame", "agents", "train"}

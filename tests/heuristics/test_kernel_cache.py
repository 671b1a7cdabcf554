"""The package-wide numba cache stamp (heuristics._jit): editing a core function is seen by a
kernel of another module that calls it, through numba's disk cache."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from heuristics import _jit

ROOT = Path(__file__).resolve().parents[2]

PROBE = """
import numpy as np
from heuristics._moving_robot_kernels import stopping_reach_many
one = np.ones(1)
f, b = np.empty(1), np.empty(1)
stopping_reach_many(np.zeros(1), one, one * 2.0, one * 3.0, one * 4.0, f, b)
print(repr(float(f[0])))
"""


def _run(copy: Path) -> str:
    env = dict(os.environ, PYTHONPATH=str(copy), PYTHONDONTWRITEBYTECODE="1")
    env.pop("NUMBA_CACHE_DIR", None)
    env.pop("NUMBA_DISABLE_JIT", None)
    out = subprocess.run(
        [sys.executable, "-c", PROBE],
        cwd=copy,
        env=env,
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    )
    return out.stdout.strip().splitlines()[-1]


def test_kernel_sources_cover_the_core_and_every_kernel_module() -> None:
    names = {p.relative_to(ROOT).as_posix() for p in _jit.kernel_sources()}
    assert "heuristics/_core/flat.py" in names
    assert "heuristics/_core/robots.py" in names
    assert "heuristics/rating/_interception_kernels.py" in names
    assert "ssl_env/_skills_kernels.py" in names
    assert "heuristics/ball.py" not in names and "heuristics/_jit.py" not in names


def test_njit_refuses_functions_outside_the_kernel_layer() -> None:
    def f(x: float) -> float:
        return x

    with pytest.raises(ValueError, match="outside the kernel layer"):
        _jit.njit(f)


@pytest.mark.slow
def test_editing_a_core_function_reaches_a_cached_kernel_of_another_module(
    tmp_path: Path,
) -> None:
    copy = tmp_path / "pkg"
    ignore = shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc")
    for package in ("heuristics", "ssl_env"):
        shutil.copytree(ROOT / package, copy / package, ignore=ignore)
    first = _run(copy)
    assert _run(copy) == first  # loaded from the disk cache, same value
    assert list((copy / "heuristics" / "__pycache__").glob("_moving_robot_kernels*.nbi"))
    core = copy / "heuristics" / "_core" / "robots.py"
    text = core.read_text()
    edited = text.replace("return braking, braking", "return braking + 1000.0, braking", 1)
    edited = edited.replace(
        "    return forward, backward", "    return forward + 1000.0, backward", 1
    )
    assert edited != text
    core.write_text(edited)
    assert float(_run(copy)) == pytest.approx(float(first) + 1000.0)

"""Compiled kernels: a typed front to numba's ``njit``.

The hot inner loops of the pipeline and the simulation (the interception minimiser, the
bang-bang time-scaling bisections, the angle ranges) do many tiny operations per pass, robot or
time sample. As numpy calls each costs about 1 µs of dispatch; compiled with numba the same loop
runs in tens of nanoseconds. Kernels live next to the numpy code they replace, are compiled once
per machine (``cache=True`` writes the machine code beside the sources, or to numba's user-wide
cache when that is read-only) and are deterministic: the same inputs give the same bits.

``njit`` here is ``numba.njit(cache=True, nogil=True)`` with ``fastmath`` off (IEEE semantics, so
results match the numpy reference implementations to rounding) and with its type preserved for
``mypy --strict`` (numba ships no stubs).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba

__all__ = ["njit"]

F = TypeVar("F", bound=Callable[..., Any])


def njit(fn: F) -> F:
    """Compile ``fn`` with numba in nopython mode, cached on disk; keeps ``fn``'s static type."""
    return cast(F, numba.njit(cache=True, nogil=True, fastmath=False)(fn))

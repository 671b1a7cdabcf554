"""Compiled kernels: a typed front to numba's ``njit``, with one disk cache for the package.

The hot inner loops of the pipeline and the simulation (the interception minimiser, the
bang-bang time-scaling bisections, the angle ranges) do many tiny operations per pass, robot or
time sample. As numpy calls each costs about 1 µs of dispatch; compiled with numba the same loop
runs in tens of nanoseconds. Kernels are compiled once per machine (``cache=True`` writes the
machine code to ``__pycache__`` beside the sources, or to numba's user-wide cache when that is
read-only) and are deterministic: the same inputs give the same bits.

``njit`` here is ``numba.njit(cache=True, nogil=True)`` with ``fastmath`` off (IEEE semantics)
and with its type preserved for ``mypy --strict`` (numba ships no stubs).

Cache freshness. numba stamps a cached function with the hash of *its own* source file only,
so a kernel that inlines a model function of another module (the model core
:mod:`heuristics._core`) would load stale machine code after that callee was edited. This
module therefore registers a cache locator (numba's documented extension point, the list
``numba.core.caching.CacheImpl._locator_classes`` that ``NUMBA_CACHE_LOCATOR_CLASSES``
overrides) for the files of this project's kernel layer (:data:`KERNEL_GLOBS` under the
``heuristics`` and ``ssl_env`` package folders): their stamp is the hash of *all* those files,
so editing any core or kernel source invalidates every dependent cache entry at once (each
index is rewritten on the next compile). Functions of other projects keep numba's own locators.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import numba
from numba.core import caching

__all__ = ["KERNEL_GLOBS", "kernel_sources", "kernel_stamp", "njit"]

F = TypeVar("F", bound=Callable[..., Any])

KERNEL_GLOBS = ("_core/*.py", "_*kernels.py")
"""Where compiled functions live: files matching these, at any depth of a package folder."""

_PACKAGES = ("heuristics", "ssl_env")
_ROOT = Path(__file__).resolve().parent.parent


@functools.lru_cache(maxsize=8)
def kernel_sources(root: Path = _ROOT) -> tuple[Path, ...]:
    """Every source file of the kernel layer under ``root`` (the folder holding the packages)."""
    found: set[Path] = set()
    for package in _PACKAGES:
        for pattern in KERNEL_GLOBS:
            found.update(p.resolve() for p in (root / package).glob("**/" + pattern))
    return tuple(sorted(found))


@functools.lru_cache(maxsize=64)
def _stamp_of(files: tuple[tuple[str, int, int], ...]) -> str:
    # keyed on (path, mtime, size) like numba's own source hash, so an edit while the process
    # runs is seen; the content hash makes the stamp independent of file-system timestamps
    digest = hashlib.sha256()
    for path, _, _ in files:
        digest.update(path.encode())
        digest.update(Path(path).read_bytes())
    return digest.hexdigest()


def kernel_stamp(root: Path = _ROOT) -> str:
    """Content hash of all :func:`kernel_sources` under ``root`` (hex)."""
    files = []
    for path in kernel_sources(root):
        st = path.stat()
        files.append((str(path), st.st_mtime_ns, st.st_size))
    return _stamp_of(tuple(files))


def _root_of(py_file: str) -> Path | None:
    """The folder holding the package of ``py_file`` if that file is in the kernel layer."""
    path = Path(py_file).resolve()
    for parent in path.parents:
        if parent.name in _PACKAGES:
            rel = path.relative_to(parent)
            if any(rel.match(pattern) for pattern in KERNEL_GLOBS):
                return parent.parent
            return None
    return None


class _StampMixin:
    """Replaces numba's per-file source stamp by the kernel layer's stamp, and declines
    functions outside the kernel layer (numba's own locators then take them)."""

    _py_file: str

    def get_source_stamp(self) -> Any:
        root = _root_of(self._py_file)
        return kernel_stamp(root) if root is not None else None

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> Any:
        if _root_of(py_file) is None:
            return None
        return super().from_function(py_func, py_file)  # type: ignore[misc]


class _InTreeLocator(_StampMixin, caching.InTreeCacheLocator):
    pass


class _UserWideLocator(_StampMixin, caching.UserWideCacheLocator):
    pass


class _UserProvidedLocator(_StampMixin, caching.UserProvidedCacheLocator):
    pass


def _install_locators() -> None:
    classes = caching.CacheImpl._locator_classes
    if not isinstance(classes, list):  # pragma: no cover - a numba without the hook
        raise ImportError(
            f"numba {numba.__version__}: CacheImpl._locator_classes is not a list; the kernel "
            "cache locator of heuristics._jit needs updating"
        )
    ours = [_UserProvidedLocator, _InTreeLocator, _UserWideLocator]
    if classes[: len(ours)] != ours:
        classes[:0] = ours


# (with NUMBA_CACHE_LOCATOR_CLASSES set numba uses the user's list instead: the user's choice)
_install_locators()


def njit(fn: F) -> F:
    """Compile ``fn`` with numba in nopython mode, cached on disk; keeps ``fn``'s static type.

    ``fn`` must live in a file of the kernel layer (:data:`KERNEL_GLOBS`), so that its cache
    entry is invalidated by an edit of any function it may call."""
    source = getattr(fn, "__code__", None)
    if source is not None and _root_of(source.co_filename) is None:
        raise ValueError(
            f"njit: {fn.__qualname__} is in {source.co_filename}, outside the kernel layer "
            f"(files matching {KERNEL_GLOBS} under {_PACKAGES})"
        )
    return cast(F, numba.njit(cache=True, nogil=True, fastmath=False)(fn))

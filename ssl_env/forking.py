"""Forking an episode: copies that continue bit-identically, or with fresh randomness.

A deep copy of :class:`~ssl_env.env.SslParallelEnv` continues exactly like the original for the
same actions (``SslParallelEnv.__deepcopy__``): it carries the same random generator state, so
it meets the same kick noise, vision noise and opponent draws. A lookahead that plays such a
copy forward therefore *knows the future noise*. :func:`reseed` replaces the copy's randomness
by a fresh stream, so that what it meets is a new draw from the same distributions, which is all
a policy could know.

All randomness of an episode flows from the env's one ``numpy.random.Generator`` (kick noise
in the physics step, observation noise in the vision model, opponent profiles, the pipeline's
target sampling, kick-off placement); :func:`generators` lists every generator reachable from an
object so that a test can check there is no other.
"""

from __future__ import annotations

import gc
import types
from typing import Any

import numpy as np

__all__ = ["generators", "reseed"]

# Objects whose referents are code or interpreter state, not episode state.
_SKIP = (
    types.ModuleType,
    types.FunctionType,
    types.BuiltinFunctionType,
    types.MethodType,
    types.CodeType,
    types.FrameType,
    type,
)


def generators(root: Any) -> list[np.random.Generator]:
    """Every distinct ``numpy.random.Generator`` reachable from ``root`` (garbage-collector
    referents, breadth first; modules, functions and classes are not followed)."""
    seen: set[int] = {id(root)}
    todo = [root]
    found: list[np.random.Generator] = []
    while todo:
        obj = todo.pop()
        if isinstance(obj, np.random.Generator):
            found.append(obj)
            continue
        for ref in gc.get_referents(obj):
            if id(ref) in seen or isinstance(ref, _SKIP):
                continue
            seen.add(id(ref))
            todo.append(ref)
    return found


def reseed(env: Any, rng: np.random.Generator) -> None:
    """Give ``env`` (an ``SslParallelEnv``, not a wrapper) a fresh random stream drawn from ``rng``.

    The env's generator keeps its identity (anything holding it sees the new stream too); its
    bit generator state is replaced by that of a new bit generator of the same kind, seeded with
    128 bits from ``rng``. Two copies reseeded from equal ``rng`` states stay identical; copies
    reseeded from different draws diverge wherever randomness enters.
    """
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    own = getattr(env, "_rng", None)
    if not isinstance(own, np.random.Generator):
        raise ValueError(
            f"env must be an SslParallelEnv (with its own generator), got {type(env).__name__}; "
            "pass env.unwrapped for a wrapped env"
        )
    seed = [int(x) for x in rng.integers(0, 2**32, size=4, dtype=np.uint64)]
    fresh = type(own.bit_generator)(np.random.SeedSequence(seed))
    own.bit_generator.state = fresh.state

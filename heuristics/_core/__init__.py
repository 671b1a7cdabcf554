"""The model core: every physical model of the project stated once, as scalar compiled functions.

Layering (see ``docs/internals.md``): core -> kernels (``_*kernels.py``, loops over passes,
robots and time samples) -> public classes (typed, batched numpy wrappers) -> pipeline / env.
Everything here is ``heuristics._jit.njit``, works on Python floats (and small parameter
vectors), allocates nothing in the hot paths and may be called from any kernel of the package:
the package-wide cache stamp of :mod:`heuristics._jit` keeps the callers' disk caches fresh.

Modules: :mod:`.numeric` (numpy's pairwise sum, sorted-table search, quadratic roots),
:mod:`.flat` (flat ball: slide then roll), :mod:`.chip` (chip ball hop tables, travel and the
kick-speed searches), :mod:`.robots` (moving-robot distances and reach times),
:mod:`.bang_bang` (time-optimal 1-D/2-D trajectories).
"""

"""The interception rater's robot tables (spec §5 moving robots, §9.3): one row of bang-bang and
stopping-model constants per robot, and the own robots' known trajectories.

Shared by :mod:`heuristics.rating.context` (which builds them once per frame) and
:mod:`heuristics.rating.interception` (which rates with them).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from heuristics._core.bang_bang import PATH_COLS
from heuristics._types import BoolArray, FloatArray, IntArray
from heuristics.rating import _interception_prep_kernels as _prep
from heuristics.rating._interception_kernels import R_FAST, R_SLOW, T12B, T12F
from heuristics.rating.configs import InterceptionConfig

LARGE_DISTANCE = 20.0
"""Target distance [m] of the fast robot's bang-bang trajectories (spec §5.2)."""
_ADAPT_VEL_MARGIN = 0.2
"""adaptVel (spec §4.1): a speed up to this much above v_max is treated as v_max [m/s]."""


@dataclass(frozen=True, eq=False)
class InterceptionBots:
    """The interception rater's robots (spec §9: considered bots minus their keeper).

    ``table`` (k, 22): position, unit direction, speed, fast/slow reaction time (``inf`` for own
    robots, which turns both circles into their constant-velocity prediction with the bare
    radius, i.e. the binary own-robot rule), and the fast/slow model constants.
    ``is_ours``, ``index`` (row in ``our_pos`` / ``their_pos``), ``is_marker``: (k,).
    ``paths`` (k, PATH_COLS): the bang-bang trajectory of own robots with a known commanded
    target (flag column 0 = 1.0; :class:`~heuristics.rating.context.ConsideredBots`), followed
    instead of the constant-velocity prediction; all zeros = unknown.
    """

    table: FloatArray
    is_ours: BoolArray
    index: IntArray
    is_marker: BoolArray
    paths: FloatArray

    def __len__(self) -> int:
        return int(self.table.shape[0])

    @classmethod
    def build(
        cls,
        pos: FloatArray,
        vel: FloatArray,
        is_ours: BoolArray,
        index: IntArray,
        v_max: FloatArray,
        acc_max: FloatArray,
        is_marker: BoolArray,
        config: InterceptionConfig,
    ) -> InterceptionBots:
        """Precompute the moving-robot tables of ``k`` robots (pos/vel (k, 2), rest (k,))."""
        pos = np.asarray(pos, dtype=np.float64).reshape(-1, 2)
        vel = np.asarray(vel, dtype=np.float64).reshape(-1, 2)
        k = pos.shape[0]
        v_max = np.asarray(v_max, dtype=np.float64)
        if v_max.shape != (k,):  # (broadcast_to only when needed: it is slow at small k)
            v_max = np.broadcast_to(v_max, (k,))
        acc = np.asarray(acc_max, dtype=np.float64)
        if acc.shape != (k,):
            acc = np.broadcast_to(acc, (k,))
        ours = np.asarray(is_ours, dtype=bool)
        conf = np.array(
            [
                config.fast_reaction_time,
                config.slow_reaction_time,
                config.slow_vel,
                config.slow_acc,
                config.slow_brk,
                LARGE_DISTANCE,
                _ADAPT_VEL_MARGIN,
            ]
        )
        t = _prep.bot_table(
            np.array(pos),
            np.array(vel),
            np.array(v_max),
            np.array(acc),
            np.array(ours),
            conf,
        )
        t.setflags(write=False)
        return cls(
            table=t,
            is_ours=ours,
            index=np.asarray(index, dtype=np.int64),
            is_marker=np.asarray(is_marker, dtype=bool) & ~ours,
            paths=_no_paths(k),
        )

    def subset(
        self,
        rows: IntArray,
        is_ours: BoolArray,
        is_marker: BoolArray,
        config: InterceptionConfig,
        paths: FloatArray | None = None,
    ) -> InterceptionBots:
        """The robots ``rows`` with other team flags and reaction times (``config``'s), and
        the own robots' known trajectories ``paths[rows]`` (``paths``: one row per robot of
        this table; ``None``: none known).

        The bang-bang and stopping constants depend on the robot and the slow-robot limits
        only, so a context builds one table for the goal-kick obstacles and takes the
        interception robots from it (``config`` must have this table's slow-robot limits).
        """
        ours = np.asarray(is_ours, dtype=bool)
        t = self.table[rows]
        t[:, R_FAST] = np.where(ours, np.inf, config.fast_reaction_time)
        t[:, R_SLOW] = np.where(ours, np.inf, config.slow_reaction_time)
        t.setflags(write=False)
        if paths is None:
            own_paths = _no_paths(t.shape[0])
        else:
            own_paths = paths[rows]
            own_paths[~ours, 0] = 0.0  # (only own robots follow a known trajectory)
            own_paths.setflags(write=False)
        return InterceptionBots(
            table=t,
            is_ours=ours,
            index=self.index[rows],
            is_marker=np.asarray(is_marker, dtype=bool) & ~ours,
            paths=own_paths,
        )

    @cached_property
    def min_cruise_end(self) -> float:
        """Earliest time [s] at which a fast robot's final braking phase starts."""
        if len(self) == 0:
            return np.inf
        return float(min(self.table[:, T12F].min(), self.table[:, T12B].min()))


def _no_paths(k: int) -> FloatArray:
    """(k, PATH_COLS) read-only zeros: no robot's trajectory known."""
    paths = np.zeros((k, PATH_COLS))
    paths.setflags(write=False)
    return paths

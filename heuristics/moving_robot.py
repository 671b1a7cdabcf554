"""Reachable areas of moving robots ("horizon circles", spec §5), in SI units.

A moving robot is a robot at ``pos`` [m] with velocity ``vel`` [m/s] plus a model of how far it
can get *along its direction of travel* within a horizon ``t``: a forward distance ``F`` (keep
going) and a backward distance ``B`` (brake and go back), both signed along ``dir = vel / |vel|``
(the zero vector for a robot at rest, which makes the area a circle around ``pos``). The robot
first coasts at constant velocity for its reaction time, then follows the model. The reachable
area is approximated by

* the **horizon circle**: centre ``pos + dir·(B + F)/2``, radius ``|F − B|/2 + radius``, or
* the **horizon tube**: the capsule from ``pos + dir·B`` to ``pos + dir·F`` with radius ``radius``.

Two models (spec §5.2, §5.3):

* :func:`accelerating_robot` ("fast" opponent in the interception rater, goal-kick obstacles):
  full bang-bang acceleration forwards or backwards towards a point 20 m away (never reached
  within the horizons used), i.e. the robot need not stop.
* :func:`stopping_robot` ("slow" opponent, pass-target generation): the robot must be at rest at
  the horizon.

Batches and broadcasting. Every argument may describe a batch of robots: ``pos`` and ``vel``
have shape ``K + (2,)`` and the scalar parameters broadcast against ``K`` (the batch shape is
``K = broadcast(pos.shape[:-1], vel.shape[:-1], parameter shapes)``). ``horizon(t, tadd)``
broadcasts ``t`` and ``tadd`` against ``K`` with ordinary numpy rules: with ``S =
broadcast(t.shape, tadd.shape, K)`` the centre has shape ``S + (2,)`` and the radius ``S``. To
evaluate ``k`` opponents for ``n`` passes at ``m`` times each, reshape the robots to ``(k, 1)``
with :meth:`MovingRobots.reshaped` and pass ``t`` of shape ``(n, k, m)`` (or ``(n, 1, m)``).

Units: positions, distances and radii in m, speeds m/s, accelerations m/s², times s.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import Field, dataclass, field, fields, replace
from typing import Any, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics import _moving_robot_kernels as _kernels
from heuristics._core.bang_bang import ADAPT_VEL_MARGIN
from heuristics._types import FloatArray
from heuristics.validation import finite_array

LARGE_DISTANCE = 20.0
"""Target distance [m] of the accelerating robot's bang-bang trajectories (spec §5.2)."""


def _finite(value: ArrayLike, name: str) -> FloatArray:
    # a copy: the robots are frozen even if the caller later changes its arrays
    return finite_array(value, name, copy=True)


@dataclass(frozen=True, eq=False)
class MovingRobots(ABC):
    """A batch of moving robots (batch shape ``K``, see the module docstring).

    Fields are stored broadcast to ``K`` (``pos``/``vel`` ``K + (2,)``, the rest ``K``).
    ``radius`` [m] >= 0 is added to every reachable distance; ``reaction_time`` [s] >= 0 is
    spent at constant velocity before the robot starts to react.
    """

    pos: FloatArray
    vel: FloatArray
    radius: FloatArray
    reaction_time: FloatArray
    _speed: FloatArray = field(init=False, repr=False)
    _dir: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        pos = _finite(self.pos, "pos")
        vel = _finite(self.vel, "vel")
        for arr, name in ((pos, "pos"), (vel, "vel")):
            if arr.ndim == 0 or arr.shape[-1] != 2:
                raise ValueError(f"{name} must have shape (..., 2), got {arr.shape}")
        params = {f.name: _finite(getattr(self, f.name), f.name) for f in self._param_fields()}
        for name, arr in params.items():
            if name in ("radius", "reaction_time"):
                if np.any(arr < 0):
                    raise ValueError(f"{name} must be >= 0, got {arr!r}")
            elif np.any(arr <= 0):
                raise ValueError(f"{name} must be > 0, got {arr!r}")
        try:
            shape = np.broadcast_shapes(
                pos.shape[:-1], vel.shape[:-1], *(a.shape for a in params.values())
            )
        except ValueError as exc:
            raise ValueError(
                "pos, vel (..., 2) and the robot parameters must broadcast to one batch shape, "
                f"got pos {pos.shape}, vel {vel.shape}, "
                + ", ".join(f"{k} {a.shape}" for k, a in params.items())
            ) from exc
        self._finish(pos, vel, params, shape)

    def _finish(
        self,
        pos: FloatArray,
        vel: FloatArray,
        params: dict[str, FloatArray],
        shape: tuple[int, ...],
    ) -> None:
        """Store the (validated) fields broadcast to ``shape`` and precompute the model data."""
        object.__setattr__(self, "pos", np.broadcast_to(pos, (*shape, 2)))
        object.__setattr__(self, "vel", np.broadcast_to(vel, (*shape, 2)))
        for name, arr in params.items():
            object.__setattr__(self, name, np.broadcast_to(arr, shape))
        speed = np.linalg.norm(self.vel, axis=-1)
        moving = speed > 0.0
        direction = (
            np.where(moving[..., None], self.vel, 0.0) / np.where(moving, speed, 1.0)[..., None]
        )
        object.__setattr__(self, "_speed", speed)
        object.__setattr__(self, "_dir", direction)
        self._prepare()

    def _param_fields(self) -> list[Field[Any]]:
        return [f for f in fields(self) if f.init and f.name not in ("pos", "vel")]

    def _prepare(self) -> None:
        """Precompute model data after validation (subclasses override; default: nothing)."""
        return

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """The batch shape ``K``."""
        return self._speed.shape

    @property
    def speed(self) -> FloatArray:
        """|vel| [m/s], shape ``K``."""
        return self._speed

    @property
    def direction(self) -> FloatArray:
        """Unit vector of the velocity (zero for a robot at rest), ``K + (2,)``."""
        return self._dir

    def reshaped(self, shape: tuple[int, ...]) -> Self:
        """The same robots with batch shape ``shape`` (same number of robots), e.g. ``(k, 1)``."""
        params = {f.name: getattr(self, f.name).reshape(shape) for f in self._param_fields()}
        return replace(
            self,
            pos=self.pos.reshape((*shape, 2)),
            vel=self.vel.reshape((*shape, 2)),
            **params,
        )

    @abstractmethod
    def forward_backward(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(forward, backward) distance [m] along the direction after ``t`` >= 0 [s] of
        reacting (no reaction time here); ``t`` broadcasts against ``K``."""

    def offsets(
        self, t: ArrayLike, additional_reaction_time: ArrayLike = 0.0
    ) -> tuple[FloatArray, FloatArray]:
        """Signed forward and backward reach [m] along :attr:`direction` at horizon ``t`` [s].

        The robot moves at constant velocity for ``min(reaction_time + additional, t)``, then
        follows the model. Deviation from the reference (spec §7.3 [QUIRK]): a negative horizon
        is clamped to 0 instead of moving the robot backwards. Shapes: ``S``.
        """
        th = np.maximum(_finite(t, "t"), 0.0)
        t_add = _finite(additional_reaction_time, "additional_reaction_time")
        if np.any(t_add < 0):
            raise ValueError(f"additional_reaction_time must be >= 0, got {t_add!r}")
        t_react = np.minimum(self.reaction_time + t_add, th)
        t_model = np.maximum(th - t_react, 0.0)
        d_react = self._speed * t_react
        forward, backward = self.forward_backward(t_model)
        return d_react + forward, d_react + backward

    def horizon(
        self, t: ArrayLike, additional_reaction_time: ArrayLike = 0.0
    ) -> tuple[FloatArray, FloatArray]:
        """Reachable circle at horizon ``t`` [s] (spec §5.1 ``movingHorizon``).

        ``additional_reaction_time`` [s] extends the constant-velocity reaction phase. Returns
        ``(center S + (2,) [m], radius S [m])``; the radius includes the robot radius.
        """
        forward, backward = self.offsets(t, additional_reaction_time)
        r_dyn = 0.5 * np.abs(forward - backward)
        center = self.pos + self._dir * (backward + r_dyn)[..., None]
        radius: FloatArray = r_dyn + self.radius
        return center, radius

    def horizon_tube(
        self, t: ArrayLike, additional_reaction_time: ArrayLike = 0.0
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Reachable capsule at horizon ``t`` [s] (spec §5.1 ``movingHorizonTube``).

        Returns ``(start S + (2,), end S + (2,), radius S)`` [m]: the segment from
        ``pos + dir·B`` to ``pos + dir·F`` and the robot radius.
        """
        forward, backward = self.offsets(t, additional_reaction_time)
        start = self.pos + self._dir * backward[..., None]
        end = self.pos + self._dir * forward[..., None]
        radius: FloatArray = np.broadcast_to(self.radius, forward.shape).copy()
        return start, end, radius


@dataclass(frozen=True, eq=False)
class AcceleratingRobot(MovingRobots):
    """Robots that may keep accelerating (spec §5.2): ``v_max`` [m/s], ``acc`` [m/s²] > 0.

    Forward/backward are the positions of 1-D bang-bang trajectories from 0 towards ±20 m with
    initial velocity ``speed`` (adaptVel applied), evaluated at the horizon.
    """

    v_max: FloatArray
    acc: FloatArray

    def forward_backward(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Bang-bang positions towards +20 m and −20 m at ``t`` [s] (broadcast vs ``K``;
        :func:`heuristics._core.robots.reach_towards` per element)."""
        args = np.broadcast_arrays(self._speed, t, self.v_max, self.acc)
        return _per_element(
            args, _kernels.accelerating_reach_many, LARGE_DISTANCE, ADAPT_VEL_MARGIN
        )


@dataclass(frozen=True, eq=False)
class StoppingRobot(MovingRobots):
    """Robots that must be at rest at the horizon (spec §5.3).

    ``v_limit`` [m/s], ``a_limit`` [m/s²] (speeding up) and ``brk_limit`` [m/s²] (braking), > 0.
    """

    v_limit: FloatArray
    a_limit: FloatArray
    brk_limit: FloatArray

    def forward_backward(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Forward: keep going and stop at ``t``; backward: brake, then go back and stop
        (:func:`heuristics._core.robots.stopping_reach` per element)."""
        args = np.broadcast_arrays(self._speed, t, self.v_limit, self.a_limit, self.brk_limit)
        return _per_element(args, _kernels.stopping_reach_many)


def _per_element(
    args: Sequence[NDArray[Any]], kernel: Any, *extra: float
) -> tuple[FloatArray, FloatArray]:
    """Run the (forward, backward) ``kernel`` on the broadcast ``args`` flattened to (n,)
    contiguous float64 arrays (``extra`` scalars after them); results in the broadcast
    shape."""
    shape = args[0].shape
    flat = [np.ascontiguousarray(x, dtype=np.float64).reshape(-1) for x in args]
    forward, backward = np.empty(flat[0].shape), np.empty(flat[0].shape)
    kernel(*flat, *extra, forward, backward)
    return forward.reshape(shape), backward.reshape(shape)


def accelerating_robot(
    pos: ArrayLike,
    vel: ArrayLike,
    v_max: ArrayLike,
    acc: ArrayLike,
    radius: ArrayLike,
    reaction_time: ArrayLike,
) -> AcceleratingRobot:
    """Robot(s) that may accelerate at ``acc`` [m/s²] up to ``v_max`` [m/s] (contract, §5.2).

    ``pos`` [m] and ``vel`` [m/s] shape ``K + (2,)`` (``(2,)`` for one robot); ``v_max``,
    ``acc``, ``radius`` [m] and ``reaction_time`` [s] scalars or broadcasting against ``K``.
    """
    return AcceleratingRobot(
        pos=np.asarray(pos),
        vel=np.asarray(vel),
        radius=np.asarray(radius),
        reaction_time=np.asarray(reaction_time),
        v_max=np.asarray(v_max),
        acc=np.asarray(acc),
    )


def _stopping_robots_trusted(
    pos: FloatArray,
    vel: FloatArray,
    v_limit: float,
    a_limit: float,
    brk_limit: float,
    radius: float,
    reaction_time: float,
) -> StoppingRobot:
    """:func:`stopping_robot` for trusted inputs (the pipeline's own arrays): ``pos``, ``vel``
    (k, 2) finite float64 arrays the caller does not change afterwards, positive scalar limits.
    Skips the argument checks and copies (~0.05 ms per call); the same robots otherwise."""
    robot = object.__new__(StoppingRobot)
    params = {
        "radius": np.float64(radius),
        "reaction_time": np.float64(reaction_time),
        "v_limit": np.float64(v_limit),
        "a_limit": np.float64(a_limit),
        "brk_limit": np.float64(brk_limit),
    }
    robot._finish(pos, vel, {k: np.asarray(v) for k, v in params.items()}, pos.shape[:-1])
    return robot


def _stopping_horizon_trusted(
    pos: FloatArray,
    vel: FloatArray,
    v_limit: float,
    a_limit: float,
    brk_limit: float,
    radius: float,
    reaction_time: float,
    t: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """``_stopping_robots_trusted(pos, vel, ...).horizon(t)`` for finite (k, 2) ``pos``,
    ``vel`` and horizons ``t`` (k,), without building the robots: a compiled loop with the
    same operations (:func:`heuristics._moving_robot_kernels.stopping_horizon`, bit for bit),
    no argument checks."""
    limits = np.array([v_limit, a_limit, brk_limit, radius, reaction_time], dtype=np.float64)
    return _kernels.stopping_horizon(
        np.array(pos, dtype=np.float64),
        np.array(vel, dtype=np.float64),
        np.array(t, dtype=np.float64),
        limits,
    )


def stopping_robot(
    pos: ArrayLike,
    vel: ArrayLike,
    v_limit: ArrayLike,
    a_limit: ArrayLike,
    brk_limit: ArrayLike,
    radius: ArrayLike,
    reaction_time: ArrayLike,
) -> StoppingRobot:
    """Robot(s) that must be at rest at the horizon (contract, spec §5.3).

    ``v_limit`` [m/s], ``a_limit`` / ``brk_limit`` [m/s²], ``radius`` [m], ``reaction_time``
    [s]; shapes as for :func:`accelerating_robot`.
    """
    return StoppingRobot(
        pos=np.asarray(pos),
        vel=np.asarray(vel),
        radius=np.asarray(radius),
        reaction_time=np.asarray(reaction_time),
        v_limit=np.asarray(v_limit),
        a_limit=np.asarray(a_limit),
        brk_limit=np.asarray(brk_limit),
    )

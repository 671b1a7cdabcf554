"""A pass per paper §1.1, a struct-of-arrays batch of passes, and how passes are built (spec §6).

``Pass`` is the user-facing value object. ``PassBatch`` holds many passes as arrays so the
raters can work on all of them at once (vectorised across passes); ``PassBatch.to_passes()``
and ``PassBatch.from_passes()`` convert between the two.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


class KickType(enum.IntEnum):
    """Kick device."""

    STRAIGHT = 0
    CHIP = 1


class ReceiveMode(enum.IntEnum):
    """Whether the receiver stops the ball or redirects it immediately."""

    RECEIVE = 0
    REDIRECT = 1


@dataclass(frozen=True)
class Pass:
    """One planned pass (paper §1.1), SI units, field frame of the passing team.

    Attributes:
        source: (x, y) where the ball is kicked [m] (the ball, or a receiver that redirects).
        target: (x, y) where the ball is received [m].
        kick: straight or chip.
        duration: ball travel time from source to target [s].
        kick_speed: initial ball speed |v0| [m/s] (3-D speed for a chip).
        receiving_speed: ball speed at the target [m/s] (horizontal speed for a chip).
        shooter: row index of the kicking robot in ``our_pos``.
        receiver: row index of the receiving robot in ``our_pos``.
        receive_mode: RECEIVE (stop the ball) or REDIRECT (one-touch kick on).
        preparation_time: time before the kick happens [s] (e.g. the shooter's rotation).
        kick_vel: (vx, vy, vz) initial ball velocity [m/s]; vz > 0 for chips.
        impact_time: time until the ball reaches ``source`` when it is still rolling there
            (0 for a ball at rest) [s].
    """

    source: tuple[float, float]
    target: tuple[float, float]
    kick: KickType
    duration: float
    kick_speed: float
    receiving_speed: float
    shooter: int
    receiver: int
    receive_mode: ReceiveMode
    preparation_time: float
    kick_vel: tuple[float, float, float]
    impact_time: float = 0.0

    @property
    def is_chip(self) -> bool:
        """True for a chip kick."""
        return self.kick is KickType.CHIP

    @property
    def length(self) -> float:
        """|target - source| [m]."""
        return float(np.hypot(self.target[0] - self.source[0], self.target[1] - self.source[1]))

    @property
    def direction(self) -> float:
        """Angle of target - source [rad]."""
        return float(np.arctan2(self.target[1] - self.source[1], self.target[0] - self.source[0]))


@dataclass(frozen=True, eq=False)
class PassBatch:
    """``n`` passes as arrays (struct of arrays); field meanings as in :class:`Pass`.

    Shapes: ``source``, ``target`` (n, 2); ``kick_vel`` (n, 3); ``shooter``, ``receiver`` (n,)
    int64; ``is_chip``, ``redirect`` (n,) bool; the remaining fields (n,) float64.
    """

    source: FloatArray
    target: FloatArray
    kick_vel: FloatArray
    kick_speed: FloatArray
    duration: FloatArray
    receiving_speed: FloatArray
    shooter: IntArray
    receiver: IntArray
    redirect: BoolArray
    preparation_time: FloatArray
    impact_time: FloatArray

    def __post_init__(self) -> None:
        n = self.source.shape[0]
        for key in self.__dataclass_fields__:
            arr = getattr(self, key)
            if arr.shape[0] != n:
                raise ValueError(f"PassBatch.{key} has {arr.shape[0]} rows, expected {n}")

    def __len__(self) -> int:
        return int(self.source.shape[0])

    @property
    def is_chip(self) -> BoolArray:
        """(n,) True where the kick is a chip (vz > 0)."""
        result: BoolArray = self.kick_vel[:, 2] > 0
        return result

    @property
    def length(self) -> FloatArray:
        """(n,) |target - source| [m]."""
        result: FloatArray = np.linalg.norm(self.target - self.source, axis=1)
        return result

    @classmethod
    def empty(cls) -> PassBatch:
        """A batch with no passes."""
        f = np.zeros(0)
        return cls(
            source=np.zeros((0, 2)),
            target=np.zeros((0, 2)),
            kick_vel=np.zeros((0, 3)),
            kick_speed=f,
            duration=f,
            receiving_speed=f,
            shooter=np.zeros(0, dtype=np.int64),
            receiver=np.zeros(0, dtype=np.int64),
            redirect=np.zeros(0, dtype=bool),
            preparation_time=f,
            impact_time=f,
        )

    def take(self, index: NDArray[np.integer] | NDArray[np.bool_] | Sequence[int]) -> PassBatch:
        """Sub-batch by integer indices or boolean mask."""
        idx = np.asarray(index)
        return PassBatch(**{k: getattr(self, k)[idx] for k in self.__dataclass_fields__})

    @classmethod
    def concat(cls, batches: Sequence[PassBatch]) -> PassBatch:
        """Concatenate batches in order."""
        if not batches:
            return cls.empty()
        return cls(
            **{
                k: np.concatenate([getattr(b, k) for b in batches])
                for k in cls.__dataclass_fields__
            }
        )

    def get(self, i: int) -> Pass:
        """The ``i``-th pass as a :class:`Pass`."""
        chip = bool(self.kick_vel[i, 2] > 0)
        return Pass(
            source=(float(self.source[i, 0]), float(self.source[i, 1])),
            target=(float(self.target[i, 0]), float(self.target[i, 1])),
            kick=KickType.CHIP if chip else KickType.STRAIGHT,
            duration=float(self.duration[i]),
            kick_speed=float(self.kick_speed[i]),
            receiving_speed=float(self.receiving_speed[i]),
            shooter=int(self.shooter[i]),
            receiver=int(self.receiver[i]),
            receive_mode=ReceiveMode.REDIRECT if self.redirect[i] else ReceiveMode.RECEIVE,
            preparation_time=float(self.preparation_time[i]),
            kick_vel=(
                float(self.kick_vel[i, 0]),
                float(self.kick_vel[i, 1]),
                float(self.kick_vel[i, 2]),
            ),
            impact_time=float(self.impact_time[i]),
        )

    def to_passes(self) -> list[Pass]:
        """All passes as :class:`Pass` objects."""
        return [self.get(i) for i in range(len(self))]

    @classmethod
    def from_passes(cls, passes: Sequence[Pass]) -> PassBatch:
        """Build a batch from :class:`Pass` objects."""
        if not passes:
            return cls.empty()
        return cls(
            source=np.array([p.source for p in passes], dtype=np.float64),
            target=np.array([p.target for p in passes], dtype=np.float64),
            kick_vel=np.array([p.kick_vel for p in passes], dtype=np.float64),
            kick_speed=np.array([p.kick_speed for p in passes], dtype=np.float64),
            duration=np.array([p.duration for p in passes], dtype=np.float64),
            receiving_speed=np.array([p.receiving_speed for p in passes], dtype=np.float64),
            shooter=np.array([p.shooter for p in passes], dtype=np.int64),
            receiver=np.array([p.receiver for p in passes], dtype=np.int64),
            redirect=np.array([p.receive_mode is ReceiveMode.REDIRECT for p in passes], dtype=bool),
            preparation_time=np.array([p.preparation_time for p in passes], dtype=np.float64),
            impact_time=np.array([p.impact_time for p in passes], dtype=np.float64),
        )


# --------------------------------------------------------------------------------------------
# Pass creation (spec §6) is implemented below this line.

"""The value types of a pass (paper §1.1): :class:`Pass`, the struct-of-arrays
:class:`PassBatch`, :class:`KickType`, :class:`ReceiveMode`, the creation parameters
:class:`PassCreationConfig`, the rejection codes and :class:`KickOrigin` (where and by whom the
next kick happens, spec §6.1, §7.1).

``Pass`` is the user-facing value object. ``PassBatch`` holds many passes as arrays so the
raters can work on all of them at once; ``PassBatch.to_passes()`` and
``PassBatch.from_passes()`` convert between the two. :mod:`heuristics.passes` builds them
(and re-exports every name here).
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from heuristics._types import BoolArray, FloatArray, IntArray
from heuristics.validation import check_numbers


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


# Names of the pass-creation rejections (spec §6.3, §8.4), in code order (code 0 = accepted).
CREATION_REJECTION_NAMES: tuple[str, ...] = (
    "PassDurationBelowMin",
    "ReceivingSpeedTooLow",
    "SourceEqualsTarget",
)
"""``reasons`` codes returned by :func:`create_passes`: 0 accepted, ``i >= 1`` is
``CREATION_REJECTION_NAMES[i - 1]``."""

ACCEPTED = 0
REJECT_DURATION = 1
REJECT_RECEIVING_SPEED = 2
REJECT_DEGENERATE = 3


@dataclass(frozen=True)
class PassCreationConfig:
    """Parameters of pass creation (spec §6.2–6.4). Speeds [m/s], times [s], angles [rad].

    The kick speed caps come from the shooter's :class:`~heuristics.world.RobotLimits`
    (``max_straight_kick`` 6.2, ``max_chip_kick`` 5.5), further capped by ``max_kick_speed``.
    """

    receiving_speed_straight: float = 3.2
    """Desired ball speed at the target for straight passes."""
    receiving_speed_chip: float = 2.5
    """Maximum ball (horizontal) speed at the target for chip passes."""
    min_receiving_speed: float = 0.1
    """Passes arriving slower than this are rejected."""
    touchdowns_for_passes: int = 6
    """Chip: the first kick speed puts touchdown number ``touchdowns_for_passes`` (0 = first)
    at the target."""
    chip_angle: float = float(np.pi / 4)
    """Chip elevation angle."""
    min_pass_duration: float = 1.0
    """Lower bound of the minimum pass duration computed by the pass creator (§6.4)."""
    receiver_preparation_time: float = 0.3
    """Extra time the receiver needs after reaching its spot (§6.4)."""
    max_redirect_angle: float = 1.2
    """Redirect (one-touch) below this angle between incoming ball and pass, else receive."""
    straight_duration_slack: float = 0.01
    """Straight passes may be this much shorter than the minimum duration (chips: no slack)."""
    max_kick_speed: float = 6.2
    """Global kick speed cap (rule-derived internal cap, spec §1.2 ``maxKickSpeed``)."""
    speed_tolerance: float = 5e-4
    """Final bracket width [m/s] of the bracketing search, used only where the closed form
    does not apply (a ball model whose roll deceleration is not below its slide deceleration)."""
    kick_speed_search: str = "vectorised"
    """``"vectorised"`` (default: closed-form speeds, vectorised over passes; the minimum
    duration search always ends on the side with ``duration >= min_duration``) or ``"brent"``
    (reference mode: the original's Brent minimisation of ``|T - T_min|`` with rel 1e-4 /
    abs 1e-3, one pass at a time; it may stop a hair below the minimum duration, which rejects
    such chips; spec §6.5 table)."""

    def __post_init__(self) -> None:
        if self.kick_speed_search not in ("vectorised", "brent"):
            raise ValueError(
                "PassCreationConfig.kick_speed_search must be 'vectorised' or 'brent', "
                f"got {self.kick_speed_search!r}"
            )
        check_numbers(self, exclude=("kick_speed_search",))
        check_numbers(self, "int >= 0", ("touchdowns_for_passes",))
        if not 0.0 < self.chip_angle < np.pi / 2:
            raise ValueError(
                f"PassCreationConfig.chip_angle must be in (0, pi/2) rad, got {self.chip_angle!r}"
            )
        positive = (
            "receiving_speed_straight",
            "receiving_speed_chip",
            "max_kick_speed",
            "speed_tolerance",
            "max_redirect_angle",
        )
        check_numbers(self, "> 0", positive)
        non_negative = (
            "min_receiving_speed",
            "min_pass_duration",
            "receiver_preparation_time",
            "straight_duration_slack",
        )
        check_numbers(self, ">= 0", non_negative)


_DEFAULT_CREATION = PassCreationConfig()


@dataclass(frozen=True)
class KickOrigin:
    """Where and by whom the next kick happens (spec §6.1, §7.1).

    Attributes:
        pos: (x, y) kick position [m]: the ball at rest, or the shooter's interception point on
            the rolling ball's trajectory.
        shooter: row index of the kicking robot in ``our_pos``.
        impact_time: time until the ball arrives at ``pos`` [s]; 0 for a ball at rest (the spec
            stores +inf there and uses ``impactTimeOrZero``; we store 0 and ``at_rest``).
        at_rest: True when the ball is kicked from rest (spec: impact time infinite, "reached").
    """

    pos: tuple[float, float]
    shooter: int
    impact_time: float = 0.0
    at_rest: bool = True

    def __post_init__(self) -> None:
        p = np.asarray(self.pos, dtype=np.float64)
        if p.shape != (2,) or not np.all(np.isfinite(p)):
            raise ValueError(f"KickOrigin.pos must be a finite (x, y) pair, got {self.pos!r}")
        object.__setattr__(self, "pos", (float(p[0]), float(p[1])))
        if not np.isfinite(self.impact_time) or self.impact_time < 0:
            raise ValueError(
                f"KickOrigin.impact_time must be finite and >= 0, got {self.impact_time!r}"
            )

    @property
    def pos_array(self) -> FloatArray:
        """``pos`` as a (2,) array [m]."""
        return np.array(self.pos, dtype=np.float64)

"""A pass per paper §1.1, a struct-of-arrays batch of passes, and how passes are built (spec §6).

``Pass`` is the user-facing value object. ``PassBatch`` holds many passes as arrays so the
raters can work on all of them at once (vectorised across passes); ``PassBatch.to_passes()``
and ``PassBatch.from_passes()`` convert between the two.

Building passes (below the marker line):

* :func:`create_pass` (one pass, DESIGN.md contract) and :func:`create_passes` (many at once,
  no Python loop per pass) implement the PassFactory of spec §6.2–6.3: straight passes get the
  speed that arrives at 3.2 m/s, reduced until the ball needs the minimum duration; chips the
  speed of touchdown 6 at the target, reduced to arrive at <= 2.5 m/s, then until the minimum
  duration. Rejections: ``duration + 0.01 < min_duration`` (straight), ``duration <
  min_duration`` (chip), receiving speed < 0.1 m/s (includes targets the ball never reaches).
* :func:`create_passes_to_targets` is the PassCreator of spec §6.4 (minimum duration from the
  receiver's bang-bang time, preparation time from the shooter's rotation, receive mode from
  the redirect angle), a straight and a chip pass per target.
* :class:`KickOrigin` is where and by whom the next kick happens (spec §6.1, §7.1).

The kick-speed searches are closed-form (straight: one quadratic; chip: per hop phase) instead
of the reference's Brent minimisation; results agree with the spec §6.5 table to ~1e-3 and
never undercut the minimum duration. Brent stops a hair below it in two cells of that table,
which rejects those chips (no slack); ``PassCreationConfig(kick_speed_search="brent")``
reproduces the table exactly, including those rejections.

Speed: with the closed forms (the default) the batch creators evaluate them per pass in
compiled loops (:mod:`heuristics._passes_kernels`, numba; same formulas and order of
operations as the array functions here, which the tests compare them with).
"""

from __future__ import annotations

import enum
import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics._passes_kernels import kick_speeds_kernel, passes_to_targets_kernel
from heuristics.ball import BallParams
from heuristics.bang_bang import _rotation_time_trusted, bang_bang_2d_time
from heuristics.geometry import BALL_RADIUS
from heuristics.validation import check_numbers
from heuristics.world import WorldState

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


# --------------------------------------------------------------------------------------------
# Vectorised travel time / arrival speed of a kick, many (distance, speed) pairs at once.
#
# The kick-speed searches below evaluate the ball model for every candidate pass in every
# bisection step. Building trajectory objects of ``heuristics.ball`` per step would dominate the
# frame budget, so the two ball models are evaluated here in closed form (same equations as
# spec §2.2–2.3 and §3.2–3.3 for a kick without spin; tests cross-check against ball.py).

_MAX_HOPS = 40


_DEFAULT_BALL = BallParams()


def _ball_params(ball: BallParams | None) -> BallParams:
    return _DEFAULT_BALL if ball is None else ball


def flat_travel(
    distance: FloatArray, kick_speed: FloatArray, ball: BallParams | None = None
) -> tuple[FloatArray, FloatArray]:
    """Travel time to ``distance`` and ball speed there, for straight kicks without spin.

    Args:
        distance: (n,) distances from the kick point [m], >= 0.
        kick_speed: (n,) initial ball speeds [m/s], >= 0.
        ball: ball model parameters (default: :class:`~heuristics.ball.BallParams`).

    Returns:
        ``(time (n,) [s], speed (n,) [m/s])``; time is +inf and speed 0 where the ball stops
        before ``distance``.
    """
    p = _ball_params(ball)
    d = np.asarray(distance, dtype=np.float64)
    v0 = np.asarray(kick_speed, dtype=np.float64)
    a_s, a_r, inertia = p.acc_slide, p.acc_roll, p.inertia_distribution
    k_s = 1.0 / (1.0 + inertia)
    t_switch = v0 * inertia / ((1.0 + inertia) * -a_s)
    v_switch = v0 * k_s
    d_switch = 0.5 * (v0 + v_switch) * t_switch
    d_rest = d_switch + v_switch * v_switch / (-2.0 * a_r)
    sliding = d < d_switch
    with np.errstate(invalid="ignore", divide="ignore"):
        q_s = np.sqrt(np.maximum(v0 * v0 + 2.0 * a_s * d, 0.0))
        t_slide = (q_s - v0) / a_s
        rem = d - d_switch
        q_r = np.sqrt(np.maximum(v_switch * v_switch + 2.0 * a_r * rem, 0.0))
        t_roll = t_switch + (q_r - v_switch) / a_r
    reach = d <= d_rest
    time = np.where(sliding, t_slide, np.where(reach, t_roll, np.inf))
    speed = np.where(sliding, q_s, np.where(reach, q_r, 0.0))
    time = np.where(d <= 0, 0.0, time)
    speed = np.where(d <= 0, v0, speed)
    return time, speed


@functools.lru_cache(maxsize=32)
def _chip_tables(ball: BallParams, chip_angle: float) -> tuple[FloatArray, ...]:
    """Per unit kick speed: hop thresholds, cumulative hop times/distances, hop xy speeds.

    A chip's hop ``i`` has vertical speed ``v sin(a) dz^i``: its duration scales with ``v``,
    its length with ``v²``; it is a real hop while ``v`` exceeds ``v_threshold[i]``.
    """
    if not 0.0 <= ball.chip_damping_z < 1.0:
        raise ValueError(f"BallParams.chip_damping_z must be in [0, 1), got {ball.chip_damping_z}")
    i = np.arange(_MAX_HOPS + 1, dtype=np.float64)
    damp_z = ball.chip_damping_z**i
    damp_xy = np.ones(_MAX_HOPS + 1)
    damp_xy[1:] = ball.chip_damping_xy_first_hop * ball.chip_damping_xy_other_hops ** i[:-1]
    sin_a, cos_a = np.sin(chip_angle), np.cos(chip_angle)
    g = ball.gravity
    with np.errstate(divide="ignore"):
        v_threshold = np.sqrt(2.0 * g * ball.min_hop_height) / (sin_a * damp_z)
    hop_time = 2.0 * sin_a * damp_z / g
    hop_speed = cos_a * damp_xy
    cum_time = np.concatenate([[0.0], np.cumsum(hop_time)])[: _MAX_HOPS + 1]
    cum_dist = np.concatenate([[0.0], np.cumsum(hop_speed * hop_time)])[: _MAX_HOPS + 1]
    for arr in (v_threshold, cum_time, cum_dist, hop_speed):
        arr.setflags(write=False)
    return v_threshold, cum_time, cum_dist, hop_speed


_LAST_CHIP_TABLES: list[tuple[BallParams, float, tuple[FloatArray, ...]]] = []


def _chip_tables_of(ball: BallParams, chip_angle: float) -> tuple[FloatArray, ...]:
    """:func:`_chip_tables` with a one-entry identity cache in front (the pipeline asks for the
    same ball object several times per frame; hashing the dataclass costs more than the look-up).
    """
    if _LAST_CHIP_TABLES:
        last_ball, last_angle, tables = _LAST_CHIP_TABLES[0]
        if last_ball is ball and last_angle == chip_angle:
            return tables
    tables = _chip_tables(ball, chip_angle)
    _LAST_CHIP_TABLES[:] = [(ball, chip_angle, tables)]
    return tables


def chip_travel(
    distance: FloatArray,
    kick_speed: FloatArray,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> tuple[FloatArray, FloatArray]:
    """Travel time to the horizontal ``distance`` and horizontal ball speed there (chip kicks).

    Hops lower than ``min_hop_height`` are rolled (no sliding phase), spec §3.2.

    Args:
        distance: (n,) horizontal distances from the kick point [m], >= 0.
        kick_speed: (n,) initial 3-D ball speeds [m/s], >= 0.
        ball: ball model parameters.
        chip_angle: elevation [rad].

    Returns:
        ``(time (n,) [s], speed (n,) [m/s])``; +inf / 0 where the ball stops short.
    """
    p = _ball_params(ball)
    d = np.asarray(distance, dtype=np.float64)
    v = np.maximum(np.asarray(kick_speed, dtype=np.float64), 1e-12)
    v_thr, cum_t, cum_d, hop_v = _chip_tables_of(p, float(chip_angle))
    # real hops (higher than min_hop_height), and the hop in which the ball passes d
    n_hops = np.minimum(np.searchsorted(v_thr, v), _MAX_HOPS)
    hop = np.minimum(np.searchsorted(cum_d, d / (v * v), side="right") - 1, n_hops)
    speed = v * hop_v[hop]
    rem = d - v * v * cum_d[hop]
    t_start = v * cum_t[hop]
    rolling = hop == n_hops
    a_r = p.acc_roll
    q2 = speed * speed + 2.0 * a_r * rem
    reach = q2 >= 0.0
    q = np.sqrt(np.where(reach, q2, 0.0))
    t_roll = t_start + (q - speed) / a_r
    time = np.where(rolling, np.where(reach, t_roll, np.inf), t_start + rem / speed)
    speed = np.where(rolling, q, speed)
    return time, speed


def kick_travel(
    distance: FloatArray,
    kick_speed: FloatArray,
    chip: BoolArray,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> tuple[FloatArray, FloatArray]:
    """:func:`flat_travel` or :func:`chip_travel` per row (``chip`` (n,) bool)."""
    d = np.asarray(distance, dtype=np.float64)
    v = np.asarray(kick_speed, dtype=np.float64)
    c = np.asarray(chip, dtype=bool)
    t_f, s_f = flat_travel(d, v, ball)
    if not c.any():
        return t_f, s_f
    t_c, s_c = chip_travel(d, v, ball, chip_angle)
    return np.where(c, t_c, t_f), np.where(c, s_c, s_f)


def flat_speed_for_distance(
    distance: FloatArray, end_speed: FloatArray, ball: BallParams | None = None
) -> FloatArray:
    """Straight kick speed [m/s] arriving with ``end_speed`` after ``distance`` (spec §2.4)."""
    p = _ball_params(ball)
    d = np.asarray(distance, dtype=np.float64)
    ve = np.asarray(end_speed, dtype=np.float64)
    a_s, a_r = p.acc_slide, p.acc_roll
    k_s = 1.0 / (1.0 + p.inertia_distribution)
    v0 = np.sqrt(ve * ve - 2.0 * a_s * d)
    rolling = k_s * v0 > ve
    v_roll = np.sqrt((a_s * ve * ve - 2.0 * a_r * a_s * d) / (a_s * k_s**2 - a_r * k_s**2 + a_r))
    result: FloatArray = np.where(rolling, v_roll, v0)
    return result


def chip_speed_for_touchdown(
    distance: FloatArray,
    touchdown: int,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> FloatArray:
    """Chip kick speed [m/s] whose touchdown number ``touchdown`` (0 = first) is at
    ``distance`` (spec §3.4; ignores the minimum hop height like the original)."""
    p = _ball_params(ball)
    i = np.arange(touchdown + 1, dtype=np.float64)
    damp_xy = np.ones(touchdown + 1)
    damp_xy[1:] = p.chip_damping_xy_first_hop * p.chip_damping_xy_other_hops ** i[:-1]
    f = float(np.sum(damp_xy * p.chip_damping_z**i))
    d = np.asarray(distance, dtype=np.float64)
    result: FloatArray = np.sqrt(
        d * p.gravity / 2.0 / (f * np.cos(chip_angle) * np.sin(chip_angle))
    )
    return result


_GRID_POINTS = 32


def _bisect_speed(
    lo: FloatArray,
    hi: FloatArray,
    keep_lower: Callable[[FloatArray], BoolArray],
    tolerance: float,
) -> tuple[FloatArray, FloatArray]:
    """Vectorised bracketing search on kick speed (a substitute for the spec's Brent, §6.2).

    ``keep_lower(v)`` is True at ``lo`` and False at ``hi``. Each round splits every bracket
    into ``_GRID_POINTS`` parts, evaluates all interior points in one call and keeps the part
    after the *last* True point (so the result is the largest speed found that satisfies the
    predicate). Returns ``(lo, hi)`` with ``keep_lower(lo)`` True (or ``lo`` unchanged) and
    ``hi - lo <= tolerance``.
    """
    n = lo.shape[0]
    if n == 0:
        return lo, hi
    # The round count must not depend on the other rows of the batch, so that a pass gets the
    # same speed whatever else is created with it: bracket widths up to 16 m/s share one count.
    width = max(float(np.max(hi - lo)), 16.0)
    rounds = int(np.ceil(np.log(width / tolerance) / np.log(_GRID_POINTS)))
    frac = np.linspace(0.0, 1.0, _GRID_POINTS + 1)
    index = np.arange(_GRID_POINTS + 1)
    rows = np.arange(n)
    for _ in range(rounds):
        pts = lo[:, None] + (hi - lo)[:, None] * frac
        ok = np.empty((n, _GRID_POINTS + 1), dtype=bool)
        ok[:, 0] = True
        ok[:, -1] = False
        ok[:, 1:-1] = keep_lower(pts[:, 1:-1].reshape(-1)).reshape(n, _GRID_POINTS - 1)
        last = np.max(np.where(ok, index, 0), axis=1)
        lo, hi = pts[rows, last], pts[rows, last + 1]
    return lo, hi


_GOLDEN = 0.5 * (3.0 - np.sqrt(5.0))


def _brent_min(
    f: Callable[[float], float], upper: float, rel: float = 1e-4, abs_: float = 1e-3
) -> float:
    """Brent minimisation of ``f`` on ``[0, upper]`` starting at ``upper`` (reference mode).

    Golden-section and parabolic steps with tolerance ``rel·|x| + abs`` as in the reference's
    optimiser (spec §6.2, §15); more than 100 evaluations give 0 (an invalid speed).
    """
    a, b = 0.0, upper
    x = v = w = upper
    d = e = 0.0
    fx = fv = fw = f(x)
    best_x, best_f = x, fx
    evaluations = 1
    while True:
        m = 0.5 * (a + b)
        tol1 = rel * abs(x) + abs_
        tol2 = 2.0 * tol1
        if abs(x - m) <= tol2 - 0.5 * (b - a):
            return best_x
        golden = True
        if abs(e) > tol1:
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0:
                p = -p
            else:
                q = -q
            r, e = e, d
            if p > q * (a - x) and p < q * (b - x) and abs(p) < abs(0.5 * q * r):
                golden = False
                d = p / q
                u = x + d
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if x <= m else -tol1
        if golden:
            e = b - x if x < m else a - x
            d = _GOLDEN * e
        u = x + (d if abs(d) >= tol1 else (tol1 if d >= 0 else -tol1))
        fu = f(u)
        evaluations += 1
        if evaluations > 100:
            return 0.0
        if fu < best_f:
            best_x, best_f = u, fu
        if fu <= fx:
            if u < x:
                b = x
            else:
                a = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v in (x, w):
                v, fv = u, fu


def _brent_speeds(
    distance: FloatArray,
    desired: FloatArray,
    goal: FloatArray,
    travel: Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]],
    use_speed: bool,
) -> FloatArray:
    """Reference mode: per pass, Brent-minimise ``|T(v) - goal|`` (or ``|v_end(v) - goal|``)."""
    out = np.empty_like(desired)
    for i in range(desired.shape[0]):
        d_i = distance[i : i + 1]
        target = float(goal[i])

        def objective(v: float, d_i: FloatArray = d_i, target: float = target) -> float:
            t, s = travel(d_i, np.array([v]))
            return abs(float((s if use_speed else t)[0]) - target)

        out[i] = _brent_min(objective, float(desired[i]))
    return out


def _min_travel(
    distance: FloatArray,
    desired: FloatArray,
    min_duration: FloatArray,
    travel: Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]],
    tolerance: float,
    brent: bool = False,
) -> FloatArray:
    """Spec §6.2 ``minTravel``: ``desired`` if the ball needs >= ``min_duration`` with it, else
    the (largest) speed with travel time ``min_duration``.

    Where no speed gives that duration (slower kicks stop short before reaching it) the result is
    the slowest speed that still arrives, which the duration check then rejects.
    """
    t_desired, _ = travel(distance, desired)
    speed = desired.copy()
    slow = t_desired < min_duration
    if not slow.any():
        return speed
    d, t_min = distance[slow], min_duration[slow]
    if brent:
        speed[slow] = _brent_speeds(d, desired[slow], t_min, travel, use_speed=False)
        return speed

    d_rep = np.repeat(d, _GRID_POINTS - 1)
    t_rep = np.repeat(t_min, _GRID_POINTS - 1)

    def long_enough(v: FloatArray) -> BoolArray:
        t, _ = travel(d_rep, v)
        result: BoolArray = t >= t_rep
        return result

    lo, hi = _bisect_speed(np.zeros_like(d), desired[slow], long_enough, tolerance)
    t_lo, _ = travel(d, lo)
    speed[slow] = np.where(np.isfinite(t_lo), lo, hi)
    return speed


def _max_end(
    distance: FloatArray,
    desired: FloatArray,
    max_end_speed: float,
    travel: Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]],
    tolerance: float,
    brent: bool = False,
) -> FloatArray:
    """Spec §6.2 ``maxEnd``: the largest speed <= ``desired`` arriving at <= ``max_end_speed``."""
    _, v_end = travel(distance, desired)
    speed = desired.copy()
    fast = v_end > max_end_speed
    if not fast.any():
        return speed
    d = distance[fast]
    if brent:
        goal = np.full(d.shape, max_end_speed)
        speed[fast] = _brent_speeds(d, desired[fast], goal, travel, use_speed=True)
        return speed

    d_rep = np.repeat(d, _GRID_POINTS - 1)

    def slow_enough(v: FloatArray) -> BoolArray:
        _, s = travel(d_rep, v)
        result: BoolArray = s <= max_end_speed
        return result

    lo, _ = _bisect_speed(np.zeros_like(d), desired[fast], slow_enough, tolerance)
    speed[fast] = lo
    return speed


def _as_shape(value: ArrayLike, shape: tuple[int, ...]) -> FloatArray:
    """``value`` as float64 broadcast to ``shape`` (no copy when it has that shape already)."""
    arr = np.asarray(value, dtype=np.float64)
    return arr if arr.shape == shape else np.broadcast_to(arr, shape)


def _filled(value: FloatArray, shape: tuple[int, ...]) -> FloatArray:
    """``value`` broadcast into a new array of ``shape`` (the same values as
    ``np.broadcast_to``, without its Python-level cost on small arrays)."""
    out = np.empty(shape)
    out[...] = value
    return out


def straight_kick_speed(
    distance: FloatArray,
    min_duration: FloatArray,
    max_kick_speed: FloatArray | float,
    config: PassCreationConfig | None = None,
    ball: BallParams | None = None,
) -> FloatArray:
    """Straight pass kick speed [m/s] (spec §6.2 ``KickSpeedFactory.straight``), vectorised.

    The speed that arrives at ``receiving_speed_straight`` after ``distance``, reduced until the
    ball needs at least ``min_duration``, capped at ``max_kick_speed``. All arrays (n,).
    """
    cfg = config or _DEFAULT_CREATION
    d = np.asarray(distance, dtype=np.float64)
    desired = flat_speed_for_distance(d, np.full_like(d, cfg.receiving_speed_straight), ball)

    def travel(dd: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        return flat_travel(dd, v, ball)

    t_min = _as_shape(min_duration, d.shape)
    p = _ball_params(ball)
    if cfg.kick_speed_search == "brent" or p.acc_roll <= p.acc_slide:
        # (the closed form assumes rolling decelerates less than sliding, as real balls do)
        brent = cfg.kick_speed_search == "brent"
        v = _min_travel(d, desired, t_min, travel, cfg.speed_tolerance, brent=brent)
    elif np.any(t_min > 0):
        v = _flat_min_travel(d, desired, t_min, p)
    else:
        v = desired
    result: FloatArray = np.minimum(v, max_kick_speed)
    return result


def _flat_min_travel(
    distance: FloatArray, desired: FloatArray, min_duration: FloatArray, ball: BallParams
) -> FloatArray:
    """Closed-form ``minTravel`` for straight kicks (spec §6.2; no search needed).

    Travel time falls strictly with kick speed, so ``T(v) = T_min`` has one solution: with the
    ball still sliding at ``T_min`` (``d = v t + a_s t²/2``), or rolling (a quadratic in ``v``,
    see below). Rows whose ``desired`` speed already takes long enough keep it; rows where no
    speed takes ``T_min`` (slower kicks stop short first) keep ``desired`` and are rejected.
    """
    d, t = distance, min_duration
    a_s, a_r, inertia = ball.acc_slide, ball.acc_roll, ball.inertia_distribution
    k_s = 1.0 / (1.0 + inertia)
    c = inertia / ((1.0 + inertia) * -a_s)  # t_switch = c v
    safe_t = np.where(t > 0, t, 1.0)
    v_slide = (d - 0.5 * a_s * t * t) / safe_t
    slide_ok = t <= c * v_slide
    # rolling at t: d = (1 + k_s) c v²/2 + k_s v tau + a_r tau²/2 with tau = t - c v
    qa = 0.5 * c * (1.0 - k_s) + 0.5 * a_r * c * c
    qb = t * (k_s - a_r * c)
    qc = 0.5 * a_r * t * t - d
    disc = qb * qb - 4.0 * qa * qc
    v_roll = (-qb + np.sqrt(np.maximum(disc, 0.0))) / (2.0 * qa)
    tau = t - c * v_roll
    roll_ok = (disc >= 0) & (tau >= 0) & (tau <= k_s * v_roll / -a_r + 1e-12)
    solved = np.where(slide_ok, v_slide, np.where(roll_ok, v_roll, np.inf))
    t_desired, _ = flat_travel(d, desired, ball)
    need = (t_desired < t) & np.isfinite(solved)
    # the solution has T == T_min up to rounding; nudge it to the slow (long enough) side
    result: FloatArray = np.where(need, np.minimum(solved * (1.0 - 1e-12), desired), desired)
    return result


def chip_kick_speed(
    distance: FloatArray,
    min_duration: FloatArray,
    max_kick_speed: FloatArray | float,
    config: PassCreationConfig | None = None,
    ball: BallParams | None = None,
) -> FloatArray:
    """Chip pass kick speed [m/s] (spec §6.2 ``KickSpeedFactory.chip``), vectorised.

    Touchdown ``touchdowns_for_passes`` at the target, slowed to arrive at most at
    ``receiving_speed_chip``, then slowed until the ball needs ``min_duration``; capped.
    """
    return _chip_kick(distance, min_duration, max_kick_speed, config, ball)[0]


def _chip_kick(
    distance: FloatArray,
    min_duration: FloatArray,
    max_kick_speed: FloatArray | float,
    config: PassCreationConfig | None,
    ball: BallParams | None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`chip_kick_speed` plus the travel time and arrival speed of the result."""
    cfg = config or _DEFAULT_CREATION
    p = _ball_params(ball)
    d = np.asarray(distance, dtype=np.float64)
    v = chip_speed_for_touchdown(d, cfg.touchdowns_for_passes, p, cfg.chip_angle)
    t_min = _as_shape(min_duration, d.shape)
    if cfg.kick_speed_search == "brent":

        def travel(dd: FloatArray, vv: FloatArray) -> tuple[FloatArray, FloatArray]:
            return chip_travel(dd, vv, p, cfg.chip_angle)

        v = _max_end(d, v, cfg.receiving_speed_chip, travel, cfg.speed_tolerance, brent=True)
        v = _min_travel(d, v, t_min, travel, cfg.speed_tolerance, brent=True)
        v = np.minimum(v, max_kick_speed)
        t, s = travel(d, v)
        return v, t, s
    t, s = chip_travel(d, v, p, cfg.chip_angle)
    goal_speed = np.full(d.shape, cfg.receiving_speed_chip)
    v, t, s = _chip_search(d, v, t, s, goal_speed, p, cfg.chip_angle, "speed")
    v, t, s = _chip_search(d, v, t, s, t_min, p, cfg.chip_angle, "time")
    capped = v > max_kick_speed
    if np.any(capped):
        v = np.minimum(v, max_kick_speed)
        t_c, s_c = chip_travel(d[capped], v[capped], p, cfg.chip_angle)
        t, s = t.copy(), s.copy()
        t[capped], s[capped] = t_c, s_c
    return v, t, s


def _chip_search(
    distance: FloatArray,
    desired: FloatArray,
    t_desired: FloatArray,
    s_desired: FloatArray,
    goal: FloatArray,
    ball: BallParams,
    chip_angle: float,
    quantity: str,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Chip ``maxEnd`` (``quantity="speed"``: largest speed <= ``desired`` arriving at most at
    ``goal`` m/s) or ``minTravel`` (``"time"``: largest speed <= ``desired`` needing at least
    ``goal`` s), in closed form. ``t_desired``, ``s_desired``: travel time and arrival speed at
    ``desired``. Returns the speeds and their travel times and arrival speeds, all (n,).

    With the hop structure fixed, a chip's horizontal speed in hop ``j`` is ``v h_j``, the hop
    starts at time ``v T_j`` and distance ``v² D_j``; the rolling phase after ``N`` hops follows
    the roll deceleration. ``T(v) = goal`` is then linear/quadratic in ``v`` per phase, and
    ``v_end(v) = goal`` has one root per phase. The answer is the largest candidate that is a
    true solution or a point where the quantity jumps (hop count changes at the hop-height
    thresholds; the target leaving a hop at ``v = sqrt(d / D_j)``), each checked by evaluating
    the model at the candidate moved a hair (1e-10 relative) to the slow side. Rows without a
    candidate keep ``desired`` (no speed reaches the goal; such chips are rejected later).
    """
    need = t_desired < goal if quantity == "time" else s_desired > goal
    if not need.any():
        return desired, t_desired, s_desired
    idx = np.flatnonzero(need)
    dd, vd, g = distance[idx], desired[idx], goal[idx]
    v_thr, cum_t, cum_d, hop_v = _chip_tables_of(ball, float(chip_angle))
    j_max = min(int(np.searchsorted(v_thr, float(vd.max()))) + 1, _MAX_HOPS)
    j = np.arange(j_max + 1)
    h, ct, cd = hop_v[j], cum_t[j], cum_d[j]
    a_r = ball.acc_roll
    dc, gc = dd[:, None], g[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        if quantity == "time":
            # in air, hop j: (T_j h_j - D_j) v² - t h_j v + d = 0
            qb = -gc * h
            air = _quadratic_roots(_filled(ct * h - cd, qb.shape), qb, dc + 0.0 * qb)
            # rolling after N hops: tau = t - T_N v, d - D_N v² = h_N v tau + a_r tau²/2
            rb = gc * (h - a_r * ct)
            ra = _filled(cd - h * ct + 0.5 * a_r * ct * ct, rb.shape)
            roll = _quadratic_roots(ra, rb, 0.5 * a_r * gc * gc - dc + 0.0 * rb)
        else:
            air = gc / h
            roll = np.sqrt((gc * gc - 2.0 * a_r * dc) / (h * h - 2.0 * a_r * cd))
        leave = np.sqrt(dc / cd[1:])
    exact = np.concatenate([air, roll], axis=1)
    jumps = np.concatenate([_filled(v_thr[j], (dd.shape[0], j.shape[0])), leave], axis=1)
    cand = np.concatenate([exact, jumps], axis=1) * (1.0 - 1e-10)
    rows, cols = cand.shape
    usable = np.isfinite(cand) & (cand > 0) & (cand <= vd[:, None])
    flat_v = np.where(usable, cand, 1.0).ravel()
    t_c, s_c = chip_travel(np.repeat(dd, cols), flat_v, ball, chip_angle)
    t_c, s_c = t_c.reshape(rows, cols), s_c.reshape(rows, cols)
    is_exact = np.arange(cols) < exact.shape[1]
    # (the 1e-10 nudge moves T by up to ~1e-8 near the reach limit; wrong-phase roots are far)
    tol = 1e-6 * np.maximum(1.0, gc)
    if quantity == "time":
        ok = np.isfinite(t_c) & (t_c >= gc) & (~is_exact | (t_c - gc <= tol))
    else:
        ok = (s_c <= gc) & (~is_exact | (gc - s_c <= tol))
    ok &= usable
    pick = np.argmax(np.where(ok, cand, -np.inf), axis=1)
    found = ok[np.arange(rows), pick]
    v_out, t_out, s_out = desired.copy(), t_desired.copy(), s_desired.copy()
    sel, col = idx[found], pick[found]
    v_out[sel] = cand[found, col]
    t_out[sel] = t_c[found, col]
    s_out[sel] = s_c[found, col]
    return v_out, t_out, s_out


def _quadratic_roots(a: FloatArray, b: FloatArray, c: FloatArray) -> FloatArray:
    """Both real roots of ``a x² + b x + c = 0`` (NaN where none; the linear root if a = 0),
    shape ``a.shape[:-1] + (2 a.shape[-1],)``."""
    disc = b * b - 4.0 * a * c
    sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
    # numerically stable form: q = -(b + sign(b) sqrt(disc)) / 2, roots q / a and c / q
    q = -0.5 * (b + np.where(b >= 0, 1.0, -1.0) * sq)
    linear = np.abs(a) < 1e-14
    r1 = np.where(linear, -c / np.where(b != 0, b, np.nan), q / np.where(linear, 1.0, a))
    r2 = np.where(q != 0, c / q, np.nan)
    return np.concatenate([r1, np.where(linear, np.nan, r2)], axis=-1)


def redirect_angle(
    sender: ArrayLike, receiver_pos: ArrayLike, receiver_target: ArrayLike
) -> FloatArray:
    """Angle between the incoming ball and the outgoing pass at the receiver (spec §6.4) [rad].

    ``|angle(sender - receiver_pos, receiver_target - receiver_pos)|`` in [0, pi]; pi where one
    of the vectors is (nearly) zero, so a ball at rest at the kick point means RECEIVE.
    Arrays (..., 2) broadcast; result (...).
    """
    pos = np.asarray(receiver_pos, dtype=np.float64)
    a = np.asarray(sender, dtype=np.float64) - pos
    b = np.asarray(receiver_target, dtype=np.float64) - pos
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = np.sum(a * b, axis=-1)
    angle = np.abs(np.arctan2(cross, dot))
    zero = (np.linalg.norm(a, axis=-1) < 1e-6) | (np.linalg.norm(b, axis=-1) < 1e-6)
    result: FloatArray = np.where(zero, np.pi, angle)
    return result


def _index_array(value: ArrayLike, n: int, count: int, name: str) -> IntArray:
    arr = np.asarray(value)
    if arr.ndim == 0:
        arr = np.full(n, arr)
    if arr.shape != (n,) or (arr.size and not np.issubdtype(arr.dtype, np.integer)):
        raise ValueError(
            f"{name} must be robot indices of shape ({n},), got {arr.shape} {arr.dtype}"
        )
    if arr.size and (arr.min() < 0 or arr.max() >= count):
        raise ValueError(f"{name} must be valid rows of our_pos (0..{count - 1}), got {arr}")
    return arr.astype(np.int64)


def _float_array(value: ArrayLike, n: int, name: str, minimum: float = 0.0) -> FloatArray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)) or (arr.size and arr.min() < minimum):
        raise ValueError(f"{name} must be finite and >= {minimum}, got {arr}")
    return arr


def create_passes(
    world: WorldState,
    sources: ArrayLike,
    targets: ArrayLike,
    shooters: ArrayLike,
    receivers: ArrayLike,
    kicks: ArrayLike,
    min_durations: ArrayLike,
    preparation_times: ArrayLike,
    impact_times: ArrayLike = 0.0,
    config: PassCreationConfig | None = None,
    *,
    ball: BallParams | None = None,
    redirect: ArrayLike | None = None,
) -> tuple[PassBatch, NDArray[np.int8]]:
    """Build ``n`` passes at once (spec §6.2–6.3, ``PassFactory``), vectorised over passes.

    Args:
        world: the snapshot (kick speed caps from ``world.our_limits``; ball position for the
            receive mode).
        sources, targets: (n, 2) kick and reception points [m].
        shooters, receivers: (n,) robot rows of ``our_pos`` (scalars broadcast).
        kicks: (n,) ``KickType`` values (0 straight, 1 chip) or bools (True = chip).
        min_durations: (n,) minimum ball travel times [s].
        preparation_times: (n,) times before the kick [s] (stored in the pass).
        impact_times: (n,) time until the ball reaches ``sources`` (0 at rest) [s] (stored).
        config: creation parameters.
        ball: ball model parameters.
        redirect: (n,) bool receive modes; ``None`` decides by the redirect angle of the current
            ball position (spec §6.4: REDIRECT below ``max_redirect_angle``).

    Returns:
        ``(batch, reasons)``: the accepted passes in input order, and (n,) int8 codes (0 =
        accepted, ``i >= 1``: ``CREATION_REJECTION_NAMES[i - 1]``). Straight passes are rejected
        when ``duration + straight_duration_slack < min_duration``, chips when ``duration <
        min_duration``; both when the receiving speed is below ``min_receiving_speed`` (which
        includes targets the ball never reaches).
    """
    cfg = config or _DEFAULT_CREATION
    src = np.asarray(sources, dtype=np.float64)
    tgt = np.asarray(targets, dtype=np.float64)
    if src.ndim != 2 or src.shape[1] != 2 or not np.all(np.isfinite(src)):
        raise ValueError(f"sources must be finite points of shape (n, 2), got {src.shape}")
    n = src.shape[0]
    if tgt.shape != (n, 2) or not np.all(np.isfinite(tgt)):
        raise ValueError(f"targets must be finite points of shape ({n}, 2), got {tgt.shape}")
    shooter = _index_array(shooters, n, world.n_ours, "shooters")
    receiver = _index_array(receivers, n, world.n_ours, "receivers")
    kick_arr = np.asarray(kicks)
    if kick_arr.ndim == 0:
        kick_arr = np.full(n, kick_arr)
    if kick_arr.shape != (n,) or (kick_arr.size and not np.all((kick_arr == 0) | (kick_arr == 1))):
        raise ValueError(
            f"kicks must be ({n},) KickType values (0 straight, 1 chip) or bools, got {kick_arr}"
        )
    chip = kick_arr.astype(bool)
    min_dur = _float_array(min_durations, n, "min_durations")
    prep = _float_array(preparation_times, n, "preparation_times")
    impact = _float_array(impact_times, n, "impact_times")
    if redirect is None:
        redirect_arr = redirect_angle(world.ball_pos, src, tgt) < cfg.max_redirect_angle
    else:
        redirect_arr = np.asarray(redirect, dtype=bool)
        if redirect_arr.ndim == 0:
            redirect_arr = np.full(n, bool(redirect_arr))
        if redirect_arr.shape != (n,):
            raise ValueError(f"redirect must have shape ({n},), got {redirect_arr.shape}")
    return _create_passes_trusted(
        world, src, tgt, shooter, receiver, chip, min_dur, prep, impact, redirect_arr, cfg, ball
    )


def _create_passes_trusted(
    world: WorldState,
    src: FloatArray,
    tgt: FloatArray,
    shooter: IntArray,
    receiver: IntArray,
    chip: BoolArray,
    min_dur: FloatArray,
    prep: FloatArray,
    impact: FloatArray,
    redirect_arr: BoolArray,
    cfg: PassCreationConfig,
    ball: BallParams | None,
) -> tuple[PassBatch, NDArray[np.int8]]:
    """:func:`create_passes` for checked arrays (internal callers build them): ``src``,
    ``tgt`` finite (n, 2); ``shooter``, ``receiver`` int64 rows; ``chip``, ``redirect_arr``
    bool; ``min_dur``, ``prep``, ``impact`` finite >= 0, all (n,)."""
    n = src.shape[0]
    delta = tgt - src
    dist = np.hypot(delta[:, 0], delta[:, 1])
    cap_straight = min(cfg.max_kick_speed, world.our_limits.max_straight_kick)
    cap_chip = min(cfg.max_kick_speed, world.our_limits.max_chip_kick)
    speed, duration, recv_speed = np.zeros(n), np.zeros(n), np.zeros(n)
    p = _ball_params(ball)
    if cfg.kick_speed_search == "vectorised" and p.acc_roll > p.acc_slide:
        # the closed-form searches, one pass at a time in a compiled loop (same formulas)
        _kick_speeds_compiled(
            dist, chip, min_dur, cap_straight, cap_chip, cfg, p, speed, duration, recv_speed
        )
        straight_idx = chip_idx = np.zeros(0, dtype=np.intp)
    else:
        straight_idx = np.flatnonzero(~chip)
        chip_idx = np.flatnonzero(chip)
    if straight_idx.size:
        d_s = dist[straight_idx]
        v_s = straight_kick_speed(d_s, min_dur[straight_idx], cap_straight, cfg, ball)
        speed[straight_idx] = v_s
        duration[straight_idx], recv_speed[straight_idx] = flat_travel(d_s, v_s, ball)
    if chip_idx.size:
        v_c, t_c, s_c = _chip_kick(dist[chip_idx], min_dur[chip_idx], cap_chip, cfg, ball)
        speed[chip_idx], duration[chip_idx], recv_speed[chip_idx] = v_c, t_c, s_c

    slack = np.where(chip, 0.0, cfg.straight_duration_slack)
    reasons = np.zeros(n, dtype=np.int8)
    reasons[recv_speed < cfg.min_receiving_speed] = REJECT_RECEIVING_SPEED
    reasons[duration + slack < min_dur] = REJECT_DURATION
    reasons[dist < 1e-6] = REJECT_DEGENERATE

    keep = reasons == ACCEPTED
    unit = delta[keep] / np.where(dist[keep] > 0, dist[keep], 1.0)[:, None]
    v = speed[keep]
    horizontal = np.where(chip[keep], np.cos(cfg.chip_angle), 1.0) * v
    kick_vel = np.column_stack(
        [unit * horizontal[:, None], np.where(chip[keep], np.sin(cfg.chip_angle) * v, 0.0)]
    )
    batch = PassBatch(
        source=src[keep],
        target=tgt[keep],
        kick_vel=kick_vel,
        kick_speed=v,
        duration=duration[keep],
        receiving_speed=recv_speed[keep],
        shooter=shooter[keep],
        receiver=receiver[keep],
        redirect=redirect_arr[keep],
        preparation_time=prep[keep],
        impact_time=impact[keep],
    )
    return batch, reasons


def _kick_speeds_compiled(
    dist: FloatArray,
    chip: BoolArray,
    min_dur: FloatArray,
    cap_straight: float,
    cap_chip: float,
    cfg: PassCreationConfig,
    ball: BallParams,
    speed: FloatArray,
    duration: FloatArray,
    recv_speed: FloatArray,
) -> None:
    """Kick speeds, travel times and arrival speeds (n,) into the last three arrays, by
    :func:`heuristics._passes_kernels.kick_speeds_kernel`: the values of
    :func:`straight_kick_speed` + :func:`flat_travel` and :func:`_chip_kick` (closed forms)."""
    kick_speeds_kernel(
        np.ascontiguousarray(dist, dtype=np.float64),
        np.ascontiguousarray(chip, dtype=np.bool_),
        np.ascontiguousarray(min_dur, dtype=np.float64),
        *_kick_model_args(cfg, ball, cap_straight, cap_chip),
        speed,
        duration,
        recv_speed,
    )


_LAST_KICK_CONSTANTS: list[
    tuple[PassCreationConfig, BallParams, tuple[FloatArray, float, tuple[FloatArray, ...]]]
] = []


def _kick_model_args(
    cfg: PassCreationConfig, ball: BallParams, cap_straight: float, cap_chip: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The kick-model arguments the compiled kernels share, in their order: flat model, straight
    (receiving speed, cap), chip (factor, gravity, receiving speed, cap) and the chip tables
    (threshold, cumulative times, cumulative distances, hop speeds)."""
    flat, factor, (v_thr, cum_t, cum_d, hop_v) = _kick_constants(cfg, ball)
    return (
        flat,
        np.array([cfg.receiving_speed_straight, cap_straight]),
        np.array([factor, ball.gravity, cfg.receiving_speed_chip, cap_chip]),
        v_thr,
        cum_t,
        cum_d,
        hop_v,
    )


def _kick_constants(
    cfg: PassCreationConfig, ball: BallParams
) -> tuple[FloatArray, float, tuple[FloatArray, ...]]:
    """The kick-speed kernel's constants: the flat model (acc_slide, acc_roll, inertia), the
    denominator of :func:`chip_speed_for_touchdown` (in its order of operations) and the chip
    tables; behind a one-entry identity cache (both arguments are frozen)."""
    if _LAST_KICK_CONSTANTS:
        last_cfg, last_ball, constants = _LAST_KICK_CONSTANTS[0]
        if last_cfg is cfg and last_ball is ball:
            return constants
    n_td = cfg.touchdowns_for_passes
    i = np.arange(n_td + 1, dtype=np.float64)
    damp_xy = np.ones(n_td + 1)
    damp_xy[1:] = ball.chip_damping_xy_first_hop * ball.chip_damping_xy_other_hops ** i[:-1]
    f = float(np.sum(damp_xy * ball.chip_damping_z**i))
    factor = float(f * np.cos(cfg.chip_angle) * np.sin(cfg.chip_angle))
    flat = np.array([ball.acc_slide, ball.acc_roll, ball.inertia_distribution])
    constants = (flat, factor, _chip_tables_of(ball, float(cfg.chip_angle)))
    _LAST_KICK_CONSTANTS[:] = [(cfg, ball, constants)]
    return constants


def create_pass(
    world: WorldState,
    source: ArrayLike,
    target: ArrayLike,
    shooter: int,
    receiver: int,
    kick: KickType,
    min_duration: float,
    preparation_time: float,
    *,
    receive_mode: ReceiveMode | None = None,
    impact_time: float = 0.0,
    config: PassCreationConfig | None = None,
    ball: BallParams | None = None,
) -> Pass | None:
    """One pass (DESIGN.md contract; spec §6.2–6.3), or ``None`` when it is rejected.

    Args:
        world: the snapshot (kick speed caps, ball position for the receive mode).
        source, target: (2,) kick and reception points [m].
        shooter, receiver: rows of ``our_pos``.
        kick: ``KickType.STRAIGHT`` or ``KickType.CHIP``.
        min_duration: the ball must need at least this long [s] (straight: 0.01 s slack).
        preparation_time: time before the kick [s].
        receive_mode: ``None`` decides by the redirect angle (spec §6.4).
        impact_time: time until the ball reaches ``source`` [s] (0 at rest).
        config, ball: creation and ball parameters.

    See :func:`create_passes` for the many-passes version used by the pipeline.
    """
    if not isinstance(kick, KickType):
        raise ValueError(f"kick must be a KickType (STRAIGHT or CHIP), got {kick!r}")
    if receive_mode is not None and not isinstance(receive_mode, ReceiveMode):
        raise ValueError(f"receive_mode must be a ReceiveMode or None, got {receive_mode!r}")
    src = np.asarray(source, dtype=np.float64)
    tgt = np.asarray(target, dtype=np.float64)
    if src.shape != (2,) or tgt.shape != (2,):
        raise ValueError(f"source and target must have shape (2,), got {src.shape}, {tgt.shape}")
    for name, value in (("shooter", shooter), ("receiver", receiver)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise ValueError(f"{name} must be a robot index (int), got {value!r}")
    batch, _ = create_passes(
        world,
        src[None],
        tgt[None],
        np.array([shooter]),
        np.array([receiver]),
        np.array([int(kick)]),
        np.array([min_duration], dtype=np.float64),
        np.array([preparation_time], dtype=np.float64),
        np.array([impact_time], dtype=np.float64),
        config,
        ball=ball,
        redirect=None if receive_mode is None else np.array([receive_mode is ReceiveMode.REDIRECT]),
    )
    return batch.get(0) if len(batch) else None


# --------------------------------------------------------------------------------------------
# PassCreator (spec §6.4): minimum duration, preparation time and receive mode per target.


def receiver_arrival_times(
    world: WorldState, origin: ArrayLike, targets: ArrayLike, receivers: ArrayLike
) -> FloatArray:
    """Bang-bang time [s] each receiver needs to its reception spot (spec §6.4), (k,).

    The spot lies ``center_to_dribbler + BALL_RADIUS`` behind the target, seen from ``origin``,
    so the receiver's dribbler meets the ball at the target.
    """
    o = np.asarray(origin, dtype=np.float64)
    tgt = np.asarray(targets, dtype=np.float64)
    recv = np.asarray(receivers, dtype=np.int64)
    if tgt.shape[0] == 0:
        return np.zeros(0)
    away = tgt - o
    norm = np.hypot(away[:, 0], away[:, 1])
    unit = away / np.where(norm > 1e-9, norm, 1.0)[:, None]
    dest = tgt + unit * (world.our_limits.center_to_dribbler + BALL_RADIUS)
    lim = world.our_limits
    return bang_bang_2d_time(world.our_pos[recv], dest, world.our_vel[recv], lim.v_max, lim.acc_max)


def create_passes_to_targets(
    world: WorldState,
    origin: KickOrigin,
    targets: ArrayLike,
    receivers: ArrayLike,
    config: PassCreationConfig | None = None,
    *,
    ball: BallParams | None = None,
    receiver_times: ArrayLike | None = None,
) -> tuple[PassBatch, NDArray[np.int8]]:
    """The pass creator of spec §6.4: a straight and a chip pass from ``origin`` per target.

    Per target: ``min_duration = max(t_receiver - impact_time + receiver_preparation_time,
    min_pass_duration)`` with ``t_receiver`` from :func:`receiver_arrival_times`; preparation
    time = the shooter's rotation time to the pass direction; REDIRECT when the redirect angle
    (current ball -> origin -> target) is below ``max_redirect_angle``.

    Args:
        world: the snapshot.
        origin: kick point, shooter and impact time.
        targets: (k, 2) reception points [m]; receivers: (k,) rows of ``our_pos``.
        receiver_times: (k,) precomputed :func:`receiver_arrival_times` (e.g. from the
            ``IsReachable`` filter, which plans the same trajectories), or ``None``.

    Returns:
        ``(batch, reasons)`` as :func:`create_passes`, for the ``2k`` requests ordered
        ``[target 0 straight, target 0 chip, target 1 straight, ...]``.
    """
    cfg = config or _DEFAULT_CREATION
    tgt = np.asarray(targets, dtype=np.float64).reshape(-1, 2)
    k = tgt.shape[0]
    recv = _index_array(receivers, k, world.n_ours, "receivers")
    if not 0 <= origin.shooter < world.n_ours:
        raise ValueError(f"origin.shooter={origin.shooter} is not a row of our_pos")
    if k == 0:
        return PassBatch.empty(), np.zeros(0, dtype=np.int8)
    o = origin.pos_array
    if receiver_times is None:
        t_recv = receiver_arrival_times(world, o, tgt, recv)
    else:
        t_recv = _float_array(receiver_times, k, "receiver_times")
    min_dur = np.maximum(
        t_recv - origin.impact_time + cfg.receiver_preparation_time, cfg.min_pass_duration
    )
    assert world.our_orientation is not None and world.our_angular_vel is not None
    lim = world.our_limits
    s = origin.shooter
    direction = np.arctan2(tgt[:, 1] - o[1], tgt[:, 0] - o[0])
    prep = _rotation_time_trusted(
        world.our_angular_vel[s], world.our_orientation[s], direction, lim.vel_max_w, lim.acc_max_w
    )
    redirect = redirect_angle(world.ball_pos, o, tgt) < cfg.max_redirect_angle
    p = _ball_params(ball)
    if cfg.kick_speed_search == "vectorised" and p.acc_roll > p.acc_slide:
        return _passes_to_targets_compiled(
            world, o, tgt, recv, min_dur, prep, redirect, s, origin, cfg, p
        )
    # (the arrays create_passes would check and convert: all finite, rows valid, kicks 0/1)
    return _create_passes_trusted(
        world,
        np.repeat(o[None, :], 2 * k, axis=0),
        np.repeat(tgt, 2, axis=0),
        np.full(2 * k, s, dtype=np.int64),
        np.repeat(recv, 2),
        np.tile(np.array([False, True]), k),
        np.repeat(min_dur, 2),
        np.repeat(prep, 2),
        np.full(2 * k, float(origin.impact_time)),
        np.repeat(redirect, 2),
        cfg,
        ball,
    )


def _passes_to_targets_compiled(
    world: WorldState,
    o: FloatArray,
    tgt: FloatArray,
    recv: IntArray,
    min_dur: FloatArray,
    prep: FloatArray,
    redirect: BoolArray,
    shooter: int,
    origin: KickOrigin,
    cfg: PassCreationConfig,
    ball: BallParams,
) -> tuple[PassBatch, NDArray[np.int8]]:
    """:func:`create_passes_to_targets`' straight and chip pass per target by
    :func:`heuristics._passes_kernels.passes_to_targets_kernel` (the values of
    :func:`_create_passes_trusted` on the interleaved requests, in one compiled pass)."""
    k = tgt.shape[0]
    n = 2 * k
    cap_straight = min(cfg.max_kick_speed, world.our_limits.max_straight_kick)
    cap_chip = min(cfg.max_kick_speed, world.our_limits.max_chip_kick)
    src, dst, kv = np.empty((n, 2)), np.empty((n, 2)), np.empty((n, 3))
    scalars, ints = np.empty((5, n)), np.empty((2, n), dtype=np.int64)
    flags, reasons = np.empty(n, dtype=np.bool_), np.empty(n, dtype=np.int8)
    m = passes_to_targets_kernel(
        np.ascontiguousarray(o, dtype=np.float64),
        np.ascontiguousarray(tgt, dtype=np.float64),
        np.ascontiguousarray(recv, dtype=np.int64),
        np.ascontiguousarray(min_dur, dtype=np.float64),
        np.ascontiguousarray(prep, dtype=np.float64),
        np.ascontiguousarray(redirect, dtype=np.bool_),
        int(shooter),
        float(origin.impact_time),
        *_kick_model_args(cfg, ball, cap_straight, cap_chip),
        np.array(
            [
                cfg.min_receiving_speed,
                cfg.straight_duration_slack,
                np.cos(cfg.chip_angle),
                np.sin(cfg.chip_angle),
            ]
        ),
        src,
        dst,
        kv,
        scalars,
        ints,
        flags,
        reasons,
    )
    batch = PassBatch(
        source=src[:m],
        target=dst[:m],
        kick_vel=kv[:m],
        kick_speed=scalars[0, :m],
        duration=scalars[1, :m],
        receiving_speed=scalars[2, :m],
        shooter=ints[0, :m],
        receiver=ints[1, :m],
        redirect=flags[:m],
        preparation_time=scalars[3, :m],
        impact_time=scalars[4, :m],
    )
    return batch, reasons

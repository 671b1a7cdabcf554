"""Observation layout: a flat float32 vector per agent, in the attacking frame, normalised.

The layout depends on the team sizes ``n`` (ours), ``m`` (theirs) and the slot count ``K``; it is
described by :class:`ObservationLayout` (``blocks`` lists name, width, bounds and meaning, and the
env docstring prints the same table). Every value is clipped into its declared bounds, so an
observation is always inside ``layout.space()``.

Normalisation: positions divide by the half extents of the field *including* the boundary (so
the walls are ±1); velocities by :data:`SPEED_SCALE` (6.5 m/s, the maximum kick speed); the ball
height by :data:`HEIGHT_SCALE`; pass durations by :data:`DURATION_SCALE`. Angles are given as
(cos, sin).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from heuristics.geometry import Field
from heuristics.rating import RATING_ORDER
from heuristics.world import GameState
from ssl_env.actions import SlotTable

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

SPEED_SCALE = 6.5
"""Velocity normalisation [m/s] (maximum kick speed)."""
HEIGHT_SCALE = 2.0
"""Ball height normalisation [m]."""
DURATION_SCALE = 5.0
"""Pass duration normalisation [s]."""
SCORE_HIGH = 2.0
"""Upper bound of a rating score (hysteresis may push scores above 1, spec §9.8)."""

GAME_STATES = tuple(GameState)
GAME_STATE_INDEX = {state: i for i, state in enumerate(GAME_STATES)}
N_RATINGS = len(RATING_ORDER)


class SelfColumn(enum.IntEnum):
    """Columns of the ``self`` block (``vector[layout.offsets["self"]][SelfColumn.HAS_BALL]``)."""

    X = 0
    Y = 1
    VX = 2
    VY = 3
    COS = 4
    SIN = 5
    HAS_BALL = 6
    KEEPER = 7
    RECEIVER = 8


class BallColumn(enum.IntEnum):
    """Columns of the ``ball`` block."""

    X = 0
    Y = 1
    VX = 2
    VY = 3
    Z = 4
    VZ = 5


class MateColumn(enum.IntEnum):
    """Columns of one teammate's entry of the ``teammates`` block (``MATE_WIDTH`` wide)."""

    X = 0
    Y = 1
    VX = 2
    VY = 3
    HAS_BALL = 4
    KEEPER = 5


class OpponentColumn(enum.IntEnum):
    """Columns of one opponent's entry of the ``opponents`` block (``OPPONENT_WIDTH`` wide)."""

    X = 0
    Y = 1
    VX = 2
    VY = 3
    KEEPER = 4


class ShootColumn(enum.IntEnum):
    """Columns of the ``shoot`` block."""

    AVAILABLE = 0
    SCORE = 1
    TARGET_Y = 2


class SlotColumn(enum.IntEnum):
    """Columns of one slot of the ``slots`` block (:meth:`ObservationLayout.slot_view` rows);
    the scores ``SCORES`` between, in ``PassRating`` order."""

    VALID = 0
    FIRST_SCORE = 1
    CHIP = 1 + N_RATINGS
    DURATION = 2 + N_RATINGS
    KICK_SPEED = 3 + N_RATINGS
    RECEIVING_SPEED = 4 + N_RATINGS
    TARGET_X = 5 + N_RATINGS
    TARGET_Y = 6 + N_RATINGS
    RECEIVER = 7 + N_RATINGS
    SELECTED = 8 + N_RATINGS


SLOT_SCORES = slice(SlotColumn.FIRST_SCORE, SlotColumn.FIRST_SCORE + N_RATINGS)
"""The rating scores of a slot."""
SLOT_TARGET = slice(SlotColumn.TARGET_X, SlotColumn.TARGET_Y + 1)
"""The target (x, y) of a slot."""
SELF_WIDTH = len(SelfColumn)
BALL_WIDTH = len(BallColumn)
MATE_WIDTH = len(MateColumn)
OPPONENT_WIDTH = len(OpponentColumn)
SHOOT_WIDTH = len(ShootColumn)
SLOT_WIDTH = SlotColumn.SELECTED + 1


@dataclass(frozen=True)
class Block:
    """One named part of the observation vector."""

    name: str
    width: int
    low: float
    high: float
    description: str


@dataclass(frozen=True)
class ObservationLayout:
    """Where everything is in the observation vector for ``n`` own robots, ``m`` opponents, K slots.

    Blocks, in order (widths for the general case):

    ====================  =================  ======================================================
    block                 width              content (units before normalisation)
    ====================  =================  ======================================================
    self                  9                  x, y [m]; vx, vy [m/s]; cos θ, sin θ; has ball;
                                             is keeper; is the receiver of the ongoing pass
    ball                  6                  x, y [m]; vx, vy [m/s]; z [m]; vz [m/s]
    teammates             6 · (n - 1)        per teammate (by id, self skipped): x, y, vx, vy,
                                             has ball, is keeper
    opponents             5 · m              per opponent (by id): x, y, vx, vy, is keeper
    game                  10                 one-hot game state (6, GameState order); possession
                                             one-hot (ours, theirs, loose); time left fraction
    shoot                 3                  shoot available; direct goal score [0, 1]; target y
    slots                 15 · K             per slot: valid; 6 scores (PassRating order); chip;
                                             duration [s]; kick speed, receiving speed [m/s];
                                             target x, y [m]; receiver id / (n - 1);
                                             selected by the phase selector
    ====================  =================  ======================================================
    """

    n_blue: int
    n_yellow: int
    k: int
    field: Field

    SLOT_WIDTH = SLOT_WIDTH

    @cached_property
    def blocks(self) -> tuple[Block, ...]:
        """The blocks in order."""
        n_mates = self.n_blue - 1
        return (
            Block("self", SELF_WIDTH, -1.0, 1.0, _names(SelfColumn)),
            Block("ball", BALL_WIDTH, -1.0, 1.0, _names(BallColumn)),
            Block("teammates", MATE_WIDTH * n_mates, -1.0, 1.0, _names(MateColumn)),
            Block("opponents", OPPONENT_WIDTH * self.n_yellow, -1.0, 1.0, _names(OpponentColumn)),
            Block("game", len(GAME_STATES) + 4, 0.0, 1.0, "game state, possession, time left"),
            Block("shoot", SHOOT_WIDTH, -1.0, 1.0, _names(ShootColumn)),
            Block("slots", SLOT_WIDTH * self.k, -1.0, SCORE_HIGH, "per-slot pass features"),
        )

    @cached_property
    def offsets(self) -> dict[str, slice]:
        """Block name → slice into the vector."""
        out: dict[str, slice] = {}
        start = 0
        for block in self.blocks:
            out[block.name] = slice(start, start + block.width)
            start += block.width
        return out

    @property
    def size(self) -> int:
        """Length of the observation vector."""
        return sum(b.width for b in self.blocks)

    @cached_property
    def bounds(self) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        """(low, high) per element, float32."""
        low = np.empty(self.size, dtype=np.float32)
        high = np.empty(self.size, dtype=np.float32)
        for block in self.blocks:
            sl = self.offsets[block.name]
            low[sl] = block.low
            high[sl] = block.high
        # Slot columns are tighter than the block default: flags and scores are >= 0.
        slots = self.slot_view(low)
        slots[:] = 0.0
        slots[:, SLOT_TARGET] = -1.0
        slots_high = self.slot_view(high)
        slots_high[:] = 1.0
        slots_high[:, SLOT_SCORES] = SCORE_HIGH
        shoot = self.offsets["shoot"].start
        low[shoot + ShootColumn.AVAILABLE] = low[shoot + ShootColumn.SCORE] = 0.0
        self_sl = self.offsets["self"]
        low[self_sl.start + SelfColumn.HAS_BALL : self_sl.stop] = 0.0  # the flags
        mates = self.offsets["teammates"]
        mate_low = low[mates].reshape(-1, MATE_WIDTH)
        mate_low[:, MateColumn.HAS_BALL :] = 0.0  # the flags
        low[mates] = mate_low.reshape(-1)
        opp = self.offsets["opponents"]
        opp_low = low[opp].reshape(-1, OPPONENT_WIDTH)
        opp_low[:, OpponentColumn.KEEPER] = 0.0
        low[opp] = opp_low.reshape(-1)
        low[self.offsets["ball"].start + BallColumn.Z] = 0.0  # height >= 0
        return low, high

    @cached_property
    def teammate_index(self) -> NDArray[np.int64]:
        """(n, n - 1): row i lists every own robot but i, by id."""
        n = self.n_blue
        return np.array([[j for j in range(n) if j != i] for i in range(n)], dtype=np.int64)

    @cached_property
    def teammate_columns(self) -> NDArray[np.int64]:
        """(MATE_WIDTH,) columns of the ``self`` block a teammate entry repeats (the
        :class:`MateColumn` names)."""
        a = self.offsets["self"].start
        columns: NDArray[np.int64] = a + np.array(
            [SelfColumn[c.name] for c in MateColumn], dtype=np.int64
        )
        return columns

    def slot_view(self, vector: NDArray[np.float32]) -> NDArray[np.float32]:
        """(K, SLOT_WIDTH) view of the slot block of a single observation vector (columns:
        :class:`SlotColumn`)."""
        return vector[self.offsets["slots"]].reshape(self.k, SLOT_WIDTH)

    def space(self) -> spaces.Box:
        """The observation Box (float32)."""
        low, high = self.bounds
        return spaces.Box(low=low, high=high, dtype=np.float32)

    @cached_property
    def position_scale(self) -> FloatArray:
        """(2,) half extents up to the walls [m] (read-only)."""
        rect = self.field.rect_with_boundary
        scale = np.array([rect.x_max, rect.y_max])
        scale.setflags(write=False)
        return scale


@dataclass(frozen=True, eq=False)
class PassFeatures:
    """Arrays of the pipeline's rated passes that the slot features read (n passes).

    ``scores`` (n, 6) PassRating order; ``is_chip``, ``duration`` [s], ``kick_speed``,
    ``receiving_speed`` [m/s], ``target`` (n, 2) [m], ``receiver`` (n,); ``selected`` index or -1.
    """

    scores: FloatArray
    is_chip: BoolArray
    duration: FloatArray
    kick_speed: FloatArray
    receiving_speed: FloatArray
    target: FloatArray
    receiver: NDArray[np.int64]
    selected: int

    @classmethod
    def empty(cls) -> PassFeatures:
        """No rated passes."""
        z = np.zeros(0)
        return cls(
            scores=np.zeros((0, N_RATINGS)),
            is_chip=np.zeros(0, dtype=bool),
            duration=z,
            kick_speed=z,
            receiving_speed=z,
            target=np.zeros((0, 2)),
            receiver=np.zeros(0, dtype=np.int64),
            selected=-1,
        )


@dataclass(frozen=True, eq=False)
class TeamView:
    """Everything about the world the observation needs, in our attacking frame.

    Shapes: ``our_pos``/``our_vel`` (n, 2), ``our_orientation`` (n,), ``our_has_ball`` (n,) bool,
    ``their_pos``/``their_vel`` (m, 2); ball (2,) vectors and scalars z, vz. ``our_keeper`` and
    ``their_keeper`` are row indices or -1; ``receiver`` is our robot receiving the ongoing pass or
    -1; ``possession`` is 0 ours, 1 theirs, 2 loose; ``time_left`` in [0, 1].
    """

    our_pos: FloatArray
    our_vel: FloatArray
    our_orientation: FloatArray
    our_has_ball: BoolArray
    their_pos: FloatArray
    their_vel: FloatArray
    ball_pos: FloatArray
    ball_vel: FloatArray
    ball_z: float
    ball_vel_z: float
    our_keeper: int
    their_keeper: int
    receiver: int
    game_state: GameState
    possession: int
    time_left: float
    shoot_score: float
    shoot_target_y: float


def build_observations(
    layout: ObservationLayout,
    view: TeamView,
    slots: list[SlotTable],
    passes: PassFeatures,
) -> NDArray[np.float32]:
    """(n, size) float32 observations of all our robots, clipped into the layout's bounds.

    ``slots[i]`` is robot i's slot table.
    """
    n, m = layout.n_blue, layout.n_yellow
    scale = layout.position_scale
    off = layout.offsets
    obs = np.zeros((n, layout.size), dtype=np.float64)
    # written block by block into the one array (the values of the per-block stacks before)
    me = obs[:, off["self"]]  # views into obs
    me[:, SelfColumn.X : SelfColumn.Y + 1] = view.our_pos / scale
    me[:, SelfColumn.VX : SelfColumn.VY + 1] = view.our_vel / SPEED_SCALE
    me[:, SelfColumn.COS] = np.cos(view.our_orientation)
    me[:, SelfColumn.SIN] = np.sin(view.our_orientation)
    me[:, SelfColumn.HAS_BALL] = view.our_has_ball
    if view.our_keeper >= 0:
        me[view.our_keeper, SelfColumn.KEEPER] = 1.0
    if view.receiver >= 0:
        me[view.receiver, SelfColumn.RECEIVER] = 1.0

    ball = obs[:, off["ball"]]
    ball[:, BallColumn.X : BallColumn.Y + 1] = view.ball_pos / scale
    ball[:, BallColumn.VX : BallColumn.VY + 1] = view.ball_vel / SPEED_SCALE
    ball[:, BallColumn.Z] = view.ball_z / HEIGHT_SCALE
    ball[:, BallColumn.VZ] = view.ball_vel_z / SPEED_SCALE

    if n > 1:
        mate_rows = obs[:, layout.teammate_columns]  # (n, MATE_WIDTH)
        obs[:, off["teammates"]] = mate_rows[layout.teammate_index].reshape(n, -1)

    if m > 0:
        opp = np.zeros((m, OPPONENT_WIDTH))
        opp[:, OpponentColumn.X : OpponentColumn.Y + 1] = view.their_pos / scale
        opp[:, OpponentColumn.VX : OpponentColumn.VY + 1] = view.their_vel / SPEED_SCALE
        if view.their_keeper >= 0:
            opp[view.their_keeper, OpponentColumn.KEEPER] = 1.0
        obs[:, off["opponents"]] = opp.reshape(-1)

    g = off["game"].start
    obs[:, g + GAME_STATE_INDEX[view.game_state]] = 1.0
    obs[:, g + len(GAME_STATES) + view.possession] = 1.0
    obs[:, g + len(GAME_STATES) + 3] = view.time_left

    shoot = obs[:, off["shoot"]]
    shoot[:, ShootColumn.AVAILABLE] = [float(s.shoot_valid) for s in slots]
    shoot[:, ShootColumn.SCORE] = view.shoot_score
    shoot[:, ShootColumn.TARGET_Y] = view.shoot_target_y / scale[1]

    obs[:, layout.offsets["slots"]] = _slot_features(layout, slots, passes).reshape(n, -1)

    low, high = layout.bounds
    # what np.nan_to_num(nan=posinf=neginf=0) does, without its Python-level dispatch
    np.copyto(obs, 0.0, where=~np.isfinite(obs))
    np.clip(obs, low, high, out=obs)
    out: NDArray[np.float32] = obs.astype(np.float32)
    return out


def _slot_features(
    layout: ObservationLayout, slots: list[SlotTable], passes: PassFeatures
) -> FloatArray:
    """(n, K, SLOT_WIDTH) slot features (columns :class:`SlotColumn`)."""
    n, k = len(slots), layout.k
    scale = layout.position_scale
    valid = np.stack([s.valid for s in slots]).astype(np.float64)  # (n, K)
    idx = np.stack([s.pass_index for s in slots])  # (n, K)
    target = np.stack([s.target for s in slots])  # (n, K, 2)
    has_pass = idx >= 0
    feats = np.zeros((n, k, SLOT_WIDTH))
    c = SlotColumn
    feats[..., c.VALID] = valid
    if passes.scores.shape[0] > 0:
        safe = np.where(has_pass, idx, 0)
        hp = has_pass[..., None]
        feats[..., SLOT_SCORES] = np.where(hp, passes.scores[safe], 0.0)
        feats[..., c.CHIP] = np.where(has_pass, passes.is_chip[safe], 0.0)
        feats[..., c.DURATION] = np.where(has_pass, passes.duration[safe] / DURATION_SCALE, 0.0)
        feats[..., c.KICK_SPEED] = np.where(has_pass, passes.kick_speed[safe] / SPEED_SCALE, 0.0)
        feats[..., c.RECEIVING_SPEED] = np.where(
            has_pass, passes.receiving_speed[safe] / SPEED_SCALE, 0.0
        )
        receivers = passes.receiver[safe]
        feats[..., c.RECEIVER] = np.where(has_pass, receivers / max(layout.n_blue - 1, 1), 0.0)
        feats[..., c.SELECTED] = np.where(has_pass & (idx == passes.selected), 1.0, 0.0)
    feats[..., SLOT_TARGET] = np.where(valid[..., None] > 0, target / scale, 0.0)
    return feats


def _names(columns: type[enum.IntEnum]) -> str:
    """A block's description: its column names in order."""
    return ", ".join(c.name.lower() for c in columns)


__all__ = [
    "DURATION_SCALE",
    "HEIGHT_SCALE",
    "SLOT_SCORES",
    "SLOT_TARGET",
    "SLOT_WIDTH",
    "SPEED_SCALE",
    "BallColumn",
    "Block",
    "MateColumn",
    "ObservationLayout",
    "OpponentColumn",
    "PassFeatures",
    "SelfColumn",
    "ShootColumn",
    "SlotColumn",
    "TeamView",
    "build_observations",
]

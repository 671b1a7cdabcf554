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

    SLOT_WIDTH = 15

    @cached_property
    def blocks(self) -> tuple[Block, ...]:
        """The blocks in order."""
        return (
            Block("self", 9, -1.0, 1.0, "x, y, vx, vy, cos θ, sin θ, has_ball, keeper, receiver"),
            Block("ball", 6, -1.0, 1.0, "x, y, vx, vy, z, vz"),
            Block("teammates", 6 * (self.n_blue - 1), -1.0, 1.0, "x, y, vx, vy, has_ball, keeper"),
            Block("opponents", 5 * self.n_yellow, -1.0, 1.0, "x, y, vx, vy, keeper"),
            Block("game", len(GAME_STATES) + 4, 0.0, 1.0, "game state, possession, time left"),
            Block("shoot", 3, -1.0, 1.0, "available, score, target y"),
            Block("slots", self.SLOT_WIDTH * self.k, -1.0, SCORE_HIGH, "per-slot pass features"),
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
        slots[:, 11:13] = -1.0  # target x, y
        slots_high = self.slot_view(high)
        slots_high[:] = 1.0
        slots_high[:, 1:7] = SCORE_HIGH
        shoot = self.offsets["shoot"]
        low[shoot.start : shoot.start + 2] = 0.0
        self_sl = self.offsets["self"]
        low[self_sl.start + 6 : self_sl.stop] = 0.0
        mates = self.offsets["teammates"]
        mate_low = low[mates].reshape(-1, 6)
        mate_low[:, 4:] = 0.0
        low[mates] = mate_low.reshape(-1)
        opp = self.offsets["opponents"]
        opp_low = low[opp].reshape(-1, 5)
        opp_low[:, 4] = 0.0
        low[opp] = opp_low.reshape(-1)
        ball = self.offsets["ball"]
        low[ball.start + 4] = 0.0  # height >= 0
        return low, high

    @cached_property
    def teammate_index(self) -> NDArray[np.int64]:
        """(n, n - 1): row i lists every own robot but i, by id."""
        n = self.n_blue
        return np.array([[j for j in range(n) if j != i] for i in range(n)], dtype=np.int64)

    @cached_property
    def teammate_columns(self) -> NDArray[np.int64]:
        """(6,) columns of the ``self`` block a teammate entry repeats: x, y, vx, vy, has ball,
        is keeper."""
        a = self.offsets["self"].start
        return np.array([a, a + 1, a + 2, a + 3, a + 6, a + 7], dtype=np.int64)

    def slot_view(self, vector: NDArray[np.float32]) -> NDArray[np.float32]:
        """(K, 15) view of the slot block of a single observation vector."""
        return vector[self.offsets["slots"]].reshape(self.k, self.SLOT_WIDTH)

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
    a = off["self"].start
    obs[:, a : a + 2] = view.our_pos / scale
    obs[:, a + 2 : a + 4] = view.our_vel / SPEED_SCALE
    obs[:, a + 4] = np.cos(view.our_orientation)
    obs[:, a + 5] = np.sin(view.our_orientation)
    obs[:, a + 6] = view.our_has_ball
    if view.our_keeper >= 0:
        obs[view.our_keeper, a + 7] = 1.0
    if view.receiver >= 0:
        obs[view.receiver, a + 8] = 1.0

    b = off["ball"].start
    obs[:, b : b + 2] = view.ball_pos / scale
    obs[:, b + 2 : b + 4] = view.ball_vel / SPEED_SCALE
    obs[:, b + 4] = view.ball_z / HEIGHT_SCALE
    obs[:, b + 5] = view.ball_vel_z / SPEED_SCALE

    if n > 1:
        mate_rows = obs[:, layout.teammate_columns]  # x, y, vx, vy, has ball, keeper (n, 6)
        obs[:, off["teammates"]] = mate_rows[layout.teammate_index].reshape(n, -1)

    if m > 0:
        opp = np.zeros((m, 5))
        opp[:, :2] = view.their_pos / scale
        opp[:, 2:4] = view.their_vel / SPEED_SCALE
        if view.their_keeper >= 0:
            opp[view.their_keeper, 4] = 1.0
        obs[:, off["opponents"]] = opp.reshape(-1)

    g = off["game"].start
    obs[:, g + GAME_STATE_INDEX[view.game_state]] = 1.0
    obs[:, g + len(GAME_STATES) + view.possession] = 1.0
    obs[:, g + len(GAME_STATES) + 3] = view.time_left

    shoot = off["shoot"].start
    obs[:, shoot] = [float(s.shoot_valid) for s in slots]
    obs[:, shoot + 1] = view.shoot_score
    obs[:, shoot + 2] = view.shoot_target_y / scale[1]

    obs[:, layout.offsets["slots"]] = _slot_features(layout, slots, passes).reshape(n, -1)

    low, high = layout.bounds
    np.nan_to_num(obs, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
    np.clip(obs, low, high, out=obs)
    out: NDArray[np.float32] = obs.astype(np.float32)
    return out


def _slot_features(
    layout: ObservationLayout, slots: list[SlotTable], passes: PassFeatures
) -> FloatArray:
    """(n, K, 15) slot features."""
    n, k = len(slots), layout.k
    scale = layout.position_scale
    valid = np.stack([s.valid for s in slots]).astype(np.float64)  # (n, K)
    idx = np.stack([s.pass_index for s in slots])  # (n, K)
    target = np.stack([s.target for s in slots])  # (n, K, 2)
    has_pass = idx >= 0
    feats = np.zeros((n, k, ObservationLayout.SLOT_WIDTH))
    feats[..., 0] = valid
    if passes.scores.shape[0] > 0:
        safe = np.where(has_pass, idx, 0)
        hp = has_pass[..., None]
        feats[..., 1:7] = np.where(hp, passes.scores[safe], 0.0)
        feats[..., 7] = np.where(has_pass, passes.is_chip[safe], 0.0)
        feats[..., 8] = np.where(has_pass, passes.duration[safe] / DURATION_SCALE, 0.0)
        feats[..., 9] = np.where(has_pass, passes.kick_speed[safe] / SPEED_SCALE, 0.0)
        feats[..., 10] = np.where(has_pass, passes.receiving_speed[safe] / SPEED_SCALE, 0.0)
        receivers = passes.receiver[safe]
        feats[..., 13] = np.where(has_pass, receivers / max(layout.n_blue - 1, 1), 0.0)
        feats[..., 14] = np.where(has_pass & (idx == passes.selected), 1.0, 0.0)
    feats[..., 11:13] = np.where(valid[..., None] > 0, target / scale, 0.0)
    return feats


__all__ = [
    "DURATION_SCALE",
    "HEIGHT_SCALE",
    "SPEED_SCALE",
    "Block",
    "ObservationLayout",
    "PassFeatures",
    "TeamView",
    "build_observations",
]

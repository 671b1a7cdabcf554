"""Pass generation (paper §2.1, spec §7): kick origins, receivers, target sampling, passes.

One call of :func:`generate_passes` per kick origin does what the reference's PassGenerator
does in a frame: build each receiver's generation circle (the reachable area of a *stopping*
robot within the approximate pass time), collect candidate targets (previously selected
target(s), previous good targets, the circle centre, random fill with minimum spacing), run
the point checks of :mod:`heuristics.filters`, create a straight and a chip pass per surviving
target (:func:`heuristics.passes.create_passes_to_targets`) and drop passes that reach our
penalty area too soon. All randomness comes from the ``rng`` argument; the previous frame's
results are plain arguments (``previous_selected``, ``previous_rated`` +
``previous_interception``), never globals.

Quirk fix (spec §7.3 [QUIRK]): the generation-circle horizon ``t`` is clamped at 0 (the
reference lets it go negative for receivers very close to the kick origin).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from heuristics.ball import BallParams
from heuristics.filters import FilterConfig
from heuristics.passes import KickOrigin, Pass, PassBatch, PassCreationConfig
from heuristics.world import WorldState

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
CodeArray = NDArray[np.int8]

TARGET_PREVIOUS_SELECTED = 0
"""Target kind: the target of a pass selected in the previous frame."""
TARGET_PREVIOUS_GOOD = 1
"""Target kind: a target of the previous frame's rated passes (best interception first)."""
TARGET_CENTER = 2
"""Target kind: the centre of the receiver's generation circle."""
TARGET_RANDOM = 3
"""Target kind: a random point of the circle."""


@dataclass(frozen=True)
class GenerationConfig:
    """Generation parameters (spec §7), SI units."""

    max_bot_horizon: float = 2.0
    """Generation-circle horizon cap [s]."""
    relative_bot_horizon: float = 0.9
    """Factor on the horizon."""
    min_slack_time: float = 0.15
    """Subtracted from the approximate pass time [s]."""
    max_new_targets_per_bot: int = 6
    """Per-receiver list size (previous good + centre + random)."""
    max_old_targets: int = 3
    """Previous good targets taken per receiver."""
    max_random_draws: int = 15
    """Random draws per receiver (accepted or not)."""
    min_distance_between_targets: float = 0.05
    """Random targets keep this distance to every target of the receiver's list [m]."""
    ball_moving_threshold: float = 0.2
    """Ball faster than this [m/s]: the kick origin is the shooter's interception point."""
    interception_time_step: float = 0.05
    """Sampling step of the ball trajectory when looking for the interception [s]."""
    max_interception_time: float = 6.0
    """Interceptions later than this are not searched [s] (then: the resting ball)."""
    interception_refinement_steps: int = 8
    """Bisection steps refining the first feasible interception sample."""
    kickable_our_area_margin: float = 0.18
    """The ball cannot be kicked in/behind our penalty area grown by this (2 robot radii)."""
    kickable_their_area_margin: float = 0.0215
    """... nor in/behind their penalty area grown by this (ball radius)."""
    same_target_tolerance: float = 1e-6
    """Previous good targets closer than this to an already taken one are skipped [m]."""


@dataclass(frozen=True, eq=False)
class GenerationCircles:
    """Generation circles of the receivers: ``receivers`` (k,), ``centers`` (k, 2) [m],
    ``radii`` (k,) [m] (radius includes the robot radius), ``horizons`` (k,) [s]."""

    receivers: IntArray
    centers: FloatArray
    radii: FloatArray
    horizons: FloatArray


@dataclass(frozen=True, eq=False)
class TargetCandidates:
    """Candidate targets: ``targets`` (k, 2) [m], ``receivers`` (k,), ``kinds`` (k,) int8
    (``TARGET_*``), in construction order."""

    targets: FloatArray
    receivers: IntArray
    kinds: CodeArray

    def __len__(self) -> int:
        return int(self.targets.shape[0])


@dataclass(frozen=True, eq=False)
class GenerationResult:
    """Output of :func:`generate_passes` for one kick origin.

    Attributes:
        origin: the kick origin.
        batch: the created passes that survived every check (straight before chip per target).
        circles: the receivers' generation circles.
        candidates: every candidate target.
        target_codes: (k,) point-check codes of the candidates (``filters.PASSED`` or an index
            into ``filters.FILTER_NAMES``).
        rejections: counts by rejection name (point checks, creation, pen-area timing).
    """

    origin: KickOrigin
    batch: PassBatch
    circles: GenerationCircles
    candidates: TargetCandidates
    target_codes: CodeArray
    rejections: dict[str, int] = field(default_factory=dict)

    @property
    def receiver_targets(self) -> dict[int, FloatArray]:
        """Candidate targets per receiver, {robot row: (m, 2)}."""
        raise NotImplementedError


def kick_origins(
    world: WorldState,
    config: GenerationConfig | None = None,
    *,
    ball: BallParams | None = None,
) -> list[KickOrigin]:
    """Where the next kick happens (spec §7.1): usually one origin, empty if none.

    Ball slower than ``ball_moving_threshold``: the ball position (impact time 0, ``at_rest``),
    if it can be kicked there. Rolling ball: the earliest point on its trajectory where the
    shooter can intercept it (``world.ball_handler``, else the field player with the earliest
    interception; a pass in progress towards a teammate therefore makes that teammate the
    shooter who redirects), with the remaining ball time as impact time.
    """
    raise NotImplementedError


def considered_receivers(world: WorldState, shooter: int | None) -> IntArray:
    """Our robots that may receive (spec §7.2): all except the keeper and the shooter."""
    raise NotImplementedError


def generation_circles(
    world: WorldState,
    origin: KickOrigin,
    receivers: IntArray,
    config: GenerationConfig | None = None,
    creation: PassCreationConfig | None = None,
    *,
    ball: BallParams | None = None,
) -> GenerationCircles:
    """Spec §7.3: each receiver's reachable circle of a stopping robot within the horizon
    ``t = max(0, min(max_bot_horizon, T_approx + impact_time - min_slack_time) · 0.9)``."""
    raise NotImplementedError


def candidate_targets(
    circles: GenerationCircles,
    rng: np.random.Generator,
    config: GenerationConfig | None = None,
    *,
    previous_selected: Pass | Sequence[Pass] | None = None,
    previous_rated: PassBatch | None = None,
    previous_interception: FloatArray | None = None,
) -> TargetCandidates:
    """Spec §7.4 candidate targets, in order: previously selected targets inside their
    receiver's current circle; then per receiver up to ``max_old_targets`` previous good targets
    (``previous_rated`` sorted by ``previous_interception`` descending), the circle centre and
    random points (up to ``max_random_draws`` draws until ``max_new_targets_per_bot``)."""
    raise NotImplementedError


def generate_passes(
    world: WorldState,
    origin: KickOrigin,
    rng: np.random.Generator,
    *,
    previous_selected: Pass | Sequence[Pass] | None = None,
    previous_rated: PassBatch | None = None,
    previous_interception: FloatArray | None = None,
    config: GenerationConfig | None = None,
    creation: PassCreationConfig | None = None,
    filters: FilterConfig | None = None,
    ball: BallParams | None = None,
) -> GenerationResult:
    """All candidate passes from one kick origin (spec §7.4 steps 1–4)."""
    raise NotImplementedError

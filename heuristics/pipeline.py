"""One call per decision: generate → filter → create → rate → select (paper §2, spec §0.1).

:class:`PassPipeline` wires the stage modules in the order of spec §0.1 for the frame's kick
origin::

    origin     = kick_origins(world)[0]                    # spec §7.1 (none: "NoKickOrigin")
    receivers  = considered_receivers(world, shooter)      # spec §7.2 (none: "NoReceivers")
    circles    = generation_circles(...)                   # spec §7.3
    repeat (at most 1 + retry.max_retries times, until retry.min_viable_passes survive):
        candidates = candidate_targets(circles, rng, previous)  # spec §7.4 (reuse previous)
        codes      = run_point_checks(...)                      # spec §8.1 checks, by name
        passes     = create_passes_to_targets(passed targets)   # spec §6.4 straight + chip
        passes     = passes[not_reaching_our_pen_area_soon]     # spec §8.3
        passes     = passes[can_target_orientation_be_reached]  # spec §8.2 (rolling ball)
    scores     = apply_hysteresis(rate_all(batch, ctx))    # spec §9, §9.8
    selected   = select(batch, scores, ...)                # spec §10 phase table

The previous frame's :class:`PipelineOutput` (``previous=``) is the only memory: its selected
pass (target reuse, rating and selection hysteresis, free-kick direction) and its rated passes
(previous good targets). Every rejection is counted by name in ``PipelineOutput.rejections``;
degenerate but legal worlds give "no pass" with a reason: ``"NoKickOrigin"`` (no own robot, or
the ball cannot be kicked: in or behind a penalty area, outside the field) and
``"NoReceivers"``. A world without opponents is not degenerate.

When the kick-origin calculation returns several origins (several ball handlers), the first one
is used; the world snapshot normally has a single ball handler.

Randomness: ``rng=None`` uses a fresh generator seeded from ``world.time`` (microseconds), so the
same world always gives the same output; pass a ``numpy.random.Generator`` to control it (the
environment passes its own).
"""

from __future__ import annotations

import dataclasses
import enum
import itertools
import time
import types
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from heuristics._types import FloatArray
from heuristics.ball import BallParams
from heuristics.filters import (
    FILTER_NAMES,
    PASSED,
    FilterConfig,
    FilterContext,
    can_target_orientation_be_reached_in_time,
    not_reaching_our_penalty_area_soon,
    run_point_checks,
)
from heuristics.generation import (
    TARGET_RANDOM,
    GenerationCircles,
    GenerationConfig,
    candidate_targets,
    considered_receivers,
    generation_circles,
    kick_origins,
)
from heuristics.passes import (
    CREATION_REJECTION_NAMES,
    KickOrigin,
    Pass,
    PassBatch,
    PassCreationConfig,
    create_passes_to_targets,
)
from heuristics.rating import (
    RATING_ORDER,
    GoalKickConfig,
    PassRating,
    PassStatsView,
    RatingConfig,
    RatingContext,
    RedirectConfig,
    apply_hysteresis,
    rate_all,
)
from heuristics.selection import SelectionConfig, select
from heuristics.validation import check_numbers
from heuristics.world import WorldState

NO_KICK_ORIGIN = "NoKickOrigin"
"""Rejection reason: no kick origin (no own robot, or the ball cannot be kicked where it is)."""
NO_RECEIVERS = "NoReceivers"
"""Rejection reason: no own robot may receive (only the keeper and the shooter)."""
PEN_AREA_SOON = "NotReachingOurPenAreaSoon"
ORIENTATION = "CanTargetOrientationBeReachedInTime"

_CODE_NAMES = np.array([*FILTER_NAMES, None], dtype=object)
"""Point-check code -> name (``PASSED`` = -1 indexes the trailing ``None``)."""


STAGES: tuple[str, ...] = ("generation", "filters", "creation", "rating", "selection")
"""Keys of :attr:`PipelineOutput.timings`, in pipeline order."""


# ------------------------------------------------------------------------------ configuration


@dataclass(frozen=True)
class RetryConfig:
    """Generation retries (paper §2: "If too many passes are eliminated, new candidates are
    generated until a predefined number of viable options is reached, with a maximum limit on
    retries"). The release draws once per frame (spec §7.4); ``min_viable_passes=0`` gives that.

    Attributes:
        min_viable_passes: draw again while fewer passes survived every filter.
        max_retries: at most this many extra draws per frame (random targets only; the
            previous targets and the circle centres are taken in the first draw).
    """

    min_viable_passes: int = 8
    max_retries: int = 2

    def __post_init__(self) -> None:
        check_numbers(self, "int >= 0", ("min_viable_passes", "max_retries"))


@dataclass(frozen=True)
class PipelineConfig:
    """Every parameter of spec §6–§10, as a tree of the stage configurations (spec defaults).

    Attributes:
        ball: ball model (used by creation, filters and raters alike).
        creation: pass creation (kick speeds, minimum duration, receive mode).
        generation: kick origin, generation circles, candidate targets.
        filters: point checks and pass checks.
        rating: every rater, dynamic interception and rating hysteresis.
        selection: the phase table and selection hysteresis.
        retry: generation retries when too few passes survive (paper §2).

    :meth:`to_dict` / :meth:`from_dict` convert to and from plain data (JSON/YAML friendly);
    ``from_dict`` takes partial trees (missing values keep their defaults) and raises
    ``ValueError`` naming the full path of an unknown key.
    """

    ball: BallParams = field(default_factory=BallParams)
    creation: PassCreationConfig = field(default_factory=PassCreationConfig)
    generation: GenerationConfig = field(default_factory=GenerationConfig)
    filters: FilterConfig = field(default_factory=FilterConfig)
    rating: RatingConfig = field(default_factory=RatingConfig)
    selection: SelectionConfig = field(default_factory=SelectionConfig)
    retry: RetryConfig = field(default_factory=RetryConfig)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            expected = typing.get_type_hints(type(self))[f.name]
            value = getattr(self, f.name)
            if not isinstance(value, expected):
                raise ValueError(
                    f"PipelineConfig.{f.name} must be a {expected.__name__}, "
                    f"got {type(value).__name__}"
                )

    @classmethod
    def paper(cls, **overrides: Any) -> PipelineConfig:
        """The defaults: spec parameters with the paper's four selection phases."""
        return cls(**overrides)

    @classmethod
    def release(cls, **overrides: Any) -> PipelineConfig:
        """The release's variant: its selection table (finisher, free-kick chip phase), a
        single target draw per frame (no retries), its GOAL_KICK formula (improvement over the
        source) and its redirect angles 0.9 / 1.2 rad. A ``rating=`` override replaces the
        whole rating tree, release rating values included."""
        overrides.setdefault("selection", SelectionConfig.release())
        overrides.setdefault(
            "rating",
            RatingConfig(
                goal_kick=GoalKickConfig(improvement_over_source=True),
                redirect=RedirectConfig.release(),
            ),
        )
        overrides.setdefault("retry", RetryConfig(min_viable_passes=0, max_retries=0))
        return cls(**overrides)

    def to_dict(self) -> dict[str, Any]:
        """Plain nested dicts of numbers, strings, bools, lists and ``None``."""
        result: dict[str, Any] = _to_plain(self)
        return result

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> PipelineConfig:
        """Build from (partial) plain data; unknown keys raise ``ValueError`` with their path."""
        result: PipelineConfig = _from_plain(cls, data, "PipelineConfig")
        return result


def _to_plain(obj: Any) -> Any:
    if isinstance(obj, SelectionConfig):
        return obj.to_dict()
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, enum.Enum):
        return obj.value
    if isinstance(obj, (tuple, list)):
        return [_to_plain(v) for v in obj]
    if isinstance(obj, Mapping):
        return {(k.value if isinstance(k, enum.Enum) else k): _to_plain(v) for k, v in obj.items()}
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def _from_plain(cls: type[Any], data: Any, path: str, base: Any = None) -> Any:
    if not isinstance(data, Mapping):
        raise ValueError(f"{path} must be a mapping, got {type(data).__name__}")
    if cls is SelectionConfig:
        merged = {**(base or SelectionConfig()).to_dict(), **data}
        try:
            return SelectionConfig.from_dict(merged)
        except ValueError as err:
            raise ValueError(f"{path}: {err}") from None
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise ValueError(f"unknown key {path}.{unknown[0]} (accepted: {sorted(names)})")
    base = cls() if base is None else base
    hints = typing.get_type_hints(cls)
    changes = {
        key: _coerce(hints[key], value, f"{path}.{key}", getattr(base, key))
        for key, value in data.items()
    }
    try:
        return dataclasses.replace(base, **changes)
    except TypeError as err:
        raise ValueError(f"{path}: {err}") from None


def _coerce(tp: Any, value: Any, path: str, current: Any) -> Any:
    candidates = typing.get_args(tp) if isinstance(tp, types.UnionType) else (tp,)
    for candidate in candidates:
        if isinstance(candidate, type) and dataclasses.is_dataclass(candidate):
            if isinstance(value, candidate):
                return value
            if isinstance(value, Mapping):
                base = current if isinstance(current, candidate) else None
                return _from_plain(candidate, value, path, base)
        if isinstance(candidate, type) and issubclass(candidate, enum.Enum):
            if isinstance(value, candidate):
                return value
            try:
                return candidate(value)
            except ValueError:
                accepted = [m.value for m in candidate]
                raise ValueError(f"{path}: {value!r} is not one of {accepted}") from None
        if typing.get_origin(candidate) is tuple and isinstance(value, list):
            return tuple(value)
    return value


# ------------------------------------------------------------------------------ output


@dataclass(frozen=True)
class RatedPass:
    """A pass with its six independent scores (``scores[PassRating.X]`` in [0, 1], or above 1
    after rating hysteresis)."""

    pass_: Pass
    scores: Mapping[PassRating, float]


@dataclass(frozen=True, eq=False)
class PipelineOutput:
    """The result of one :meth:`PassPipeline.run` (plain data; the renderer and the env read it).

    Attributes:
        world: the input snapshot.
        batch: the ``n`` rated passes that survived every filter, in generation order.
        score_array: (n, 6) scores in :data:`RATING_ORDER` (``PassRating`` order), after
            rating hysteresis.
        selected: index into ``batch`` / ``passes`` of the selected pass, or ``None``.
        selected_phase: name of the selection phase that chose it, or ``None``.
        rejections: counts by rejection name (point checks, creation, pass checks and the
            degenerate-world reasons ``"NoKickOrigin"``, ``"NoReceivers"``).
        kick_origin: the kick origin used, or ``None``.
        receiver_targets: {robot row: (k, 2) candidate targets [m]}, rejected ones included.
        receiver_target_filters: {robot row: k names of the failed point check, ``None`` for
            targets that passed}, aligned with ``receiver_targets``.
        circles: the receivers' generation circles, or ``None``.
        timings: time per stage [s] (keys :data:`STAGES`), wall time unless the pipeline was
            built with another ``clock``.
    """

    world: WorldState
    batch: PassBatch
    score_array: FloatArray
    selected: int | None
    selected_phase: str | None
    rejections: dict[str, int]
    kick_origin: KickOrigin | None
    receiver_targets: dict[int, FloatArray]
    receiver_target_filters: dict[int, tuple[str | None, ...]]
    circles: GenerationCircles | None = None
    timings: dict[str, float] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.batch)

    @property
    def scores(self) -> dict[PassRating, FloatArray]:
        """{rating: (n,) scores} (views into :attr:`score_array`)."""
        return {r: self.score_array[:, i] for i, r in enumerate(RATING_ORDER)}

    def score(self, rating: PassRating) -> FloatArray:
        """(n,) scores of one rating."""
        return self.score_array[:, RATING_ORDER.index(rating)]

    @cached_property
    def passes(self) -> list[RatedPass]:
        """The rated passes as objects (built on first access)."""
        return [
            RatedPass(
                self.batch.get(i),
                {r: float(self.score_array[i, j]) for j, r in enumerate(RATING_ORDER)},
            )
            for i in range(len(self.batch))
        ]

    @property
    def selected_pass(self) -> Pass | None:
        """The selected :class:`Pass`, or ``None``."""
        return None if self.selected is None else self.batch.get(self.selected)

    @property
    def selected_rated(self) -> RatedPass | None:
        """The selected :class:`RatedPass`, or ``None``."""
        return None if self.selected is None else self.passes[self.selected]

    @property
    def n_rated(self) -> int:
        """Number of rated passes (after every filter)."""
        return len(self.batch)


def _add(counts: dict[str, int], name: str, n: int) -> None:
    if n:
        counts[name] = counts.get(name, 0) + int(n)


def _add_counts(counts: dict[str, int], codes: NDArray[Any], names: tuple[str, ...]) -> None:
    """Count ``codes`` (indices into ``names``) into ``counts``, in code order (as np.unique)."""
    if codes.size:
        per_code = np.bincount(codes.astype(np.intp))
        for code in np.flatnonzero(per_code).tolist():
            _add(counts, names[code], int(per_code[code]))


def default_rng(world: WorldState) -> np.random.Generator:
    """The generator ``run`` uses when none is given: seeded from ``world.time`` [µs]."""
    seed = round(abs(world.time) * 1e6) % (1 << 63)
    return np.random.default_rng(seed)


# ------------------------------------------------------------------------------ the pipeline


class PassPipeline:
    """The pass pipeline with a fixed configuration (``config=None``: the defaults)."""

    def __init__(
        self, config: PipelineConfig | None = None, *, clock: Callable[[], float] | None = None
    ) -> None:
        config = PipelineConfig() if config is None else config
        if not isinstance(config, PipelineConfig):
            raise ValueError(f"config must be a PipelineConfig, got {type(config).__name__}")
        if clock is not None and not callable(clock):
            raise ValueError(f"clock must be a callable returning seconds, got {clock!r}")
        self.config = config
        self.clock: Callable[[], float] = time.perf_counter if clock is None else clock
        """Clock of :attr:`PipelineOutput.timings` [s] (``time.process_time`` for CPU time)."""

    def __repr__(self) -> str:
        return f"PassPipeline({self.config!r})"

    def run(
        self,
        world: WorldState,
        previous: PipelineOutput | None = None,
        rng: np.random.Generator | None = None,
        *,
        stats: PassStatsView | None = None,
    ) -> PipelineOutput:
        """Rate the candidate passes of ``world`` and select one.

        Args:
            world: the snapshot (field frame of the team to move).
            previous: the previous frame's output (the only memory), or ``None``.
            rng: randomness for the target sampling; ``None``: :func:`default_rng` (seeded
                from ``world.time``).
            stats: pass statistics for the dynamic interception rating (spec §9.4), or
                ``None`` (no adjustment).

        Returns:
            The :class:`PipelineOutput`.
        """
        if not isinstance(world, WorldState):
            raise ValueError(f"world must be a WorldState, got {type(world).__name__}")
        if previous is not None and not isinstance(previous, PipelineOutput):
            raise ValueError(
                f"previous must be a PipelineOutput or None, got {type(previous).__name__}"
            )
        if rng is None:
            rng = default_rng(world)
        elif not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        cfg = self.config
        prev_selected = None if previous is None else previous.selected_pass
        rejections: dict[str, int] = {}
        timings = dict.fromkeys(STAGES, 0.0)
        clock = self.clock

        def empty(origin: KickOrigin | None, reason: str | None) -> PipelineOutput:
            if reason is not None:
                _add(rejections, reason, 1)
            return PipelineOutput(
                world=world,
                batch=PassBatch.empty(),
                score_array=np.zeros((0, len(RATING_ORDER))),
                selected=None,
                selected_phase=None,
                rejections=rejections,
                kick_origin=origin,
                receiver_targets={},
                receiver_target_filters={},
                timings=timings,
            )

        # ---- generation: origin, receivers, circles, candidate targets (spec §7)
        t0 = clock()
        origins = kick_origins(world, cfg.generation, ball=cfg.ball)
        if not origins:
            timings["generation"] += clock() - t0
            return empty(None, NO_KICK_ORIGIN)
        origin = origins[0]
        receivers = considered_receivers(world, origin.shooter)
        if len(receivers) == 0:
            timings["generation"] += clock() - t0
            return empty(origin, NO_RECEIVERS)
        circles = generation_circles(
            world, origin, receivers, cfg.generation, cfg.creation, ball=cfg.ball
        )
        previous_interception = (
            None if previous is None else previous.score(PassRating.INTERCEPTION)
        )
        filter_ctx = FilterContext.build(world, origin, cfg.filters, prev_selected, ball=cfg.ball)
        timings["generation"] += clock() - t0

        batches: list[PassBatch] = []
        all_targets: list[FloatArray] = []
        all_receivers: list[NDArray[np.int64]] = []
        all_codes: list[NDArray[np.int8]] = []
        n_viable = 0
        for attempt in range(1 + cfg.retry.max_retries):
            # ---- candidate targets (spec §7.4); retries add random targets only
            t1 = clock()
            first = attempt == 0
            candidates = candidate_targets(
                circles,
                rng,
                cfg.generation,
                previous_selected=prev_selected if first else None,
                previous_rated=None if previous is None or not first else previous.batch,
                previous_interception=previous_interception if first else None,
            )
            targets_k, receivers_k = candidates.targets, candidates.receivers
            if not first:
                fresh = candidates.kinds == TARGET_RANDOM
                targets_k, receivers_k = targets_k[fresh], receivers_k[fresh]
            t2 = clock()
            timings["generation"] += t2 - t1

            # ---- point checks (spec §8.1)
            point_checks = run_point_checks(filter_ctx, targets_k, receivers_k)
            codes = point_checks.codes
            failed = codes != PASSED
            _add_counts(rejections, codes[failed], FILTER_NAMES)
            t3 = clock()
            timings["filters"] += t3 - t2

            # ---- creation: straight + chip per surviving target (spec §6.4). IsReachable planned
            # the receivers' trajectories to the same reception spots: reuse their times.
            passed = ~failed
            batch, reasons = create_passes_to_targets(
                world,
                origin,
                targets_k[passed],
                receivers_k[passed],
                cfg.creation,
                ball=cfg.ball,
                receiver_times=point_checks.receiver_times[passed],
            )
            _add_counts(rejections, reasons[reasons > 0] - 1, CREATION_REJECTION_NAMES)
            t4 = clock()
            timings["creation"] += t4 - t3

            # ---- pass checks: our penalty area reached too soon (spec §8.3); the shooter can
            # turn in time (spec §8.2, rolling ball only). The release runs the latter on rated
            # passes; no score enters it and every pass is rated on its own, so filtering first
            # gives the same result without rating passes that are dropped anyway.
            keep = not_reaching_our_penalty_area_soon(
                world, batch, cfg.filters, ball=cfg.ball, chip_angle=cfg.creation.chip_angle
            )
            _add(rejections, PEN_AREA_SOON, int(np.count_nonzero(~keep)))
            turn = can_target_orientation_be_reached_in_time(world, batch, origin, cfg.filters)
            _add(rejections, ORIENTATION, int(np.count_nonzero(keep & ~turn)))
            keep &= turn
            if not keep.all():
                batch = batch.take(keep)
            timings["filters"] += clock() - t4

            batches.append(batch)
            all_targets.append(targets_k)
            all_receivers.append(receivers_k)
            all_codes.append(codes)
            n_viable += len(batch)
            if n_viable >= cfg.retry.min_viable_passes:
                break

        batch = batches[0] if len(batches) == 1 else PassBatch.concat(batches)
        cand_targets = np.concatenate(all_targets)
        cand_receivers = np.concatenate(all_receivers)
        codes = np.concatenate(all_codes)
        t5 = clock()

        # ---- rating + rating hysteresis (spec §9)
        rating_ctx = RatingContext.build(world, cfg.rating, stats, ball=cfg.ball)
        scores = rate_all(batch, rating_ctx)
        scores = apply_hysteresis(scores, batch, prev_selected, cfg.rating.hysteresis)
        score_array = np.column_stack([scores[r] for r in RATING_ORDER]).reshape(
            len(batch), len(RATING_ORDER)
        )
        t6 = clock()
        timings["rating"] = t6 - t5

        # ---- selection (spec §10)
        selected, phase = select(
            batch,
            {r: score_array[:, i] for i, r in enumerate(RATING_ORDER)},
            world.game_state,
            prev_selected,
            cfg.selection,
        )
        timings["selection"] = clock() - t6

        targets: dict[int, FloatArray] = {}
        target_filters: dict[int, tuple[str | None, ...]] = {}
        # grouped by receiver (stable: each robot's targets keep their candidate order)
        order = np.argsort(cand_receivers, kind="stable")
        by_robot = cand_receivers[order]
        # the runs of equal robots (what np.unique's index/counts give, without its sort)
        bounds = [0, *(np.flatnonzero(by_robot[1:] != by_robot[:-1]) + 1).tolist(), order.size]
        grouped = cand_targets[order]
        names = _CODE_NAMES[codes[order]].tolist()
        robots = by_robot.tolist()
        for start, stop in itertools.pairwise(bounds):
            if stop > start:
                targets[robots[start]] = grouped[start:stop]
                target_filters[robots[start]] = tuple(names[start:stop])
        return PipelineOutput(
            world=world,
            batch=batch,
            score_array=score_array,
            selected=selected,
            selected_phase=phase,
            rejections=rejections,
            kick_origin=origin,
            receiver_targets=targets,
            receiver_target_filters=target_filters,
            circles=circles,
            timings=timings,
        )


__all__ = [
    "NO_KICK_ORIGIN",
    "NO_RECEIVERS",
    "RATING_ORDER",
    "STAGES",
    "PassPipeline",
    "PipelineConfig",
    "PipelineOutput",
    "RatedPass",
    "RetryConfig",
    "default_rng",
]

"""Phase-based pass selection (paper §2.4, spec §10).

The phases are data: a table of :class:`SelectionPhase` rows read by one loop, :func:`select`.
Phases are tried in order and the first one with an admissible pass wins; no scores are ever
mixed. Within a phase:

1. **Filter**: every rating in ``min_scores`` must exceed its threshold (strict ``>``). For a
   pass that continues the previous selection (same target within ``hysteresis_distance``, see
   below) the ``relaxed_scores`` thresholds apply instead, so the old choice is kept unless it
   really got worse. ``any_min_scores`` asks for *at least one* of its ratings above its
   threshold (the last-resort phase: "at least one of the three key objectives to some extent").
2. **Group** (if ``grouping``): keep the passes whose phase score is above
   ``grouping_factor · best`` ("close to the best").
3. **Pick** the lexicographic maximum of ``pick_order`` among the remaining passes (for the
   grouped phases ``(INTERCEPTION, phase score)``: interception is the tie-breaker inside the
   group, then the higher phase score).

Ties on every key go to the pass with the *highest* batch index. That is the order the release
hands to its selector (passes sorted by INTERCEPTION descending with a stable ascending sort
followed by a reversal, so equal scores come in reverse generation order, and the selector keeps
the first of equal elements), so the choice on exact ties matches spec §10.

Presets: :data:`PAPER_PHASES` (default; the paper's four phases redirect, goal kick, pressure,
last resort, i.e. spec phases 1, 2, 4, 5) and :data:`RELEASE_PHASES` (spec §10's five phases plus
the free-kick chip fallback).

[QUIRK fixed] The release looks up the previous selection with the *new* kick origin as the key;
kick origins compare by value (position, shooter, impact time), so the lookup almost never hits
and selection hysteresis is effectively off. Here the previous selected pass is matched by its
kick origin: it counts as "the old pass" only if its source lies within
``kick_origin_match_distance`` of the pass's current source (:func:`hysteresis_mask`).

Speed: :func:`select` runs the phase loop as a compiled kernel over the table encoded as arrays
once per (config, game state) (:mod:`heuristics._selection_kernels`); the Python loop
(:meth:`SelectionPhase.admissible` and the pick) is its tested reference.
"""

from __future__ import annotations

import math
import types
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics._selection_kernels import select_kernel
from heuristics._types import BoolArray, FloatArray
from heuristics.pass_types import Pass, PassBatch
from heuristics.rating import PassRating
from heuristics.validation import check_numbers
from heuristics.world import GameState

_I = PassRating.INTERCEPTION
_R = PassRating.REDIRECT_GOAL_KICK
_G = PassRating.GOAL_KICK
_F = PassRating.FINISHER
_PR = PassRating.PRESSURE
_PA = PassRating.PASSABILITY


def _rating(key: Any, where: str) -> PassRating:
    if isinstance(key, PassRating):
        return key
    try:
        return PassRating(key)
    except ValueError:
        pass
    if isinstance(key, str) and key.upper() in PassRating.__members__:
        return PassRating[key.upper()]
    accepted = ", ".join(r.value for r in PassRating)
    raise ValueError(f"{where}: unknown rating {key!r} (accepted: {accepted})")


class RatingThresholds(Mapping[PassRating, float]):
    """A read-only, hashable, picklable mapping rating -> threshold (insertion order kept)."""

    __slots__ = ("_items",)

    def __init__(self, items: Iterable[tuple[PassRating, float]] = ()) -> None:
        self._items: tuple[tuple[PassRating, float], ...] = tuple(dict(items).items())

    def __getitem__(self, key: PassRating) -> float:
        for rating, value in self._items:
            if rating is key:
                return value
        raise KeyError(key)

    def __iter__(self) -> Iterator[PassRating]:
        return (rating for rating, _ in self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __hash__(self) -> int:
        return hash(frozenset(self._items))

    def __repr__(self) -> str:
        return "{" + ", ".join(f"{r.name}: {v}" for r, v in self._items) + "}"

    def __reduce__(
        self,
    ) -> tuple[type[RatingThresholds], tuple[tuple[tuple[PassRating, float], ...]]]:
        return (RatingThresholds, (self._items,))


def _thresholds(values: Mapping[Any, Any], where: str) -> RatingThresholds:
    if not isinstance(values, Mapping):
        raise ValueError(f"{where} must be a mapping rating -> threshold, got {values!r}")
    out: dict[PassRating, float] = {}
    for key, value in values.items():
        rating = _rating(key, where)
        number = float(value)
        if not math.isfinite(number):
            raise ValueError(f"{where}[{rating.value}] must be finite, got {value!r}")
        out[rating] = number
    return RatingThresholds(out.items())


@dataclass(frozen=True)
class SelectionPhase:
    """One row of the selection table.

    Attributes:
        name: phase name reported as ``selected_phase`` (e.g. ``"redirect"``).
        phase_score: the rating this phase maximises (used for grouping), or ``None``.
        min_scores: rating -> threshold; a pass is admissible only if every listed score is
            strictly greater than its threshold.
        relaxed_scores: rating -> threshold used instead of ``min_scores`` for the pass that
            continues the previous selection (selection hysteresis); ``None`` = no hysteresis.
            Ratings missing here keep their ``min_scores`` threshold.
        any_min_scores: rating -> threshold; if not empty, at least one listed score must be
            strictly greater than its threshold.
        grouping: keep only passes whose phase score exceeds ``grouping_factor · best``
            before picking (requires ``phase_score``).
        chip_only: consider chip passes only.
        game_states: the phase runs only in these game states; ``None`` = in every state.
        pick_order: ratings compared lexicographically (largest first) to pick one pass
            among the remaining ones; empty = ``(INTERCEPTION, phase_score)``.
    """

    name: str
    phase_score: PassRating | None
    min_scores: Mapping[PassRating, float]
    relaxed_scores: Mapping[PassRating, float] | None = None
    any_min_scores: Mapping[PassRating, float] = field(default_factory=RatingThresholds)
    grouping: bool = True
    chip_only: bool = False
    game_states: frozenset[GameState] | None = None
    pick_order: tuple[PassRating, ...] = ()

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"SelectionPhase.name must be a non-empty string, got {self.name!r}")
        where = f"SelectionPhase({self.name!r})"
        if self.phase_score is not None:
            set_(self, "phase_score", _rating(self.phase_score, f"{where}.phase_score"))
        set_(self, "min_scores", _thresholds(self.min_scores, f"{where}.min_scores"))
        set_(self, "any_min_scores", _thresholds(self.any_min_scores, f"{where}.any_min_scores"))
        if self.relaxed_scores is not None:
            relaxed = _thresholds(self.relaxed_scores, f"{where}.relaxed_scores")
            extra = set(relaxed) - set(self.min_scores)
            if extra:
                names = sorted(r.value for r in extra)
                raise ValueError(
                    f"{where}.relaxed_scores has ratings without a min_scores entry: {names}"
                )
            set_(self, "relaxed_scores", relaxed)
        if self.grouping and self.phase_score is None:
            raise ValueError(f"{where}: grouping=True needs a phase_score")
        if self.game_states is not None:
            states = frozenset(self.game_states)
            for state in states:
                if not isinstance(state, GameState):
                    raise ValueError(f"{where}.game_states must hold GameState, got {state!r}")
            set_(self, "game_states", states)
        order = tuple(_rating(r, f"{where}.pick_order") for r in self.pick_order)
        if not order:
            order = (_I,) if self.phase_score in (None, _I) else (_I, self.phase_score)
        set_(self, "pick_order", order)
        set_(self, "grouping", bool(self.grouping))
        set_(self, "chip_only", bool(self.chip_only))

    # ------------------------------------------------------------------ derived
    @property
    def uses_hysteresis(self) -> bool:
        """Whether relaxed thresholds apply to the continued previous selection."""
        return self.relaxed_scores is not None

    @property
    def ratings(self) -> frozenset[PassRating]:
        """Every rating this phase reads."""
        used = set(self.min_scores) | set(self.any_min_scores) | set(self.pick_order)
        if self.phase_score is not None:
            used.add(self.phase_score)
        return frozenset(used)

    def runs_in(self, game_state: GameState) -> bool:
        """Whether the phase is active in ``game_state``."""
        return self.game_states is None or game_state in self.game_states

    def admissible(
        self,
        scores: Mapping[PassRating, FloatArray],
        continues_previous: BoolArray,
        is_chip: BoolArray,
    ) -> BoolArray:
        """(n,) mask of the passes passing this phase's filter.

        ``scores`` maps every rating of :attr:`ratings` to an (n,) array; ``continues_previous``
        (n,) marks the pass(es) the relaxed thresholds apply to; ``is_chip`` (n,).
        NaN scores never pass a threshold.
        """
        ok = np.ones(is_chip.shape, dtype=bool)
        if self.chip_only:
            ok &= is_chip
        relaxed = self.relaxed_scores or {}
        for rating, threshold in self.min_scores.items():
            if rating in relaxed:
                limit = np.where(continues_previous, relaxed[rating], threshold)
                ok &= scores[rating] > limit
            else:
                ok &= scores[rating] > threshold
        if self.any_min_scores:
            any_ok = np.zeros_like(ok)
            for rating, threshold in self.any_min_scores.items():
                any_ok |= scores[rating] > threshold
            ok &= any_ok
        return ok

    # ------------------------------------------------------------------ (de)serialisation
    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (rating and game-state names as strings)."""
        return {
            "name": self.name,
            "phase_score": None if self.phase_score is None else self.phase_score.value,
            "min_scores": {r.value: v for r, v in self.min_scores.items()},
            "relaxed_scores": None
            if self.relaxed_scores is None
            else {r.value: v for r, v in self.relaxed_scores.items()},
            "any_min_scores": {r.value: v for r, v in self.any_min_scores.items()},
            "grouping": self.grouping,
            "chip_only": self.chip_only,
            "game_states": None
            if self.game_states is None
            else sorted(s.value for s in self.game_states),
            "pick_order": [r.value for r in self.pick_order],
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SelectionPhase:
        """Inverse of :meth:`to_dict`; unknown keys raise ``ValueError`` naming them."""
        unknown = set(data) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(
                f"unknown SelectionPhase key(s) {sorted(unknown)}; "
                f"accepted: {sorted(cls.__dataclass_fields__)}"
            )
        values = dict(data)
        states = values.get("game_states")
        if states is not None:
            try:
                values["game_states"] = frozenset(
                    s if isinstance(s, GameState) else GameState(s) for s in states
                )
            except ValueError as err:
                accepted = [s.value for s in GameState]
                raise ValueError(
                    f"SelectionPhase.game_states: {err} (accepted: {accepted})"
                ) from None
        if "pick_order" in values:
            values["pick_order"] = tuple(values["pick_order"])
        return cls(**values)


def _phase(
    name: str,
    score: PassRating,
    min_scores: dict[PassRating, float],
    relaxed: dict[PassRating, float],
) -> SelectionPhase:
    return SelectionPhase(
        name=name, phase_score=score, min_scores=min_scores, relaxed_scores=relaxed
    )


# Spec §10 table; relaxed values in brackets there.
REDIRECT_PHASE = _phase(
    "redirect", _R, {_I: 0.35, _R: 0.6, _PA: 0.7}, {_I: 0.15, _R: 0.4, _PA: 0.5}
)
GOAL_KICK_PHASE = _phase(
    "goal_kick", _G, {_I: 0.5, _G: 0.6, _PA: 0.7}, {_I: 0.3, _G: 0.5, _PA: 0.4}
)
FINISHER_PHASE = _phase("finisher", _F, {_I: 0.5, _F: 0.7, _PA: 0.7}, {_I: 0.3, _F: 0.6, _PA: 0.4})
PRESSURE_PHASE = _phase(
    "pressure", _PR, {_I: 0.5, _PR: 0.3, _PA: 0.7}, {_I: 0.3, _PR: 0.1, _PA: 0.3}
)
LAST_RESORT_PHASE = SelectionPhase(
    name="last_resort",
    phase_score=None,
    min_scores={_I: 0.5, _PA: 0.5},
    any_min_scores={_PR: 0.3, _G: 0.3, _R: 0.3},
    grouping=False,
    pick_order=(_I,),
)
FREE_KICK_CHIP_PHASE = SelectionPhase(
    name="free_kick_chip",
    phase_score=None,
    min_scores={},
    grouping=False,
    chip_only=True,
    game_states=frozenset({GameState.FREE_KICK_US, GameState.KICKOFF_US}),
    pick_order=(_PA, _I, _R, _G, _PR),
)

PAPER_PHASES: tuple[SelectionPhase, ...] = (
    REDIRECT_PHASE,
    GOAL_KICK_PHASE,
    PRESSURE_PHASE,
    LAST_RESORT_PHASE,
)
"""The paper's four phases (§2.4): redirect, goal kick, pressure, last resort (default)."""

RELEASE_PHASES: tuple[SelectionPhase, ...] = (
    REDIRECT_PHASE,
    GOAL_KICK_PHASE,
    FINISHER_PHASE,
    PRESSURE_PHASE,
    LAST_RESORT_PHASE,
    FREE_KICK_CHIP_PHASE,
)
"""The 2025 release's table (spec §10): the paper's phases plus finisher (third) and the chip
fallback during our free kick or kick-off (last)."""

PHASE_PRESETS: Mapping[str, tuple[SelectionPhase, ...]] = types.MappingProxyType(
    {"paper": PAPER_PHASES, "release": RELEASE_PHASES}
)
"""Preset name -> phase table (accepted by :meth:`SelectionConfig.from_dict`)."""


@dataclass(frozen=True)
class SelectionConfig:
    """Parameters of the selection stage (spec §10).

    Attributes:
        phases: the phase table, tried in order (default :data:`PAPER_PHASES`).
        grouping_factor: "close to the best" factor (``secondaryRatingGroupingFactor``).
        hysteresis_distance: a pass continues the previous selection if its target is closer
            than this to the previous selected target [m] (5 mm).
        kick_origin_match_distance: the previous selection counts only if its kick origin is
            closer than this to the current one [m] (50 mm).
    """

    phases: tuple[SelectionPhase, ...] = PAPER_PHASES
    grouping_factor: float = 0.95
    hysteresis_distance: float = 0.005
    kick_origin_match_distance: float = 0.05

    def __post_init__(self) -> None:
        phases = tuple(self.phases)
        for phase in phases:
            if not isinstance(phase, SelectionPhase):
                raise ValueError(f"SelectionConfig.phases must hold SelectionPhase, got {phase!r}")
        names = [p.name for p in phases]
        if len(set(names)) != len(names):
            raise ValueError(f"SelectionConfig.phases has duplicate names: {names}")
        object.__setattr__(self, "phases", phases)
        if not 0.0 < self.grouping_factor <= 1.0:
            raise ValueError(
                f"SelectionConfig.grouping_factor must be in (0, 1], got {self.grouping_factor}"
            )
        check_numbers(self, ">= 0", ("hysteresis_distance", "kick_origin_match_distance"))

    @classmethod
    def paper(cls, **overrides: Any) -> SelectionConfig:
        """The paper's four phases (the default)."""
        return cls(phases=PAPER_PHASES, **overrides)

    @classmethod
    def release(cls, **overrides: Any) -> SelectionConfig:
        """The release's five phases plus the free-kick chip fallback."""
        return cls(phases=RELEASE_PHASES, **overrides)

    @property
    def ratings(self) -> frozenset[PassRating]:
        """Every rating some phase reads."""
        used: set[PassRating] = set()
        for phase in self.phases:
            used |= phase.ratings
        return frozenset(used)

    def to_dict(self) -> dict[str, Any]:
        """Plain data; a preset table is written by its name (``"paper"`` / ``"release"``)."""
        phases: str | list[dict[str, Any]]
        for name, preset in PHASE_PRESETS.items():
            if self.phases == preset:
                phases = name
                break
        else:
            phases = [p.to_dict() for p in self.phases]
        return {
            "phases": phases,
            "grouping_factor": self.grouping_factor,
            "hysteresis_distance": self.hysteresis_distance,
            "kick_origin_match_distance": self.kick_origin_match_distance,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SelectionConfig:
        """Inverse of :meth:`to_dict`. ``phases`` may be a preset name or a list of phase
        dicts; unknown keys raise ``ValueError`` naming them."""
        unknown = set(data) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(
                f"unknown SelectionConfig key(s) {sorted(unknown)}; "
                f"accepted: {sorted(cls.__dataclass_fields__)}"
            )
        values = dict(data)
        if "phases" in values:
            values["phases"] = _phases_from(values["phases"])
        return cls(**values)


def _phases_from(value: Any) -> tuple[SelectionPhase, ...]:
    if isinstance(value, str):
        if value not in PHASE_PRESETS:
            raise ValueError(
                f"SelectionConfig.phases: unknown preset {value!r} "
                f"(accepted: {list(PHASE_PRESETS)})"
            )
        return PHASE_PRESETS[value]
    if not isinstance(value, Iterable):
        raise ValueError(f"SelectionConfig.phases must be a preset name or a list, got {value!r}")
    return tuple(p if isinstance(p, SelectionPhase) else SelectionPhase.from_dict(p) for p in value)


# ---------------------------------------------------------------------------------- the loop


def hysteresis_mask(
    batch: PassBatch, previous_selected: Pass | None, config: SelectionConfig
) -> BoolArray:
    """(n,) True for passes that continue ``previous_selected``.

    A pass continues it if the previous pass's kick origin (its ``source``) matches this pass's
    source within ``kick_origin_match_distance`` and the targets are closer than
    ``hysteresis_distance``. [QUIRK fixed: the release keys the lookup by the new kick origin,
    which almost never matches; here the matched old origin is used.]
    """
    n = len(batch)
    if previous_selected is None or n == 0:
        return np.zeros(n, dtype=bool)
    old_source = np.asarray(previous_selected.source, dtype=np.float64)
    old_target = np.asarray(previous_selected.target, dtype=np.float64)
    same_origin = np.hypot(*(batch.source - old_source).T) < config.kick_origin_match_distance
    same_target = np.hypot(*(batch.target - old_target).T) < config.hysteresis_distance
    result: BoolArray = same_origin & same_target
    return result


def _score_arrays(
    scores: Mapping[PassRating, ArrayLike], needed: Iterable[PassRating], n: int
) -> dict[PassRating, FloatArray]:
    out: dict[PassRating, FloatArray] = {}
    for rating in needed:
        if rating not in scores:
            given = sorted(r.value for r in scores)
            raise ValueError(f"scores lacks rating {rating.value!r} (given: {given})")
        arr = np.asarray(scores[rating], dtype=np.float64)
        if arr.shape != (n,):
            raise ValueError(f"scores[{rating.value}] must have shape ({n},), got {arr.shape}")
        out[rating] = arr
    return out


def _pick(
    phase: SelectionPhase,
    scores: Mapping[PassRating, FloatArray],
    mask: BoolArray,
    grouping_factor: float,
) -> int:
    candidates = mask
    if phase.grouping and phase.phase_score is not None:
        s = scores[phase.phase_score]
        best = float(np.max(s[mask]))
        # ``== best`` keeps the best itself when best <= 0 (a table without a threshold on it).
        candidates = mask & ((s > grouping_factor * best) | (s == best))
    index = np.flatnonzero(candidates)
    keys: list[NDArray[Any]] = [index]
    for rating in reversed(phase.pick_order):
        keys.append(np.nan_to_num(scores[rating][index], nan=-np.inf))
    # lexsort: last key is primary, ascending -> the last element is the lexicographic max,
    # exact ties resolved towards the highest index (see the module docstring).
    order = np.lexsort(keys)
    return int(index[order[-1]])


@dataclass(frozen=True, eq=False)
class _Encoded:
    """The active phases of one (config, game state) as arrays for
    :func:`heuristics._selection_kernels.select_kernel` (see there for the layout)."""

    phases: tuple[SelectionPhase, ...]
    needed: list[PassRating]
    flags: NDArray[np.int64]
    mins: FloatArray
    min_start: NDArray[np.int64]
    anys: FloatArray
    any_start: NDArray[np.int64]
    picks: NDArray[np.int64]
    pick_start: NDArray[np.int64]


def _encode_phases(phases: tuple[SelectionPhase, ...], needed: list[PassRating]) -> _Encoded:
    col = {r: i for i, r in enumerate(needed)}
    flags: list[list[int]] = []
    mins: list[list[float]] = []
    anys: list[list[float]] = []
    picks: list[int] = []
    min_start, any_start, pick_start = [0], [0], [0]
    for phase in phases:
        score_col = -1 if phase.phase_score is None else col[phase.phase_score]
        flags.append([int(phase.chip_only), int(phase.grouping), score_col])
        relaxed = phase.relaxed_scores or {}
        for rating, threshold in phase.min_scores.items():
            if rating in relaxed:
                mins.append([float(col[rating]), threshold, relaxed[rating], 1.0])
            else:
                mins.append([float(col[rating]), threshold, threshold, 0.0])
        anys.extend([float(col[r]), t] for r, t in phase.any_min_scores.items())
        picks.extend(col[r] for r in phase.pick_order)
        min_start.append(len(mins))
        any_start.append(len(anys))
        pick_start.append(len(picks))
    return _Encoded(
        phases,
        needed,
        np.array(flags, dtype=np.int64).reshape(-1, 3),
        np.array(mins, dtype=np.float64).reshape(-1, 4),
        np.array(min_start, dtype=np.int64),
        np.array(anys, dtype=np.float64).reshape(-1, 2),
        np.array(any_start, dtype=np.int64),
        np.array(picks, dtype=np.int64),
        np.array(pick_start, dtype=np.int64),
    )


_ACTIVE: list[tuple[SelectionConfig, GameState, _Encoded]] = []


def _active_phases(config: SelectionConfig, game_state: GameState) -> _Encoded:
    """The phases active in ``game_state``, every rating they read (sorted by name) and their
    array encoding, behind a one-entry identity cache (the pipeline asks with the same config
    every frame; the config is frozen)."""
    if _ACTIVE:
        cfg, state, encoded = _ACTIVE[0]
        if cfg is config and state is game_state:
            return encoded
    phases = tuple(p for p in config.phases if p.runs_in(game_state))
    used: set[PassRating] = set()
    for phase in phases:
        used |= phase.ratings
    encoded = _encode_phases(phases, sorted(used, key=lambda r: r.value))
    _ACTIVE[:] = [(config, game_state, encoded)]
    return encoded


def select(
    batch: PassBatch,
    scores: Mapping[PassRating, ArrayLike],
    game_state: GameState,
    previous_selected: Pass | None = None,
    config: SelectionConfig | None = None,
) -> tuple[int | None, str | None]:
    """Choose one pass by the phase table.

    Args:
        batch: the ``n`` rated passes (after all filters).
        scores: rating -> (n,) scores (after rating hysteresis; may exceed 1). Every rating the
            phases read must be present.
        game_state: the referee state (some phases run only in some states).
        previous_selected: the pass selected in the previous frame, or ``None``.
        config: phases and parameters (default :class:`SelectionConfig`).

    Returns:
        ``(index into batch, phase name)``, or ``(None, None)`` when no phase admits a pass.
    """
    config = SelectionConfig() if config is None else config
    if not isinstance(game_state, GameState):
        raise ValueError(f"game_state must be a GameState, got {game_state!r}")
    n = len(batch)
    if n == 0:
        return None, None
    enc = _active_phases(config, game_state)
    phases = enc.phases
    arrays = _score_arrays(scores, enc.needed, n)
    continues = hysteresis_mask(batch, previous_selected, config)
    is_chip = batch.is_chip
    if phases:
        # the phase loop below, compiled (same comparisons and tie rules)
        table = np.empty((n, max(len(enc.needed), 1)))
        for j, rating in enumerate(enc.needed):
            table[:, j] = arrays[rating]
        p, index = select_kernel(
            table,
            np.ascontiguousarray(continues, dtype=np.bool_),
            np.ascontiguousarray(is_chip, dtype=np.bool_),
            enc.flags,
            enc.mins,
            enc.min_start,
            enc.anys,
            enc.any_start,
            enc.picks,
            enc.pick_start,
            float(config.grouping_factor),
            np.empty(n, dtype=np.bool_),
        )
        if p < 0:
            return None, None
        if index >= 0:
            return index, phases[p].name
    for phase in phases:
        mask = phase.admissible(arrays, continues, is_chip)
        if mask.any():
            return _pick(phase, arrays, mask, config.grouping_factor), phase.name
    return None, None


def admissible_counts(
    batch: PassBatch,
    scores: Mapping[PassRating, ArrayLike],
    game_state: GameState,
    previous_selected: Pass | None = None,
    config: SelectionConfig | None = None,
) -> dict[str, int]:
    """How many passes each phase active in ``game_state`` admits (its filter only), in table
    order; explains a choice ("why no redirect?") without changing it."""
    config = SelectionConfig() if config is None else config
    n = len(batch)
    phases = [p for p in config.phases if p.runs_in(game_state)]
    if n == 0:
        return {p.name: 0 for p in phases}
    needed: set[PassRating] = set()
    for phase in phases:
        needed |= phase.ratings
    arrays = _score_arrays(scores, sorted(needed, key=lambda r: r.value), n)
    continues = hysteresis_mask(batch, previous_selected, config)
    return {
        p.name: int(np.count_nonzero(p.admissible(arrays, continues, batch.is_chip)))
        for p in phases
    }


def phase_names(phases: Sequence[SelectionPhase]) -> list[str]:
    """The names of a phase table, in order."""
    return [p.name for p in phases]


__all__ = [
    "FINISHER_PHASE",
    "FREE_KICK_CHIP_PHASE",
    "GOAL_KICK_PHASE",
    "LAST_RESORT_PHASE",
    "PAPER_PHASES",
    "PHASE_PRESETS",
    "PRESSURE_PHASE",
    "REDIRECT_PHASE",
    "RELEASE_PHASES",
    "RatingThresholds",
    "SelectionConfig",
    "SelectionPhase",
    "admissible_counts",
    "hysteresis_mask",
    "phase_names",
    "select",
]

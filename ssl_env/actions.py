"""Action space, candidate slots and action decoding.

Every agent has the action space ``Discrete(K + 2)``:

========  ==================================================================================
action    meaning
========  ==================================================================================
i < K     slot i of the agent's candidate table (:func:`candidate_slots`): for the ball carrier
          the i-th pass candidate of the pass pipeline, for every other robot "move to your
          i-th candidate reception spot"
K         shoot at the best goal target (ball carrier only; with no free target at the goal
          centre, which also serves as clearing the ball)
K + 1     hold: the carrier keeps the ball (dribbles / waits); the others take the heuristic
          positioning of :mod:`ssl_env.behaviours`
========  ==================================================================================

**Canonical slot order.** Carrier: the pipeline's rated passes sorted by INTERCEPTION score,
descending, ties in pipeline order; the first K are kept, except that the phase selector's pass, if
it would fall outside, replaces slot K-1 (so the heuristic choice is always available); slots are
then sorted again by the same key. Others: the robot's candidate reception spots
(``PipelineOutput.receiver_targets[robot]``), sorted by the INTERCEPTION score of the best pass
rated to that spot (within 5 mm), spots without a rated pass last in pipeline order; first K kept.

A slot is valid when it holds a candidate; ``shoot`` is valid for the ball carrier (the
observation's ``shoot`` block tells how open the goal is); ``hold`` is always valid. The mask
travels in the observation. An in-range but masked action is executed as ``hold`` (documented,
not an error); an out-of-range, NaN, boolean or non-integer action raises ``ValueError``.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from heuristics.rating import RATING_ORDER, PassRating

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

INTERCEPTION_COLUMN = RATING_ORDER.index(PassRating.INTERCEPTION)
"""Column of INTERCEPTION in ``PipelineOutput.score_array`` (PassRating declaration order)."""

SAME_TARGET_DISTANCE = 0.005
"""A rated pass belongs to a reception spot when its target lies this close [m] (spec §7.4)."""


class IntentKind(enum.IntEnum):
    """What a decoded action asks the robot to do."""

    PASS = 0
    MOVE = 1
    SHOOT = 2
    HOLD = 3


@dataclass(frozen=True)
class Intent:
    """A decoded action: ``kind``, the candidate slot (or -1), and the pass index (or -1)."""

    kind: IntentKind
    slot: int = -1
    pass_index: int = -1


@dataclass(frozen=True, eq=False)
class SlotTable:
    """The K candidate slots of one agent for one decision step.

    Attributes:
        is_carrier: whether the agent is the ball carrier (slots are passes) or not (spots).
        pass_index: (K,) index into ``PipelineOutput.batch`` of the slot's pass (carrier), or of
            the best pass rated to the slot's spot (others); -1 where there is none.
        target: (K, 2) slot target [m] (pass target or reception spot); 0 where invalid.
        valid: (K,) whether the slot holds a candidate.
        shoot_valid: whether the shoot action is available.
    """

    is_carrier: bool
    pass_index: IntArray
    target: FloatArray
    valid: BoolArray
    shoot_valid: bool

    def mask(self) -> NDArray[np.int8]:
        """(K + 2,) int8 action mask: the valid slots, shoot, hold (always 1)."""
        k = self.valid.shape[0]
        mask = np.zeros(k + 2, dtype=np.int8)
        mask[:k] = self.valid
        mask[k] = self.shoot_valid
        mask[k + 1] = 1
        return mask

    @classmethod
    def empty(cls, k: int, is_carrier: bool = False, shoot_valid: bool = False) -> SlotTable:
        """No candidates: only hold (and shoot if ``shoot_valid``)."""
        return cls(
            is_carrier=is_carrier,
            pass_index=np.full(k, -1, dtype=np.int64),
            target=np.zeros((k, 2)),
            valid=np.zeros(k, dtype=bool),
            shoot_valid=shoot_valid,
        )


def _descending_stable(key: FloatArray) -> IntArray:
    order: IntArray = np.argsort(-key, kind="stable").astype(np.int64)
    return order


def carrier_slots(
    score_array: FloatArray,
    targets: FloatArray,
    shooter: IntArray,
    carrier: int,
    selected: int | None,
    k: int,
    shoot_valid: bool,
) -> SlotTable:
    """Slots of the ball carrier: its rated passes in canonical order (module docstring).

    Args:
        score_array: (n, 6) pipeline scores in PassRating order.
        targets: (n, 2) pass targets [m].
        shooter: (n,) shooter index of every pass; only passes kicked by ``carrier`` are used.
        carrier: robot index of the carrier.
        selected: the phase selector's pass (index into the n passes) or ``None``.
        k: number of slots.
        shoot_valid: whether a goal target exists.
    """
    own = np.flatnonzero(shooter == carrier)
    order = own[_descending_stable(score_array[own, INTERCEPTION_COLUMN])]
    chosen = order[:k]
    if selected is not None and selected in own and selected not in chosen:
        chosen = np.concatenate([chosen[: k - 1], [selected]])
        chosen = chosen[_descending_stable(score_array[chosen, INTERCEPTION_COLUMN])]
    table = SlotTable.empty(k, is_carrier=True, shoot_valid=shoot_valid)
    n = chosen.shape[0]
    table.pass_index[:n] = chosen
    table.target[:n] = targets[chosen]
    table.valid[:n] = True
    return table


def receiver_slots(
    spots: FloatArray,
    score_array: FloatArray,
    targets: FloatArray,
    receiver: IntArray,
    robot: int,
    k: int,
) -> SlotTable:
    """Slots of a robot without the ball: its reception spots in canonical order.

    Args:
        spots: (m, 2) the robot's candidate reception spots [m] (pipeline order).
        score_array: (n, 6) pipeline scores; targets (n, 2); receiver (n,) of the rated passes.
        robot: the robot's index.
        k: number of slots.
    """
    table = SlotTable.empty(k)
    m = spots.shape[0]
    if m == 0:
        return table
    best = np.full(m, -1, dtype=np.int64)
    key = np.full(m, -np.inf)
    own = np.flatnonzero(receiver == robot)
    if own.size:
        dist = np.linalg.norm(spots[:, None, :] - targets[None, own, :], axis=2)  # (m, n_own)
        near = dist < SAME_TARGET_DISTANCE
        scores = np.where(near, score_array[own, INTERCEPTION_COLUMN][None, :], -np.inf)
        has = near.any(axis=1)
        arg = np.argmax(scores, axis=1)
        best = np.where(has, own[arg], -1).astype(np.int64)
        key = np.where(has, scores[np.arange(m), arg], -np.inf)
    order = _descending_stable(key)[:k]
    n = order.shape[0]
    table.pass_index[:n] = best[order]
    table.target[:n] = spots[order]
    table.valid[:n] = True
    return table


def validate_action(action: Any, n_actions: int, agent: str) -> int:
    """The action as an ``int`` in ``[0, n_actions)``; anything else raises ``ValueError``.

    Accepted: a Python ``int`` or a numpy integer scalar / 0-d or 1-element integer array, or
    any array-like of those (an object with ``__array__``, e.g. a 0-d torch tensor; duck typed,
    so torch is never imported here).
    """
    value = action
    if not isinstance(value, (int, np.integer, np.ndarray)) and hasattr(value, "__array__"):
        try:
            value = np.asarray(value)
        except Exception as exc:  # e.g. a tensor on a GPU or one that requires grad
            raise ValueError(
                f"action for {agent!r} must be a single integer in [0, {n_actions - 1}], got "
                f"{type(action).__name__} that does not convert to a numpy array: {exc}"
            ) from exc
    if isinstance(value, np.ndarray):
        if value.size != 1:
            raise ValueError(
                f"action for {agent!r} must be a single integer in [0, {n_actions - 1}], "
                f"got an array of shape {value.shape}"
            )
        value = value.reshape(()).item() if value.dtype.kind in "iu" else value.reshape(())
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(
            f"action for {agent!r} must be an integer in [0, {n_actions - 1}], "
            f"got a bool {action!r}"
        )
    if isinstance(value, np.integer):
        value = int(value)
    if not isinstance(value, int):
        raise ValueError(
            f"action for {agent!r} must be an integer in [0, {n_actions - 1}] "
            f"(Discrete({n_actions})), got {action!r} of type {type(action).__name__}"
        )
    if not 0 <= value < n_actions:
        raise ValueError(
            f"action {value} for {agent!r} is out of range; accepted: integers 0..{n_actions - 1} "
            f"(K={n_actions - 2} slots, {n_actions - 2} = shoot, {n_actions - 1} = hold)"
        )
    return value


def decode_action(action: int, slots: SlotTable) -> Intent:
    """Turn a validated action into an :class:`Intent`; masked actions become ``HOLD``."""
    k = slots.valid.shape[0]
    if action < k:
        if not slots.valid[action]:
            return Intent(IntentKind.HOLD)
        if slots.is_carrier:
            return Intent(IntentKind.PASS, slot=action, pass_index=int(slots.pass_index[action]))
        return Intent(IntentKind.MOVE, slot=action, pass_index=int(slots.pass_index[action]))
    if action == k:
        return Intent(IntentKind.SHOOT) if slots.shoot_valid else Intent(IntentKind.HOLD)
    return Intent(IntentKind.HOLD)


def decode_actions(
    actions: Any, possible_agents: Sequence[str], n_actions: int, slots: Sequence[SlotTable]
) -> dict[int, Intent]:
    """Validate every action of ``actions`` (agent id → action; before anything is decoded, so
    a bad one changes nothing) and decode it with the agent's ``slots``; robot index → intent.
    Agents left out hold. Not a mapping, an unknown agent or a malformed action raise
    ``ValueError``."""
    if not isinstance(actions, Mapping):
        raise ValueError(
            f"actions must be a mapping agent id → action, got {type(actions).__name__}"
        )
    chosen: dict[int, int] = {}
    for agent, action in actions.items():
        if agent not in possible_agents:
            raise ValueError(f"unknown agent {agent!r}; accepted: {list(possible_agents)}")
        chosen[possible_agents.index(agent)] = validate_action(action, n_actions, agent)
    return {i: decode_action(a, slots[i]) for i, a in chosen.items()}


__all__ = [
    "INTERCEPTION_COLUMN",
    "Intent",
    "IntentKind",
    "SlotTable",
    "carrier_slots",
    "decode_action",
    "decode_actions",
    "receiver_slots",
    "validate_action",
]

"""Info modes of the env (``parallel_env(..., infos="full" | "numeric")``) and the state space.

``"full"`` (default) is the rich per-agent info of the env docstring (strings, ``None``, nested
dicts, variable-length lists of events and passes, a copy of the action mask). Clients that stack
infos into arrays (TorchRL's ``PettingZooWrapper``, Tianshou's buffers) cannot take those, so
``"numeric"`` gives a flat dict of Python scalars (``int``, ``float``, ``bool``: shape ``()``),
the same keys in the same order every step, and no copy of the action mask (it is in the
observation):

=========================  =======  ========================================================
key                        type     meaning
=========================  =======  ========================================================
``heuristic_action``       int      what the TIGERs strategy would do (as in ``"full"``)
``is_carrier``             bool     this agent has the ball
``carrier``                int      index of the carrier in ``possible_agents``, -1 for none
``shoot_score``            float    direct goal-shot score of the carrier, [0, 1]
``time``                   float    simulated time since the reset [s]
``decision_steps``         int      steps since the reset
``end_reason``             int      0 while running, else 1 + index in :data:`END_REASONS`
``reward_<c>``             float    weighted reward component ``c`` of the step
                                    (:data:`REWARD_COMPONENTS`; they sum to the reward)
``tally_<c>``              float    the raw component (count or seconds)
``stats_<s>``              float    episode counter ``s`` (:data:`STATS`; seconds for
                                    ``possession_time``)
``events_<k>``             int      events of kind ``k`` this step (:data:`EVENT_KINDS`)
``passes_ended``           int      our passes that ended this step (``len(pass_events)``)
``passes_tracked``         int      passes the tracker finished this step
=========================  =======  ========================================================

The info mode changes what the env reports, never what it simulates: seeded episodes are the same
in both modes. :class:`NumericInfos` builds the common part once per step and each agent's dict
as one copy of it plus three entries.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any, cast

import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from ssl_env.rewards import StepTally

INFO_MODES = ("full", "numeric")
"""Accepted values of the ``infos`` argument."""

END_REASONS = (
    "goal",
    "conceded",
    "ball_out",
    "left_region",
    "foul",
    "possession_lost",
    "time_limit",
)
"""``info["end_reason"]`` names; the numeric code is 1 + the index (0: not ended)."""

REWARD_COMPONENTS = tuple(f.name for f in dataclasses.fields(StepTally))
"""Reward components (the :class:`~ssl_env.rewards.StepTally` fields) in key order."""

STATS = (
    "passes_attempted",
    "passes_completed",
    "shots",
    "interceptions",
    "goals",
    "conceded",
    "ball_out",
    "possession_time",
)
"""Episode counters of ``info["stats"]`` in key order (the env counts exactly these)."""

EVENT_KINDS = (
    "kick",
    "capture",
    "pass_received",
    "interception",
    "touch",
    "goal",
    "foul",
    "game_state",
    "out",
    "pass_aborted",
)
"""Event kinds counted in ``events_<kind>`` (``info["events"]``: physics and referee events, and
``pass_aborted``: a pass being prepared was aborted by its re-planning, :mod:`ssl_env.replan`)."""

_END_CODES = {name: i + 1 for i, name in enumerate(END_REASONS)}


def check_infos_mode(value: Any) -> str:
    """``value`` if it is one of :data:`INFO_MODES`, else ``ValueError`` naming them."""
    if not isinstance(value, str) or value not in INFO_MODES:
        raise ValueError(f"infos must be one of {list(INFO_MODES)}, got {value!r}")
    return value


def numeric_keys() -> tuple[str, ...]:
    """Every key of a numeric info, in order."""
    return (
        "heuristic_action",
        "is_carrier",
        "carrier",
        "shoot_score",
        "time",
        "decision_steps",
        "end_reason",
        *(f"reward_{c}" for c in REWARD_COMPONENTS),
        *(f"tally_{c}" for c in REWARD_COMPONENTS),
        *(f"stats_{s}" for s in STATS),
        *(f"events_{k}" for k in EVENT_KINDS),
        "passes_ended",
        "passes_tracked",
    )


class NumericInfos:
    """Builds the ``infos="numeric"`` dicts (module docstring). Stateless apart from key names
    prepared once."""

    def __init__(self) -> None:
        self._reward_keys = tuple((c, f"reward_{c}") for c in REWARD_COMPONENTS)
        self._tally_keys = tuple((c, f"tally_{c}") for c in REWARD_COMPONENTS)
        self._stats_keys = tuple((s, f"stats_{s}") for s in STATS)
        self._event_keys = {k: f"events_{k}" for k in EVENT_KINDS}

    def build(
        self,
        agents: Sequence[str],
        live: Sequence[str],
        *,
        carrier: int | None,
        heuristic: Sequence[int],
        shoot_score: float,
        time: float,
        decision_steps: int,
        end_reason: str | None,
        weighted: Mapping[str, float],
        tally: Mapping[str, float],
        stats: Mapping[str, float],
        events: Sequence[str],
        passes_ended: int,
        passes_tracked: int,
    ) -> dict[str, dict[str, Any]]:
        """Per live agent its numeric info.

        Args:
            agents: ``possible_agents`` (their order gives the indices); ``live``: the agents
                that get an info. ``carrier``: index or ``None``; ``heuristic``: the heuristic
                action per index. The rest as named in the module docstring; ``weighted`` /
                ``tally`` / ``stats`` map the names of :data:`REWARD_COMPONENTS` /
                :data:`STATS` to floats, ``events`` lists the kinds seen this step.

        Raises:
            ValueError: an end reason or event kind this module does not know (add it to
                :data:`END_REASONS` / :data:`EVENT_KINDS`).
        """
        if end_reason is None:
            end_code = 0
        elif end_reason in _END_CODES:
            end_code = _END_CODES[end_reason]
        else:
            raise ValueError(
                f"end reason {end_reason!r} has no numeric code; add it to "
                f"ssl_env.infos.END_REASONS {list(END_REASONS)}"
            )
        common: dict[str, Any] = {
            "heuristic_action": 0,
            "is_carrier": False,
            "carrier": -1 if carrier is None else int(carrier),
            "shoot_score": float(shoot_score),
            "time": float(time),
            "decision_steps": int(decision_steps),
            "end_reason": end_code,
        }
        for name, key in self._reward_keys:
            common[key] = float(weighted[name])
        for name, key in self._tally_keys:
            common[key] = float(tally[name])
        for name, key in self._stats_keys:
            common[key] = float(stats[name])
        counts = dict.fromkeys(self._event_keys.values(), 0)
        for kind in events:
            event_key = self._event_keys.get(kind)
            if event_key is None:
                raise ValueError(
                    f"event kind {kind!r} has no numeric count; add it to "
                    f"ssl_env.infos.EVENT_KINDS {list(EVENT_KINDS)}"
                )
            counts[event_key] += 1
        common.update(counts)
        common["passes_ended"] = int(passes_ended)
        common["passes_tracked"] = int(passes_tracked)
        index = {a: i for i, a in enumerate(agents)}
        out: dict[str, dict[str, Any]] = {}
        for agent in live:
            i = index[agent]
            info = common.copy()
            info["heuristic_action"] = int(heuristic[i])
            info["is_carrier"] = carrier == i
            out[agent] = info
        return out


def state_space(observation_space: spaces.Space[Any]) -> spaces.Box:
    """The Box of ``SslParallelEnv.state()``: the observation Box's bounds as float64."""
    if not isinstance(observation_space, spaces.Box):
        raise ValueError(f"observation_space must be a Box, got {type(observation_space).__name__}")
    low = cast("NDArray[np.float64]", np.asarray(observation_space.low, dtype=np.float64))
    high = cast("NDArray[np.float64]", np.asarray(observation_space.high, dtype=np.float64))
    return spaces.Box(low=low, high=high, dtype=np.float64)


__all__ = [
    "END_REASONS",
    "EVENT_KINDS",
    "INFO_MODES",
    "REWARD_COMPONENTS",
    "STATS",
    "NumericInfos",
    "check_infos_mode",
    "numeric_keys",
    "state_space",
]

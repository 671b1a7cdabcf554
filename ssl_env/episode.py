"""The state of one episode of :class:`~ssl_env.env.SslParallelEnv` (``reset`` builds it)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from heuristics.passes import Pass
from ssl_env.accounting import EpisodeLedger
from ssl_env.behaviours import Task
from ssl_env.opponents import OpponentTeam
from ssl_env.rewards import StepTally
from ssl_env.scenarios import REACTING_PROFILES

if TYPE_CHECKING:
    from heuristics.pipeline import PipelineOutput
    from ssl_env.replan import Preparation


@dataclasses.dataclass
class Episode:
    """Everything one episode changes (``reset`` builds a fresh one), n = our robots.

    Attributes:
        opponents: the scripted opponent team of the episode.
        their_markers: (m,) the opponents the pipeline treats as man-to-man markers.
        ledger: events, counters, passes and the episode end (:mod:`ssl_env.accounting`).
        anchors: (n, 2) [m] our robots' home positions (the start formation).
        tasks: our robots' tasks.
        positions: (n, 2) [m] current positioning targets.
        commanded: the task each robot's current skill command was made for.
        start_time: simulation time of the episode start [s].
        held_since: when our last reception happened [s].
        selected_pass: the last decision's selected pass (selector hysteresis, tracker plan).
        previous: the last pipeline output (``previous=`` of the next run).
        preparing: the pass being prepared and re-planned (:mod:`ssl_env.replan`), or ``None``.
        tracked: the pass tracker's records not reported yet (``info["tracked_passes"]``).
        frames: physics frames of the episode; steps: decision steps.
        last_tally, last_weighted: the last step's raw and weighted reward components.
    """

    opponents: OpponentTeam
    their_markers: NDArray[np.bool_]
    ledger: EpisodeLedger
    anchors: NDArray[np.float64]
    tasks: list[Task]
    positions: NDArray[np.float64]
    commanded: list[Task | None]
    start_time: float
    held_since: float
    selected_pass: Pass | None = None
    previous: PipelineOutput | None = None
    preparing: Preparation | None = None
    tracked: list[dict[str, Any]] = dataclasses.field(default_factory=list)
    frames: int = 0
    steps: int = 0
    last_tally: StepTally = dataclasses.field(default_factory=StepTally)
    last_weighted: dict[str, float] = dataclasses.field(default_factory=dict)


def marker_flags(roles: Sequence[str], mode: str) -> NDArray[np.bool_]:
    """(m,) read-only: the opponents the interception rater treats as man-to-man markers
    (``opponent_markers``: ``"all"``, ``"reacting"`` profiles, or ``"none"``)."""
    markers = np.array(
        [mode == "all" or (mode == "reacting" and r in REACTING_PROFILES) for r in roles],
        dtype=bool,
    )
    markers.setflags(write=False)
    return markers


__all__ = ["Episode", "marker_flags"]

"""Episode accounting: one frame's events → the step's reward tally, the episode counters, the
ground-truth pass records and the episode end.

No simulator here: :class:`EpisodeLedger` reads the events (:class:`~ssl_env.physics.Event`)
and the few facts the env passes in (the kicker's task, who touched the ball last, the receiver's
position), updates its own counters and returns a :class:`Reaction` telling the env which task
changes and restarts follow. Tasks and the simulator stay the env's.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from heuristics.geometry import BALL_RADIUS
from heuristics.passes import KickType, Pass
from heuristics.tracking import PassOutcome, PassStatistics, TrackedPass, TrackingConfig
from heuristics.zones import ZoneGrid
from ssl_env.behaviours import Task, TaskKind
from ssl_env.infos import END_REASONS, STATS
from ssl_env.physics import Event
from ssl_env.rewards import StepTally

FRAME_DT = 1.0 / 60.0
"""One physics frame [s]."""

PASS_ETA_FALLBACK = 2.0
"""Planned duration [s] assumed for a pass kicked without a plan."""
PASS_GRACE = 1.5
"""A pass still open this long [s] after its planned arrival has timed out."""
PASS_STOPPED_SPEED = 0.2
"""A pass whose ball is slower than this [m/s] after its planned arrival has ended."""

_CAPTURES = ("capture", "pass_received", "interception")


@dataclasses.dataclass
class OngoingPass:
    """Our pass between its kick and its end (reception, interception, out or timeout).

    Attributes:
        kicker: robot index of the shooter.
        receiver: planned receiver (robot index, -1 for none).
        target: planned target (x, y) [m].
        kick: kick device.
        plan: the pipeline's pass (``None`` when kicked without one).
        kick_time: simulation time of the kick [s].
        eta: planned arrival time [s].
        deadline: time after which the pass has timed out [s].
    """

    kicker: int
    receiver: int
    target: tuple[float, float]
    kick: KickType
    plan: Pass | None
    kick_time: float
    eta: float
    deadline: float

    @classmethod
    def kicked(cls, kicker: int, task: Task, plan: Pass | None, now: float) -> OngoingPass:
        """The pass ``task`` of ``kicker`` kicked at ``now`` [s] with the pipeline's ``plan``."""
        duration = PASS_ETA_FALLBACK if plan is None else plan.duration
        return cls(
            kicker=kicker,
            receiver=task.receiver,
            target=task.target,
            kick=task.kick,
            plan=plan,
            kick_time=now,
            eta=now + duration,
            deadline=now + duration + PASS_GRACE,
        )

    def is_over(self, now: float, ball_speed: float) -> bool:
        """Past its deadline, or past its planned arrival with the ball (nearly) stopped."""
        return now > self.deadline or (ball_speed < PASS_STOPPED_SPEED and now > self.eta)

    def record(
        self, end_time: float, outcome: PassOutcome, end_robot: tuple[str, int] | None
    ) -> dict[str, Any]:
        """The ``info["pass_events"]`` entry of this pass ended at ``end_time`` [s]."""
        return {
            "kick_time": self.kick_time,
            "end_time": end_time,
            "shooter": self.kicker,
            "receiver": self.receiver,
            "target": [float(self.target[0]), float(self.target[1])],
            "kick": self.kick.name,
            "pass": self.plan,
            "outcome": outcome.value,
            "end_robot": end_robot,
        }


def judge_reception(
    ongoing: OngoingPass,
    receiver_pos: NDArray[np.float64],
    now: float,
    config: TrackingConfig,
) -> PassOutcome:
    """Ground-truth success of a pass that reached its intended receiver at ``now`` [s], by the
    rule of paper §3.2 / spec §11 (the tracker's test): the receiver (position (2,) [m]) is
    within ``success_target_distance`` of the planned target and the ball arrived within
    ``success_time_tolerance`` of kick time + planned duration."""
    plan = ongoing.plan
    if plan is None:
        return PassOutcome.SUCCESS
    if float(np.hypot(*(receiver_pos - np.asarray(plan.target)))) >= config.success_target_distance:
        return PassOutcome.MISSED_TARGET
    late = now - (ongoing.kick_time + plan.duration)
    if late >= config.success_time_tolerance:
        return PassOutcome.TOO_LATE
    if late <= -config.success_time_tolerance:
        return PassOutcome.TOO_EARLY
    return PassOutcome.SUCCESS


def record_statistics(
    statistics: PassStatistics,
    zones: ZoneGrid,
    ongoing: OngoingPass,
    now: float,
    outcome: PassOutcome,
    end_robot: tuple[str, int] | None,
) -> None:
    """Count the ground-truth ``outcome`` of the pass ``ongoing`` ended at ``now`` [s] in
    ``statistics`` (spec §12; nothing for a pass kicked without a plan)."""
    plan = ongoing.plan
    if plan is None:
        return
    zone = zones.zone_of(np.array([plan.source, plan.target]))
    statistics.record(
        TrackedPass(
            pass_=plan,
            kick_time=ongoing.kick_time,
            end_time=now,
            kicker=ongoing.kicker,
            outcome=outcome,
            origin_zone=int(zone[0]),
            target_zone=int(zone[1]),
            line_reached_on_time=outcome is PassOutcome.SUCCESS,
            fit_score=1.0,
            end_robot=end_robot,
        )
    )


def ball_left(ball_xy: tuple[float, float], region: tuple[float, float, float, float]) -> bool:
    """Whether the ball at ``ball_xy`` (x, y) [m] is wholly outside the play ``region``
    (x0, x1, y0, y1) [m]: its centre beyond an edge by more than its radius."""
    x, y = ball_xy
    m = BALL_RADIUS
    return bool(x < region[0] - m or x > region[1] + m or y < region[2] - m or y > region[3] + m)


@dataclasses.dataclass(frozen=True)
class Reaction:
    """What the env does after :meth:`EpisodeLedger.on_event`, in this order.

    Attributes:
        gained: one of our robots gained the ball (a decision point).
        free_receiver: robot whose receiving task ends (the receiver of a pass that ended).
        hold: robot that now holds the ball (task ``HOLD`` from now).
        release: robot whose task goes back to its default.
        restart: the reason of a restart (``goal``, ``conceded``, ``ball_out``, ``foul``); in
            games the env re-places the ball, otherwise the episode has ended.
        kickoff_for: the team that scored (the other one kicks off), with ``restart``.
    """

    gained: bool = False
    free_receiver: int | None = None
    hold: int | None = None
    release: int | None = None
    restart: str | None = None
    kickoff_for: str | None = None


_NOTHING = Reaction()


@dataclasses.dataclass
class EpisodeLedger:
    """The accounting state of one episode (see the module docstring).

    Attributes:
        game: a game scenario (goals and out-balls restart play; nothing terminates).
        tracking: the success rule of passes (:func:`judge_reception`).
        zones: zone grid of the ground-truth pass statistics.
        statistics: where ended passes are recorded (``statistics_source="ground_truth"``) or
            ``None``.
        stats: episode counters (:data:`STATS`).
        control: the team in control of the ball (``"blue"``, ``"yellow"`` or ``None``).
        ongoing: our pass in flight.
        plans: the pipeline's pass of each robot told to pass and not kicked yet.
        pass_events: ended passes not reported yet (``info["pass_events"]``).
        events: kinds of the events not reported yet (``info["events"]``).
        terminal: the episode has terminated.
        end_reason: why it ended (:data:`END_REASONS`).
    """

    game: bool
    tracking: TrackingConfig
    zones: ZoneGrid
    statistics: PassStatistics | None = None
    stats: dict[str, float] = dataclasses.field(default_factory=lambda: dict.fromkeys(STATS, 0.0))
    control: str | None = None
    ongoing: OngoingPass | None = None
    plans: dict[int, Pass] = dataclasses.field(default_factory=dict)
    pass_events: list[dict[str, Any]] = dataclasses.field(default_factory=list)
    events: list[str] = dataclasses.field(default_factory=list)
    terminal: bool = False
    end_reason: str | None = None

    def end(self, reason: str) -> None:
        """Terminate the episode (the first reason stays)."""
        if not self.terminal:
            self.terminal = True
            self.end_reason = reason

    def end_pass(
        self,
        now: float,
        outcome: PassOutcome = PassOutcome.TIMEOUT,
        end_robot: tuple[str, int] | None = None,
    ) -> int | None:
        """Close the ongoing pass at ``now`` [s], report it and count it in the ground-truth
        statistics (spec §12); returns its receiver (whose task ends) or ``None`` if no pass
        was in flight."""
        ongoing, self.ongoing = self.ongoing, None
        if ongoing is None:
            return None
        self.pass_events.append(ongoing.record(now, outcome, end_robot))
        if self.statistics is not None:
            record_statistics(self.statistics, self.zones, ongoing, now, outcome, end_robot)
        return ongoing.receiver

    def on_event(
        self,
        ev: Event,
        tally: StepTally,
        counting: bool,
        now: float,
        tasks: Sequence[Task],
        blue_touched_last: bool,
        blue_position: Callable[[int], NDArray[np.float64]],
    ) -> Reaction:
        """Account one event at ``now`` [s] into ``tally`` and (with ``counting``; not in the
        warm-up before the first decision) the counters. ``tasks``: our robots' tasks now;
        ``blue_touched_last``: we touched the ball last; ``blue_position(i)``: robot i's
        position (2,) [m], asked only to judge a reception."""
        if counting:
            self.events.append(ev.kind)
        if ev.kind == "kick" and ev.team == "blue" and ev.robot is not None:
            task = tasks[ev.robot]
            if task.kind is TaskKind.PASS:
                self.stats["passes_attempted"] += counting
                plan = self.plans.pop(ev.robot, None)
                self.ongoing = OngoingPass.kicked(ev.robot, task, plan, now)
            elif task.kind is TaskKind.SHOOT:
                self.stats["shots"] += counting
            return Reaction(release=ev.robot)
        if ev.kind in _CAPTURES and ev.robot is not None:
            if ev.team == "blue":
                return self._blue_gained(ev, tally, counting, now, blue_position)
            if ev.team == "yellow" and self.control != "yellow":
                if self.control == "blue" or self.ongoing is not None:
                    tally.possession_lost += 1
                    self.stats["interceptions"] += counting
                    if not self.game:
                        self.end("possession_lost")
                receiver = self.end_pass(now, PassOutcome.INTERCEPTED, ("theirs", ev.robot))
                self.control = "yellow"
                return Reaction(free_receiver=receiver)
            return _NOTHING
        if ev.kind == "goal":
            if ev.team == "blue":
                tally.goal += 1
                self.stats["goals"] += counting
                return self._restart(now, "goal", kickoff_for="blue")
            tally.conceded += 1
            self.stats["conceded"] += counting
            return self._restart(now, "conceded", kickoff_for="yellow")
        if ev.kind == "out":
            if blue_touched_last:
                tally.ball_out += 1
                self.stats["ball_out"] += counting
            return self._restart(now, "ball_out")
        if ev.kind == "foul":
            return self._restart(now, "foul")
        return _NOTHING

    def _blue_gained(
        self,
        ev: Event,
        tally: StepTally,
        counting: bool,
        now: float,
        blue_position: Callable[[int], NDArray[np.float64]],
    ) -> Reaction:
        assert ev.robot is not None
        outcome = PassOutcome.WRONG_RECEIVER
        ongoing = self.ongoing
        if ongoing is not None and ev.robot != ongoing.kicker:
            tally.pass_completed += 1
            self.stats["passes_completed"] += counting
            if ev.robot == ongoing.receiver:
                outcome = judge_reception(ongoing, blue_position(ev.robot), now, self.tracking)
        receiver = self.end_pass(now, outcome, ("ours", ev.robot))
        self.control = "blue"
        if ev.details.get("redirect"):
            # one-touch redirect: the ball is kicked on at once (a shot), nobody holds it, so
            # this is not a decision point
            self.stats["shots"] += counting
            return Reaction(free_receiver=receiver, release=ev.robot)
        return Reaction(gained=True, free_receiver=receiver, hold=ev.robot)

    def _restart(self, now: float, reason: str, kickoff_for: str | None = None) -> Reaction:
        """A goal, out-ball or foul: non-game scenarios end here, games restart."""
        receiver = self.end_pass(now, PassOutcome.OUT)
        self.control = None
        if not self.game:
            self.end(reason)
        return Reaction(free_receiver=receiver, restart=reason, kickoff_for=kickoff_for)

    def end_frame(
        self,
        tally: StepTally,
        counting: bool,
        left_region: bool,
        blue_touched_last: bool,
        possession: tuple[str, int] | None,
    ) -> None:
        """After a frame's events: the ball leaving the play region (``left_region``) ends the
        episode (an out-ball if we touched it last); time elapsed and time held."""
        if left_region:
            if blue_touched_last:
                tally.ball_out += 1
                self.stats["ball_out"] += counting
            self.end("left_region")
        tally.time_elapsed += FRAME_DT
        if self.control == "blue" and (possession is None or possession[0] == "blue"):
            tally.time_held += FRAME_DT
            self.stats["possession_time"] += FRAME_DT * counting

    def episode_end(self, time_up: bool, out_of_steps: bool) -> tuple[bool, bool]:
        """``(terminated, truncated)`` after a step; a truncation sets ``time_limit``."""
        if self.terminal:
            return True, False
        if time_up or out_of_steps:
            self.end_reason = "time_limit"
            return False, True
        return False, False

    def take_reports(self) -> tuple[list[str], list[dict[str, Any]]]:
        """The events and ended passes since the last call (for the infos); clears them."""
        events, passes = self.events, self.pass_events
        self.events, self.pass_events = [], []
        return events, passes


__all__ = [
    "END_REASONS",
    "FRAME_DT",
    "STATS",
    "EpisodeLedger",
    "OngoingPass",
    "Reaction",
    "ball_left",
    "judge_reception",
    "record_statistics",
]

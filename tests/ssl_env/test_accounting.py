"""Episode accounting on canned events (no simulator): tally, counters, pass records, end."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics.geometry import Field
from heuristics.passes import KickType, Pass, ReceiveMode
from heuristics.tracking import PassOutcome, PassStatistics, TrackingConfig
from heuristics.zones import ZoneGrid
from ssl_env.accounting import (
    FRAME_DT,
    STATS,
    EpisodeLedger,
    OngoingPass,
    Reaction,
    judge_reception,
)
from ssl_env.behaviours import Task, TaskKind
from ssl_env.physics import Event
from ssl_env.rewards import StepTally

FIELD = Field.div_b()
TRACKING = TrackingConfig()


def _plan(duration: float = 1.0, target: tuple[float, float] = (2.0, 1.0)) -> Pass:
    return Pass(
        source=(0.0, 0.0),
        target=target,
        kick=KickType.STRAIGHT,
        duration=duration,
        kick_speed=3.0,
        receiving_speed=1.0,
        shooter=0,
        receiver=1,
        receive_mode=ReceiveMode.RECEIVE,
        preparation_time=0.0,
        kick_vel=(3.0, 0.0, 0.0),
    )


def _ledger(game: bool = False, statistics: PassStatistics | None = None) -> EpisodeLedger:
    return EpisodeLedger(game=game, tracking=TRACKING, zones=ZoneGrid(FIELD), statistics=statistics)


def _ev(kind: str, team: str | None, robot: int | None, **details: object) -> Event:
    return Event(kind, team, robot, 0.0, (0.0, 0.0), dict(details))  # type: ignore[arg-type]


def _tasks(pass_robot: int = 0) -> list[Task]:
    tasks = [Task(TaskKind.POSITION) for _ in range(3)]
    tasks[pass_robot] = Task(TaskKind.PASS, target=(2.0, 1.0), receiver=1)
    return tasks


def _feed(
    ledger: EpisodeLedger,
    ev: Event,
    now: float,
    tally: StepTally,
    tasks: list[Task] | None = None,
    receiver_pos: tuple[float, float] = (2.0, 1.0),
    blue_touched_last: bool = True,
) -> Reaction:
    return ledger.on_event(
        ev,
        tally,
        True,
        now,
        tasks if tasks is not None else _tasks(),
        blue_touched_last,
        lambda i: np.array(receiver_pos),
    )


def test_kick_of_a_pass_task_starts_a_pass_with_its_plan() -> None:
    ledger, tally = _ledger(), StepTally()
    plan = _plan(duration=1.2)
    ledger.plans[0] = plan
    reaction = _feed(ledger, _ev("kick", "blue", 0), 3.0, tally)
    assert reaction == Reaction(release=0)
    assert ledger.stats["passes_attempted"] == 1.0
    ongoing = ledger.ongoing
    assert ongoing is not None and ongoing.plan is plan and 0 not in ledger.plans
    assert (ongoing.kicker, ongoing.receiver, ongoing.kick_time) == (0, 1, 3.0)
    assert ongoing.eta == pytest.approx(4.2) and ongoing.deadline == pytest.approx(5.7)


def test_kick_of_a_shot_counts_a_shot_and_no_pass() -> None:
    ledger = _ledger()
    tasks = [Task(TaskKind.SHOOT), Task(TaskKind.POSITION)]
    _feed(ledger, _ev("kick", "blue", 0), 1.0, StepTally(), tasks)
    assert ledger.stats["shots"] == 1.0 and ledger.ongoing is None


def test_reception_by_the_intended_receiver_on_time_is_a_success() -> None:
    stats = PassStatistics()
    ledger, tally = _ledger(statistics=stats), StepTally()
    ledger.plans[0] = _plan(duration=1.0)
    _feed(ledger, _ev("kick", "blue", 0), 2.0, tally)
    reaction = _feed(ledger, _ev("pass_received", "blue", 1), 3.1, tally)
    assert reaction == Reaction(gained=True, free_receiver=1, hold=1)
    assert tally.pass_completed == 1 and ledger.stats["passes_completed"] == 1.0
    assert ledger.control == "blue" and ledger.ongoing is None
    (record,) = ledger.pass_events
    assert record["outcome"] == PassOutcome.SUCCESS.value
    assert (record["kick_time"], record["end_time"], record["end_robot"]) == (2.0, 3.1, ("ours", 1))
    assert stats.n_passes == 1 and stats.n_successful == 1


@pytest.mark.parametrize(
    ("now", "receiver_pos", "outcome"),
    [
        (3.5, (2.0, 1.0), PassOutcome.TOO_LATE),
        (2.5, (2.0, 1.0), PassOutcome.TOO_EARLY),
        (3.0, (3.0, 1.0), PassOutcome.MISSED_TARGET),
        (3.0, (2.1, 1.0), PassOutcome.SUCCESS),
    ],
)
def test_judge_reception_follows_the_spec_rule(
    now: float, receiver_pos: tuple[float, float], outcome: PassOutcome
) -> None:
    ongoing = OngoingPass.kicked(0, Task(TaskKind.PASS, receiver=1), _plan(duration=1.0), 2.0)
    assert judge_reception(ongoing, np.array(receiver_pos), now, TRACKING) is outcome


def test_reception_by_another_teammate_is_a_wrong_receiver() -> None:
    ledger, tally = _ledger(), StepTally()
    ledger.plans[0] = _plan()
    _feed(ledger, _ev("kick", "blue", 0), 2.0, _tasks())
    _feed(ledger, _ev("capture", "blue", 2), 3.0, tally)
    assert ledger.pass_events[0]["outcome"] == PassOutcome.WRONG_RECEIVER.value
    assert tally.pass_completed == 1  # a teammate has it: completed, but not as planned


def test_redirect_is_a_shot_and_no_decision_point() -> None:
    ledger, tally = _ledger(), StepTally()
    _feed(ledger, _ev("kick", "blue", 0), 2.0, tally)
    reaction = _feed(ledger, _ev("pass_received", "blue", 1, redirect=True), 3.0, tally)
    assert reaction == Reaction(free_receiver=1, release=1)
    assert ledger.stats["shots"] == 1.0 and ledger.stats["passes_completed"] == 1.0


def test_interception_ends_a_non_game_episode_and_the_pass() -> None:
    ledger, tally = _ledger(), StepTally()
    _feed(ledger, _ev("kick", "blue", 0), 2.0, tally)
    reaction = _feed(ledger, _ev("interception", "yellow", 1), 2.5, tally)
    assert reaction == Reaction(free_receiver=1)
    assert tally.possession_lost == 1 and ledger.stats["interceptions"] == 1.0
    assert ledger.terminal and ledger.end_reason == "possession_lost"
    assert ledger.pass_events[0]["outcome"] == PassOutcome.INTERCEPTED.value
    assert ledger.pass_events[0]["end_robot"] == ("theirs", 1)
    assert ledger.control == "yellow"
    # a second capture by them changes nothing
    assert _feed(ledger, _ev("capture", "yellow", 0), 2.6, tally) == Reaction()
    assert tally.possession_lost == 1


def test_loose_ball_taken_by_them_without_our_control_is_no_loss() -> None:
    ledger, tally = _ledger(), StepTally()
    _feed(ledger, _ev("capture", "yellow", 0), 1.0, tally)
    assert tally.possession_lost == 0 and not ledger.terminal and ledger.control == "yellow"


def test_goal_conceded_and_out_end_or_restart() -> None:
    tally = StepTally()
    ledger = _ledger()
    reaction = _feed(ledger, _ev("goal", "blue", None), 1.0, tally)
    assert reaction.restart == "goal" and reaction.kickoff_for == "blue"
    assert ledger.end_reason == "goal" and tally.goal == 1 and ledger.stats["goals"] == 1.0
    game = _ledger(game=True)
    reaction = _feed(game, _ev("goal", "yellow", None), 1.0, tally)
    assert reaction.restart == "conceded" and reaction.kickoff_for == "yellow"
    assert not game.terminal and tally.conceded == 1
    out = _ledger()
    _feed(out, _ev("out", None, None), 1.0, tally, blue_touched_last=False)
    assert out.end_reason == "ball_out" and tally.ball_out == 0  # their touch: no penalty
    _feed(_ledger(), _ev("out", None, None), 1.0, tally, blue_touched_last=True)
    assert tally.ball_out == 1


def test_restart_closes_the_ongoing_pass_as_out() -> None:
    ledger = _ledger(game=True)
    _feed(ledger, _ev("kick", "blue", 0), 1.0, StepTally())
    reaction = _feed(ledger, _ev("foul", "blue", 0), 1.5, StepTally())
    assert reaction == Reaction(free_receiver=1, restart="foul")
    assert ledger.pass_events[0]["outcome"] == PassOutcome.OUT.value and ledger.control is None


def test_end_frame_counts_time_and_the_region() -> None:
    ledger, tally = _ledger(), StepTally()
    ledger.control = "blue"
    ledger.end_frame(tally, True, False, True, ("blue", 0))
    ledger.end_frame(tally, True, False, True, ("yellow", 0))  # they hold it: not our time
    assert tally.time_elapsed == pytest.approx(2 * FRAME_DT)
    assert tally.time_held == pytest.approx(FRAME_DT)
    assert ledger.stats["possession_time"] == pytest.approx(FRAME_DT)
    ledger.end_frame(tally, True, True, True, None)
    assert ledger.end_reason == "left_region" and tally.ball_out == 1


def test_warm_up_frames_tally_but_do_not_count() -> None:
    ledger, tally = _ledger(), StepTally()
    ledger.on_event(_ev("kick", "blue", 0), tally, False, 1.0, _tasks(), True, lambda i: None)  # type: ignore[arg-type,return-value]
    assert ledger.stats == dict.fromkeys(STATS, 0.0) and ledger.events == []
    assert ledger.ongoing is not None  # the pass itself is real


def test_episode_end_and_reports() -> None:
    ledger = _ledger()
    assert ledger.episode_end(False, False) == (False, False)
    assert ledger.episode_end(True, False) == (False, True) and ledger.end_reason == "time_limit"
    ledger.end("goal")
    ledger.end("foul")  # the first reason stays
    assert ledger.episode_end(False, False) == (True, False) and ledger.end_reason == "goal"
    _feed(ledger, _ev("kick", "blue", 0), 1.0, StepTally())
    assert ledger.end_pass(2.0) == 1 and ledger.end_pass(2.0) is None
    events, passes = ledger.take_reports()
    assert events == ["kick"] and passes[0]["outcome"] == PassOutcome.TIMEOUT.value
    assert ledger.take_reports() == ([], [])


def test_ongoing_pass_is_over_after_its_deadline_or_when_stopped_late() -> None:
    ongoing = OngoingPass.kicked(0, Task(TaskKind.PASS, receiver=1), None, 0.0)
    assert ongoing.eta == 2.0 and ongoing.deadline == 3.5  # no plan: 2 s assumed
    assert not ongoing.is_over(1.0, 0.0)
    assert not ongoing.is_over(2.5, 1.0) and ongoing.is_over(2.5, 0.1)
    assert ongoing.is_over(3.6, 1.0)

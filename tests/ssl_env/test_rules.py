"""Referee: goals below the crossbar, ball out, restarts, double touch, ball speed, areas."""

from __future__ import annotations

import math

import numpy as np
import pytest

from heuristics.geometry import Field
from heuristics.passes import KickType
from heuristics.world import GameState
from ssl_env.physics import Event, KickCommand, PhysicsConfig, RobotCommand, Simulation
from ssl_env.rules import (
    Foul,
    Referee,
    RulesConfig,
    Stage,
    ball_out_line,
    free_spot,
    restart_position,
)

FIELD = Field.div_a()
NONE = np.zeros((0, 2))
FRONT_GAP = 0.0715 + 0.0215 + 0.001


def play(sim: Simulation, ref: Referee, frames: int) -> list[Event]:
    gen = np.random.default_rng(0)
    out: list[Event] = []
    for _ in range(frames):
        events = sim.step(gen)
        out += events + ref.update(sim, events)
    return out


def kinds(events: list[Event], kind: str) -> list[Event]:
    return [e for e in events if e.kind == kind]


def test_goal_counts_below_the_crossbar_and_restarts_with_a_kickoff() -> None:
    sim = Simulation(FIELD, 1, 0)
    sim.reset([4.0, 0.3], [[0.0, 3.0]], NONE, ball_vel=[5.0, 0.0])
    ref = Referee(FIELD)
    events = play(sim, ref, 120)
    goals = kinds(events, "goal")
    assert [g.team for g in goals] == ["blue"]
    assert not kinds(events, "out")
    assert ref.stage is Stage.KICKOFF and ref.team == "yellow"
    assert ref.game_state("yellow") is GameState.KICKOFF_US
    assert ref.game_state("blue") is GameState.KICKOFF_THEM
    np.testing.assert_allclose(sim.ball_pos, 0.0)


def test_chip_over_the_crossbar_is_out_not_a_goal() -> None:
    sim = Simulation(FIELD, 0, 0)
    # high above the goal line, the ball drops behind it
    sim.reset([5.6, 0.0], NONE, NONE, ball_vel=[2.0, 0.0], ball_z=0.3, ball_vel_z=1.0)
    ref = Referee(FIELD, RulesConfig(place_ball=False))
    events = play(sim, ref, 60)
    assert not kinds(events, "goal")
    outs = kinds(events, "out")
    assert len(outs) == 1 and outs[0].details["line"] == "goal_line_pos_x"
    # own goal: a yellow touch last still scores for the attacking side
    sim = Simulation(FIELD, 0, 1)
    sim.reset([-5.0, 0.0], NONE, [[-4.0, 0.0]], ball_vel=[4.0, 0.0])
    ref = Referee(FIELD)
    events = play(sim, ref, 200)
    goals = kinds(events, "goal")
    assert len(goals) == 1 and goals[0].team == "yellow" and goals[0].details["own_goal"] is False


def test_ball_out_gives_a_free_kick_to_the_other_team_inside_the_field() -> None:
    sim = Simulation(FIELD, 0, 1)
    sim.reset([1.0, 3.4 + FRONT_GAP], NONE, [[1.0, 3.4]], yellow_orientation=[math.pi / 2])
    kick = KickCommand(KickType.STRAIGHT, 2.0)
    sim.set_command("yellow", 0, RobotCommand((1.0, 3.45), math.pi / 2, kick=kick))
    ref = Referee(FIELD)
    events = play(sim, ref, 120)
    outs = kinds(events, "out")
    assert len(outs) == 1
    assert outs[0].team == "yellow" and outs[0].details["restart_team"] == "blue"
    assert outs[0].details["line"] == "touch_line_pos_y"
    assert ref.stage is Stage.FREE_KICK and ref.team == "blue"
    assert ref.game_state("blue") is GameState.FREE_KICK_US
    assert sim.ball_pos[1] == pytest.approx(FIELD.half_width - 0.2)


def free_kick_setup() -> tuple[Simulation, Referee]:
    sim = Simulation(FIELD, 2, 0)
    sim.reset([FRONT_GAP, 0.0], [[0.0, 0.0], [3.0, 0.5]], NONE)
    ref = Referee(FIELD)
    ref.start(Stage.FREE_KICK, "blue")
    kick = KickCommand(KickType.STRAIGHT, 1.5)
    sim.set_command("blue", 0, RobotCommand((0.05, 0.0), 0.0, kick=kick))
    return sim, ref


def test_double_touch_after_a_free_kick_is_a_foul() -> None:
    sim, ref = free_kick_setup()
    events = play(sim, ref, 20)
    assert kinds(events, "kick") and ref.stage is Stage.RUNNING
    # the kicker runs after its own ball and takes it again
    sim.set_command("blue", 0, RobotCommand((2.0, 0.0), 0.0, dribble=True))
    events = play(sim, ref, 50)
    fouls = kinds(events, "foul")
    assert len(fouls) == 1 and fouls[0].details["foul"] == Foul.DOUBLE_TOUCH.value
    assert fouls[0].team == "blue" and fouls[0].robot == 0
    assert ref.stage is Stage.FREE_KICK and ref.team == "yellow"


def test_no_double_touch_once_another_robot_touched() -> None:
    sim, ref = free_kick_setup()
    sim.set_command("blue", 1, RobotCommand((1.0, 0.0), math.pi, dribble=True))
    play(sim, ref, 20)
    sim.set_command("blue", 1, RobotCommand((1.0, 0.5), math.pi))  # received, now lets it go
    play(sim, ref, 90)
    sim.set_command("blue", 0, RobotCommand((1.0, 0.0), 0.0, dribble=True))
    events = play(sim, ref, 90)
    assert not kinds(events, "foul")
    no_rule = Referee(FIELD, RulesConfig(double_touch=False))
    assert no_rule.config.double_touch is False


def test_kick_faster_than_the_limit_is_a_foul() -> None:
    sim = Simulation(FIELD, 1, 0, PhysicsConfig(max_kick_speed=8.0))
    sim.reset([FRONT_GAP, 0.0], [[0.0, 0.0]], NONE)
    sim.set_command(
        "blue", 0, RobotCommand((0.05, 0.0), 0.0, kick=KickCommand(KickType.STRAIGHT, 7))
    )
    ref = Referee(FIELD)
    fouls = kinds(play(sim, ref, 10), "foul")
    assert len(fouls) == 1 and fouls[0].details["foul"] == Foul.BALL_SPEED.value
    assert ref.team == "yellow"


@pytest.mark.parametrize(
    ("robot", "target", "foul"),
    [
        (1, (-5.5, 0.0), Foul.DEFENDER_IN_DEFENSE_AREA),  # field player in its own area
        (0, (-5.5, 0.0), None),  # the keeper may
        (0, (5.5, 0.0), Foul.ATTACKER_IN_DEFENSE_AREA),  # nobody in the opponents' area
    ],
)
def test_penalty_area_rules(robot: int, target: tuple[float, float], foul: Foul | None) -> None:
    sim = Simulation(FIELD, 2, 0)
    start = np.array([[target[0] * 0.55, 1.0], [target[0] * 0.55, -1.0]])
    sim.reset([0.0, 4.0], start, NONE)
    sim.set_command("blue", robot, RobotCommand(target))
    ref = Referee(FIELD, blue_keeper=0)
    fouls = kinds(play(sim, ref, 150), "foul")
    if foul is None:
        assert not fouls
    else:
        assert [(f.robot, f.details["foul"]) for f in fouls] == [(robot, foul.value)]


def test_the_other_team_touching_a_restart_ball_repeats_the_restart() -> None:
    sim = Simulation(FIELD, 0, 1)
    sim.reset([1.0, 0.0], NONE, [[2.0, 0.0]])
    ref = Referee(FIELD)
    ref.start(Stage.KICKOFF, "blue")
    sim.set_command("yellow", 0, RobotCommand((0.5, 0.0), math.pi, dribble=True))
    fouls = kinds(play(sim, ref, 90), "foul")
    assert fouls and fouls[0].details["foul"] == Foul.KEEP_DISTANCE.value
    assert fouls[0].team == "yellow"
    assert ref.stage is Stage.FREE_KICK and ref.team == "blue"


def test_helpers_and_bad_input() -> None:
    assert ball_out_line(FIELD, [0.0, 4.6]) == "touch_line_pos_y"
    assert ball_out_line(FIELD, [-6.1, 0.0]) == "goal_line_neg_x"
    assert ball_out_line(FIELD, [6.0, 4.5]) is None  # on the lines: still in
    p = restart_position(FIELD, [5.9, 0.3])
    assert not FIELD.in_any_penalty_area(p, margin=0.19)
    assert FIELD.is_inside(p, margin=-0.19)
    with pytest.raises(ValueError, match="team"):
        Referee(FIELD).start(Stage.FREE_KICK)
    with pytest.raises(ValueError, match="team"):
        Referee(FIELD).game_state("red")
    with pytest.raises(ValueError, match="max_ball_speed"):
        RulesConfig(max_ball_speed=0.0)


def test_restart_ball_is_placed_clear_of_robots() -> None:
    robots = np.array([[1.0, 4.3], [1.2, 4.3]])
    spot = free_spot(FIELD, [1.0, 4.3], robots, 0.13)
    assert np.min(np.linalg.norm(robots - spot, axis=1)) >= 0.13
    assert FIELD.is_inside(spot, margin=-0.19)
    np.testing.assert_allclose(free_spot(FIELD, [0.0, 0.0], robots, 0.13), [0.0, 0.0])
    # through the referee: the ball goes out where a robot stands at the restart spot
    sim = Simulation(FIELD, 1, 0)
    sim.reset([1.0, 4.45], [[1.0, 4.3]], NONE, ball_vel=[0.0, 1.0])
    ref = Referee(FIELD)
    play(sim, ref, 30)
    assert ref.stage is Stage.FREE_KICK
    assert np.linalg.norm(sim.ball_pos - sim.robot_pos("blue")[0]) >= 0.13 - 1e-6
    assert sim.max_penetration() < 0.01


def test_a_restart_not_taken_is_released_after_the_timeout() -> None:
    """No progress: a free kick nobody takes is released after ``restart_timeout`` (SSL force
    start), not held for the rest of the game."""
    sim = Simulation(FIELD, 1, 1)
    sim.reset([1.0, 0.0], [[-3.0, 2.0]], [[3.0, -2.0]])
    ref = Referee(FIELD, RulesConfig(restart_timeout=2.0))
    ref.start(Stage.FREE_KICK, "blue")
    play(sim, ref, 110)  # 1.83 s
    assert ref.stage is Stage.FREE_KICK
    events = play(sim, ref, 20)
    assert ref.stage is Stage.RUNNING
    assert [e.details.get("stage") for e in kinds(events, "game_state")] == ["running"]
    with pytest.raises(ValueError, match="restart_timeout must be positive"):
        RulesConfig(restart_timeout=0.0)

"""Each scripted opponent profile does its thing in a crafted situation (field frame: blue
attacks +x, the scripted yellow team defends the +x goal)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from heuristics.geometry import ROBOT_RADIUS, Field
from heuristics.passes import KickType
from heuristics.world import GameState
from ssl_env import skills
from ssl_env.opponents import OpponentConfig, OpponentTeam, other_carrier
from ssl_env.physics import Event, KickCommand, RobotCommand, Simulation
from ssl_env.rules import Referee, Stage

FIELD = Field.div_a()
FRONT_GAP = 0.0715 + 0.0215 + 0.001


def play(
    sim: Simulation,
    team: OpponentTeam,
    frames: int,
    blue_receiver: int | None = None,
    receive_at: tuple[float, float] | None = None,
    referee: Referee | None = None,
) -> list[Event]:
    gen = np.random.default_rng(0)
    events: list[Event] = []
    for _ in range(frames):
        yellow = sim.world_state("yellow", our_keeper=team.keeper, their_keeper=None)
        sim.set_commands("yellow", team.commands(yellow, gen), team_frame=True)
        if blue_receiver is not None and receive_at is not None:
            blue = sim.world_state("blue", our_keeper=None)
            sim.set_command(
                "blue", blue_receiver, skills.receive_at(blue, blue_receiver, receive_at)
            )
        new = sim.step(gen)
        events += new
        if referee is not None:
            events += referee.update(sim, new)
    return events


def pass_past(yellow_pos: tuple[float, float], role: str) -> list[Event]:
    """Blue 0 passes from (-3, 0) to blue 1 at (3, 0); one yellow robot near the lane."""
    sim = Simulation(FIELD, 2, 1)
    sim.reset([-3.0 + FRONT_GAP, 0.0], [[-3.0, 0.0], [3.0, 0.0]], [yellow_pos])
    kick = KickCommand(KickType.STRAIGHT, 4.0)
    sim.set_command("blue", 0, RobotCommand((-2.95, 0.0), 0.0, kick=kick))
    return play(sim, OpponentTeam([role], keeper=None), 180, 1, (3.0, 0.0))


def test_interceptor_goes_for_a_rolling_ball_passive_does_not() -> None:
    intercepted = pass_past((0.0, 1.2), "interceptor")
    first = next(e for e in intercepted if e.kind == "interception")
    assert first.team == "yellow"
    assert not [e for e in intercepted if e.kind == "pass_received" and e.time < first.time]
    ignored = pass_past((0.0, 1.2), "passive")
    assert not [e for e in ignored if e.kind == "interception"]
    assert [e.robot for e in ignored if e.kind == "pass_received"] == [1]


def test_interceptor_presses_a_ball_carrier_from_the_goal_side() -> None:
    sim = Simulation(FIELD, 1, 1)
    sim.reset([FRONT_GAP, 0.0], [[0.0, 0.0]], [[3.0, 2.0]])
    sim.set_command("blue", 0, RobotCommand((0.0, 0.0), 0.0, dribble=True))
    play(sim, OpponentTeam(["interceptor"], keeper=None), 180)
    assert sim.possession == ("blue", 0)
    pos = sim.robot_pos("yellow")[0]
    assert pos[0] > sim.ball_pos[0]  # between the ball and the +x goal it defends
    assert np.hypot(*(pos - sim.ball_pos)) < 0.6


def test_marker_stands_in_the_passing_lane_of_its_man() -> None:
    sim = Simulation(FIELD, 2, 1)
    sim.reset([-2.0 + FRONT_GAP, 0.0], [[-2.0, 0.0], [2.0, 2.0]], [[3.0, -2.0]])
    sim.set_command("blue", 0, RobotCommand((-2.0, 0.0), 0.0, dribble=True))
    sim.set_command("blue", 1, RobotCommand((2.0, 2.0), math.pi))
    team = OpponentTeam(["marker"], keeper=None)
    play(sim, team, 240)
    man = np.array([2.0, 2.0])
    expected = man + (sim.ball_pos - man) / np.hypot(*(sim.ball_pos - man)) * 0.4
    np.testing.assert_allclose(sim.robot_pos("yellow")[0], expected, atol=0.05)


def test_zone_defender_stands_between_ball_and_goal() -> None:
    sim = Simulation(FIELD, 1, 2)
    sim.reset([-1.0, 2.0], [[-3.0, -3.0]], [[0.0, -3.0], [1.0, -3.5]])
    team = OpponentTeam(
        ["zone", "zone"], keeper=None, config=OpponentConfig(zone_distances=(2.5, 4.0))
    )
    play(sim, team, 300)
    goal = FIELD.their_goal_center  # the goal yellow defends
    line = (sim.ball_pos - goal) / np.hypot(*(sim.ball_pos - goal))
    for k, dist in enumerate((2.5, 4.0)):
        np.testing.assert_allclose(sim.robot_pos("yellow")[k], goal + line * dist, atol=0.05)


def test_keeper_guards_the_goal_and_stops_a_shot() -> None:
    sim = Simulation(FIELD, 1, 1)
    sim.reset([2.0, 0.6], [[-3.0, 0.0]], [[5.5, 0.0]], yellow_orientation=[math.pi])
    team = OpponentTeam(["keeper"], keeper=0)
    play(sim, team, 120)
    pos = sim.robot_pos("yellow")[0]
    goal = FIELD.their_goal_center
    assert np.hypot(*(pos - goal)) == pytest.approx(0.5, abs=0.05)
    assert FIELD.in_their_penalty_area(pos).item()
    sim.place_ball([2.0, 0.6], [5.0, -0.3])  # a shot at the goal
    events = play(sim, team, 120, referee=Referee(FIELD, yellow_keeper=0))
    assert not [e for e in events if e.kind == "goal"]
    assert [e for e in events if e.kind == "touch" and e.team == "yellow"]


def test_robots_keep_away_from_the_other_teams_restart() -> None:
    sim = Simulation(FIELD, 1, 3)
    sim.reset([0.5, 0.0], [[-1.0, 0.0]], [[0.8, 0.2], [0.6, -0.3], [4.0, 0.0]])
    team = OpponentTeam(["interceptor", "interceptor", "zone"], keeper=None)
    world = sim.world_state("yellow", GameState.FREE_KICK_THEM, our_keeper=None)
    commands = team.commands(world, np.random.default_rng(0))
    for cmd in commands:
        gap = np.hypot(*(np.array(cmd.target_pos) - world.ball_pos))
        assert gap >= 0.6 + ROBOT_RADIUS - 1e-9
        assert not cmd.dribble and cmd.kick is None


def test_ball_carrier_shoots_and_restart_kicker_takes_the_free_kick() -> None:
    sim = Simulation(FIELD, 0, 2)
    # yellow attacks -x: a yellow robot at x = -3 facing -x holds the ball
    sim.reset([-3.0 - FRONT_GAP, 0.0], np.zeros((0, 2)), [[-3.0, 0.0], [2.0, 0.0]])
    team = OpponentTeam(["interceptor", "zone"], keeper=None)
    sim.set_command("yellow", 0, RobotCommand((-3.0, 0.0), math.pi, dribble=True))
    gen = np.random.default_rng(0)
    sim.step(gen)
    assert sim.possession == ("yellow", 0)
    kicks: list[Event] = []
    for _ in range(120):
        world = sim.world_state("yellow", GameState.FREE_KICK_US, our_keeper=None)
        sim.set_commands("yellow", team.commands(world, gen), team_frame=True)
        kicks += [e for e in sim.step(gen) if e.kind == "kick"]
    assert kicks and kicks[0].team == "yellow"
    assert abs(kicks[0].details["direction"]) == pytest.approx(math.pi, abs=0.05)  # at -x goal
    # a free kick with the ball lying free: the nearest field player goes and takes it
    sim.reset([1.0, 1.0], np.zeros((0, 2)), [[-3.0, 0.0], [2.0, 0.0]])
    team = OpponentTeam(["zone", "zone"], keeper=None)
    kicks = []
    for _ in range(300):
        world = sim.world_state("yellow", GameState.FREE_KICK_US, our_keeper=None)
        sim.set_commands("yellow", team.commands(world, gen), team_frame=True)
        kicks += [e for e in sim.step(gen) if e.kind == "kick"]
    assert kicks and kicks[0].robot == 1


def test_roles_override_and_bad_input() -> None:
    team = OpponentTeam(["keeper", "zone", "marker"], profile_override="interceptor", keeper=0)
    assert team.roles == ("keeper", "interceptor", "interceptor")
    assert OpponentTeam(["zone", "zone"], keeper=1).roles == ("zone", "keeper")
    with pytest.raises(ValueError, match="unknown profile"):
        OpponentTeam(["goalie"])
    with pytest.raises(ValueError, match="profile_override"):
        OpponentTeam(["zone"], profile_override="wall")
    with pytest.raises(ValueError, match="keeper"):
        OpponentTeam(["zone"], keeper=2)
    sim = Simulation(FIELD, 1, 2)
    with pytest.raises(ValueError, match="roles"):
        OpponentTeam(["zone"], keeper=None).commands(
            sim.world_state("yellow"), np.random.default_rng(0)
        )
    assert other_carrier(sim.world_state("yellow")) is None


def test_free_kick_taker_does_not_run_after_its_own_kick() -> None:
    sim = Simulation(FIELD, 1, 2)
    sim.reset([-1.0, 1.0], [[-3.0, -3.0]], [[1.0, 1.5], [3.0, -2.0]])
    team = OpponentTeam(["interceptor", "interceptor"], keeper=None)
    referee = Referee(FIELD, blue_keeper=None, yellow_keeper=None)
    referee.start(Stage.FREE_KICK, "yellow")
    gen = np.random.default_rng(0)
    events: list[Event] = []
    for _ in range(300):
        world = sim.world_state("yellow", referee.game_state("yellow"), our_keeper=None)
        sim.set_commands("yellow", team.commands(world, gen), team_frame=True)
        new = sim.step(gen)
        events += new + referee.update(sim, new)
    kicks = [e for e in events if e.kind == "kick"]
    assert kicks and kicks[0].team == "yellow"
    assert not [e for e in events if e.kind == "foul"]


def scripted_game(field: Field, n: int, frames: int, seed: int) -> dict[str, int]:
    """Two scripted teams play with the referee; returns event counts."""
    hl = field.half_length
    lanes = np.linspace(-field.half_width + 0.5, field.half_width - 0.5, n - 1)
    blue_pos = [[-hl + 0.3, 0.0]] + [[-1.0 - 0.3 * (i % 3), y] for i, y in enumerate(lanes)]
    yellow_pos = [[hl - 0.3, 0.0]] + [[1.0 + 0.3 * (i % 3), y] for i, y in enumerate(lanes)]
    sim = Simulation(field, n, n)
    sim.reset([0.0, 0.0], blue_pos, yellow_pos)
    mix = ["interceptor", "marker", "zone", "passive", "zone"]
    blue = OpponentTeam(["keeper"] + [mix[i % 5] for i in range(n - 1)], keeper=0)
    yellow = OpponentTeam(["keeper"] + [mix[(i + 2) % 5] for i in range(n - 1)], keeper=0)
    referee = Referee(field)
    referee.start(Stage.KICKOFF, "blue")
    gen = np.random.default_rng(seed)
    inside = field.rect_with_boundary.with_margin(-0.0215 + 1e-6)
    counts: dict[str, int] = {}
    for _ in range(frames):
        for name, team in (("blue", blue), ("yellow", yellow)):
            world = sim.world_state(name, referee.game_state(name))
            sim.set_commands(name, team.commands(world, gen), team_frame=True)
        events = sim.step(gen)
        for e in events + referee.update(sim, events):
            counts[e.kind] = counts.get(e.kind, 0) + 1
        assert sim.max_penetration() < 0.01
        assert bool(inside.contains(sim.ball_pos))
    return counts


def test_scripted_teams_play_a_short_game() -> None:
    counts = scripted_game(Field.div_b(), 6, 900, 0)
    assert counts.get("kick", 0) > 0 and counts.get("touch", 0) > 0


@pytest.mark.slow
@pytest.mark.parametrize(("division", "n"), [("div_a", 11), ("div_b", 6)])
def test_scripted_teams_play_a_long_game(division: str, n: int) -> None:
    counts = scripted_game(Field.from_name(division), n, 7200, 1)
    assert counts.get("kick", 0) > 10


def test_other_carrier_equals_the_array_rule_on_random_worlds() -> None:
    from heuristics.geometry import BALL_RADIUS
    from heuristics.world import WorldState

    def reference(world: WorldState, tolerance: float = 0.05) -> int | None:
        if world.n_theirs == 0 or world.ball_z > 0.05:
            return None
        touching = world.kicker_pos(False, BALL_RADIUS)
        d = np.hypot(*(touching - world.ball_pos).T)
        i = int(np.argmin(d))
        return i if d[i] < tolerance else None

    gen = np.random.default_rng(5)
    field = Field.div_b()
    hits = 0
    for trial in range(400):
        m = int(gen.integers(1, 7))
        their = gen.uniform(-2.0, 2.0, (m, 2))
        ori = gen.uniform(-np.pi, np.pi, m)
        ball = gen.uniform(-2.0, 2.0, 2)
        if trial % 2:  # put the ball at (or near) one or two dribblers
            for j in gen.choice(m, size=min(m, 1 + trial % 3 // 2), replace=False):
                front = 0.0715 + BALL_RADIUS + gen.normal(0.0, 0.03)
                ball = their[j] + front * np.array([np.cos(ori[j]), np.sin(ori[j])])
        world = WorldState(
            field=field,
            ball_pos=ball,
            ball_vel=np.zeros(2),
            our_pos=np.zeros((1, 2)),
            our_vel=np.zeros((1, 2)),
            their_pos=their,
            their_vel=np.zeros((m, 2)),
            their_orientation=ori,
        )
        expected = reference(world)
        assert other_carrier(world) == expected, trial
        hits += expected is not None
    assert hits > 50

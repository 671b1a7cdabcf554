"""Skills driven through the simulation: kick, receive, redirect, intercept, penalty areas."""

from __future__ import annotations

import math

import numpy as np
import pytest

from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.bang_bang import BangBang2D
from heuristics.geometry import ROBOT_RADIUS, Field
from heuristics.passes import KickType
from ssl_env import skills
from ssl_env.physics import Event, KickCommand, RobotCommand, Simulation
from ssl_env.rules import Referee

FIELD = Field.div_a()
NONE = np.zeros((0, 2))
FRONT_GAP = 0.0715 + 0.0215 + 0.001


def step(sim: Simulation, gen: np.random.Generator) -> list[Event]:
    return sim.step(gen)


def test_keep_out_of_penalty_areas() -> None:
    pts = np.array([[5.5, 0.3], [-5.5, 0.3], [-5.5, 0.3], [0.0, 0.0], [5.9, 1.7]])
    keeper = np.array([False, False, True, False, False])
    out = skills.keep_out_of_penalty_areas(FIELD, pts, keeper, 0.05)
    assert not FIELD.in_their_penalty_area(out, margin=ROBOT_RADIUS + 0.049).any()
    assert not FIELD.in_our_penalty_area(out[:2], margin=ROBOT_RADIUS + 0.049).any()
    np.testing.assert_allclose(out[2], pts[2])  # the keeper may stay in its own area
    np.testing.assert_allclose(out[3], pts[3])
    # pushed to the nearest edge: the point near the side leaves sideways
    assert out[4, 0] == pytest.approx(5.9) and out[4, 1] > FIELD.penalty_area_width / 2
    inside = skills.keep_out_of_penalty_areas(FIELD, [[20.0, -20.0]], [False], 0.0)
    assert FIELD.is_inside_walls(inside, margin=-ROBOT_RADIUS + 1e-9).all()


def test_move_to_faces_the_ball_and_respects_the_areas() -> None:
    sim = Simulation(FIELD, 2, 0)
    sim.reset([1.0, 1.0], [[0.0, 0.0], [-3.0, 0.0]], NONE)
    world = sim.world_state("blue", our_keeper=0)
    cmd = skills.move_to(world, 1, (-5.8, 0.0))
    assert cmd.target_orientation == pytest.approx(math.atan2(1.0, 4.0))
    assert not FIELD.in_our_penalty_area(np.array(cmd.target_pos), margin=ROBOT_RADIUS).any()
    keeper_cmd = skills.move_to(world, 0, (-5.8, 0.0), 0.0)
    assert keeper_cmd.target_pos == (-5.8, 0.0)


@pytest.mark.parametrize(
    ("start", "orientation"),
    [((-1.5, 0.5), 0.0), ((1.0, 0.0), math.pi), ((0.3, 0.05), 3.0)],
)
def test_kick_to_then_receive_at(start: tuple[float, float], orientation: float) -> None:
    """From behind, in front of and next to the ball: the pass is kicked at the target."""
    target = np.array([3.0, 2.0])
    sim = Simulation(FIELD, 2, 0)
    sim.reset([0.0, 0.0], [start, tuple(target)], NONE, blue_orientation=[orientation, math.pi])
    gen = np.random.default_rng(0)
    kicks: list[Event] = []
    received: list[Event] = []
    for _ in range(600):
        world = sim.world_state("blue")
        passer = (
            skills.kick_to(world, 0, target, KickType.STRAIGHT, 3.5)
            if not kicks
            else skills.move_to(world, 0, start)
        )
        sim.set_commands("blue", [passer, skills.receive_at(world, 1, target)], team_frame=True)
        events = step(sim, gen)
        kicks += [e for e in events if e.kind == "kick"]
        received += [e for e in events if e.kind == "pass_received"]
        if received:
            break
    assert len(kicks) == 1
    assert kicks[0].details["direction"] == pytest.approx(math.atan2(2.0, 3.0), abs=0.03)
    assert received and received[0].robot == 1
    assert sim.possession == ("blue", 1)


def test_kick_to_in_the_yellow_frame() -> None:
    sim = Simulation(FIELD, 0, 1)
    sim.reset([1.0, 0.0], NONE, [[2.0, 0.0]])
    gen = np.random.default_rng(0)
    kicks: list[Event] = []
    for _ in range(300):
        world = sim.world_state("yellow")  # yellow attacks +x in its own frame
        cmd = skills.kick_to(world, 0, (-3.0, 0.0), KickType.CHIP, 3.0)  # = (3, 0) on the field
        sim.set_commands("yellow", [cmd], team_frame=True)
        kicks += [e for e in step(sim, gen) if e.kind == "kick"]
        if kicks:
            break
    assert kicks and kicks[0].details["kick"] is KickType.CHIP
    assert abs(kicks[0].details["direction"]) < 0.03  # towards +x on the field
    assert sim.ball_vel[0] > 0


def test_redirect_at_kicks_on_contact() -> None:
    sim = Simulation(FIELD, 2, 0)
    sim.reset([-2.0 + FRONT_GAP, 0.0], [[-2.0, 0.0], [1.5, -1.0]], NONE)
    sim.set_command(
        "blue", 0, RobotCommand((-1.95, 0.0), 0.0, kick=KickCommand(KickType.STRAIGHT, 3.5))
    )
    gen = np.random.default_rng(0)
    kicks: list[Event] = []
    for _ in range(300):
        world = sim.world_state("blue")
        sim.set_command("blue", 1, skills.redirect_at(world, 1, (1.0, 0.0), (-1.0, 3.0), 4.0))
        kicks += [e for e in step(sim, gen) if e.kind == "kick"]
    assert [k.robot for k in kicks] == [0, 1]
    assert kicks[1].details["redirect"]
    assert kicks[1].details["direction"] == pytest.approx(math.atan2(3.0, -2.0), abs=0.03)


def test_intercept_points_earliest_reachable() -> None:
    ball, vel = np.array([-3.0, 0.0]), np.array([3.0, 0.0])
    robots = np.array([[0.0, 0.5], [0.0, 3.0], [5.0, 4.0]])
    params = BallParams()
    points, times = skills.intercept_points(
        ball, vel, robots, np.zeros((3, 2)), 3.0, 3.0, params, horizon=6.0, dt=0.02
    )
    traj = FlatBallTrajectory.from_rolling(ball, vel, params)
    np.testing.assert_allclose(points, traj.pos_at(times), atol=1e-9)  # on the path
    assert times[0] < times[1]  # the closer robot gets there first
    reach = skills.reach_times(robots, np.zeros((3, 2)), points[:, None], 3.0, 3.0)[:, 0]
    assert np.all(reach <= times + 1e-9)
    # reach times are optimistic compared with a trajectory that stops on the point
    bb = BangBang2D(robots[0], points[0], np.zeros(2), 3.0, 3.0).total_time
    assert reach[0] <= bb + 1e-9
    # a ball too fast to catch: the robot aims at its end (rest point within the horizon)
    far, t_far = skills.intercept_points(
        ball, vel, [[-5.0, 4.0]], [[0.0, 0.0]], 0.5, 0.5, params, horizon=20.0
    )
    np.testing.assert_allclose(far[0], traj.final_pos, atol=1e-6)
    assert t_far[0] == pytest.approx(float(traj.time_at_rest))


def test_intercept_ball_gets_a_rolling_and_a_resting_ball() -> None:
    gen = np.random.default_rng(0)
    sim = Simulation(FIELD, 0, 1)
    sim.reset([-3.0, -2.0], NONE, [[0.0, 1.5]], ball_vel=[2.5, 1.0])
    for _ in range(300):
        sim.set_commands("yellow", [skills.intercept_ball(sim.world_state("yellow"), 0)], True)
        step(sim, gen)
    assert sim.possession == ("yellow", 0)
    sim.reset([2.0, 2.0], NONE, [[-1.0, -1.0]], yellow_orientation=[2.0])
    for _ in range(300):
        sim.set_commands("yellow", [skills.intercept_ball(sim.world_state("yellow"), 0)], True)
        step(sim, gen)
    assert sim.possession == ("yellow", 0)


def test_bad_input() -> None:
    sim = Simulation(FIELD, 1, 0)
    world = sim.world_state("blue")
    with pytest.raises(ValueError, match="robot"):
        skills.move_to(world, 3, (0.0, 0.0))
    with pytest.raises(ValueError, match="target"):
        skills.move_to(world, 0, (math.nan, 0.0))
    with pytest.raises(ValueError, match="kick"):
        skills.kick_to(world, 0, (1.0, 0.0), "chip", 2.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="SkillConfig"):
        skills.SkillConfig(approach_distance=-1.0)


def test_intercept_points_of_a_chip_skip_the_high_part_of_the_flight() -> None:
    params = BallParams()
    pos3, vel3 = np.array([-3.0, 0.0, 0.0]), np.array([3.0, 0.0, 3.0])
    robot = np.array([[-2.0, 0.2]])  # right under the first hop
    points, times = skills.intercept_points(
        pos3[:2], vel3[:2], robot, np.zeros((1, 2)), 3.0, 3.0, params, ball_vel_z=vel3[2]
    )
    traj = ChipBallTrajectory.from_kick(pos3[:2], vel3, params)
    assert traj.pos_at(times[0])[2] < params.max_interceptable_height
    assert times[0] > 0.3  # not while the ball flies over its head
    np.testing.assert_allclose(points[0], traj.pos_at(times[0])[:2], atol=1e-9)


def test_scalar_legal_target_matches_the_vectorised_clamp() -> None:
    gen = np.random.default_rng(3)
    for field in (Field.div_a(), Field.div_b()):
        walls = field.rect_with_boundary
        pts = gen.uniform(-1.1, 1.1, (400, 2)) * (walls.x_max, walls.y_max)
        keeper = gen.random(400) < 0.5
        batch = skills.keep_out_of_penalty_areas(field, pts, keeper, 0.05)
        single = [
            skills.legal_target(field, x, y, bool(k), 0.05)
            for (x, y), k in zip(pts, keeper, strict=True)
        ]
        np.testing.assert_allclose(np.array(single), batch, atol=1e-12)


def test_intercept_points_follow_a_sliding_ball_like_the_flat_model() -> None:
    params = BallParams()
    ball, vel = np.array([-4.0, -1.0]), np.array([4.0, 1.0])
    points, times = skills.intercept_points(
        ball, vel, [[2.0, 3.0]], [[0.0, 0.0]], 3.0, 3.0, params, ball_spin=(0.0, 0.0)
    )
    kicked = FlatBallTrajectory.from_kick(ball, vel, params)
    np.testing.assert_allclose(points[0], kicked.pos_at(times[0]), atol=1e-9)


def test_robots_drive_around_a_forbidden_penalty_area() -> None:
    sim = Simulation(FIELD, 1, 0)
    sim.reset([0.0, 4.0], [[5.5, 2.6]], NONE)
    referee = Referee(FIELD, blue_keeper=None)
    gen = np.random.default_rng(0)
    fouls: list[Event] = []
    for _ in range(400):
        sim.set_command("blue", 0, skills.move_to(sim.world_state("blue"), 0, (5.5, -2.6)))
        events = sim.step(gen)
        fouls += [e for e in referee.update(sim, events) if e.kind == "foul"]
    assert not fouls
    np.testing.assert_allclose(sim.robot_pos("blue")[0], [5.5, -2.6], atol=0.02)
    # straight towards the area's front edge: no detour
    direct = skills.route_around_penalty_areas(FIELD, (3.0, 0.0), (4.06, 0.0), False, 0.05)
    assert direct == (4.06, 0.0)


def test_speed_is_capped_towards_a_forbidden_area_only() -> None:
    sim = Simulation(FIELD, 1, 0)
    sim.reset([0.0, 4.0], [[3.6, 0.0]], NONE)  # 0.42 m before the +x area (with robot radius)
    world = sim.world_state("blue", our_keeper=None)
    towards = skills.move_to(world, 0, (5.0, 0.0))
    assert towards.max_speed is not None and towards.max_speed < 3.0
    away = skills.move_to(world, 0, (0.0, 0.0))
    assert away.max_speed is None


@pytest.mark.parametrize(
    ("ball", "start", "target"),
    [((4.75, 3.25), (4.0, 2.5), (0.0, 0.0)), ((0.0, 3.27), (0.5, 2.5), (0.0, -2.0))],
)
def test_kick_to_a_ball_against_the_wall(
    ball: tuple[float, float], start: tuple[float, float], target: tuple[float, float]
) -> None:
    """No room behind the ball: it is taken front first, turned with and kicked."""
    sim = Simulation(Field.div_b(), 1, 0)
    sim.reset(ball, [start], NONE)
    gen = np.random.default_rng(0)
    kicks: list[Event] = []
    for _ in range(300):
        world = sim.world_state("blue", our_keeper=None)
        sim.set_command("blue", 0, skills.kick_to(world, 0, target, KickType.STRAIGHT, 3.0))
        kicks += [e for e in sim.step(gen) if e.kind == "kick"]
        if kicks:
            break
    assert kicks
    want = math.atan2(target[1] - ball[1], target[0] - ball[0])
    assert abs(math.remainder(kicks[0].details["direction"] - want, 2 * math.pi)) < 0.05


@pytest.mark.parametrize(("margin", "captured"), [(0.0, True), (0.1, False)])
def test_receive_at_a_target_next_to_their_penalty_area(margin: float, captured: bool) -> None:
    """A pass the pipeline may plan (the body behind the target a robot radius off their area)
    arriving diagonally: with the default ``receive_area_margin`` (0) the receiver stands on the
    ball's line and captures it, without a penalty-area foul; held back by the general 0.1 m
    ``area_margin`` (the old behaviour) it stands off the line and the ball hits its side."""
    field = Field.div_b()
    front = field.half_length - field.penalty_area_depth
    u = np.array([math.sqrt(0.5), math.sqrt(0.5)])
    reach = 0.073 + 0.0215
    target = np.array([front - ROBOT_RADIUS - reach * u[0] - 0.005, 0.4])
    body = target + u * ROBOT_RADIUS  # CanBeReceivedOutsidePenArea's test point (0.09 m on)
    assert not field.in_their_penalty_area(body[None], margin=ROBOT_RADIUS)[0]
    sim = Simulation(field, 1, 0)
    sim.reset(target - 1.5 * u, [target - 0.05 * u], NONE, blue_orientation=[-3 * math.pi / 4])
    sim.place_ball(target - 1.5 * u, 2.0 * u)
    referee = Referee(field, blue_keeper=None)
    config = skills.SkillConfig(receive_area_margin=margin)
    gen = np.random.default_rng(0)
    fouls: list[Event] = []
    for _ in range(90):
        world = sim.world_state("blue", our_keeper=None)
        sim.set_command("blue", 0, skills.receive_at(world, 0, target, config))
        events = sim.step(gen)
        fouls += [e for e in referee.update(sim, events) if e.kind == "foul"]
        if sim.possession is not None:
            break
    assert (sim.possession == ("blue", 0)) is captured
    assert not fouls


@pytest.mark.parametrize("team", ["blue", "yellow"])
@pytest.mark.parametrize("state", ["kickoff", "free_kick"])
def test_restart_kick_facing_away_is_no_double_touch(team: str, state: str) -> None:
    """At our kick-off / free kick with the ball at the dribbler and the target behind the
    robot, the kicker goes round the ball instead of turning with it (which swung the ball
    5 cm, put it in play, and made the kick a double touch: bench/game_diag.py, game_6v6)."""
    from ssl_env.rules import Stage

    sim = Simulation(FIELD, 2, 2)
    front = FRONT_GAP - 0.001
    sign = 1.0 if team == "blue" else -1.0  # field frame: yellow attacks -x
    blue = [[-2.0, 3.0], [-3.0, -3.0]]
    yellow = [[2.0, 3.0], [3.0, -3.0]]
    ours = blue if team == "blue" else yellow
    ours[0] = [sign * -front, 0.0]  # at the ball, facing the attacking direction
    receiver_team = np.array([-1.5, 1.0])  # in our frame: backwards to the left
    ours[1] = [sign * receiver_team[0], sign * receiver_team[1]]
    sim.reset(
        [0.0, 0.0],
        blue,
        yellow,
        blue_orientation=[0.0, 0.0],
        yellow_orientation=[math.pi, math.pi],
    )
    referee = Referee(FIELD, blue_keeper=None, yellow_keeper=None)
    referee.start(Stage.KICKOFF if state == "kickoff" else Stage.FREE_KICK, team)
    gen = np.random.default_rng(0)
    fouls: list[Event] = []
    received: list[Event] = []
    for _ in range(600):
        world = sim.world_state(team, referee.game_state(team), our_keeper=None)
        kicked = referee.game_state(team).name == "RUNNING"
        passer = (
            skills.move_to(world, 0, (-0.5, -0.5))
            if kicked
            else skills.kick_to(world, 0, receiver_team, KickType.STRAIGHT, 3.0)
        )
        sim.set_commands(
            team, [passer, skills.receive_at(world, 1, receiver_team)], team_frame=True
        )
        events = step(sim, gen)
        rule_events = referee.update(sim, events)
        fouls += [e for e in rule_events if e.kind == "foul"]
        received += [e for e in events if e.kind == "pass_received"]
        if received or fouls:
            break
    assert not fouls, fouls
    assert received and received[0].robot == 1 and received[0].team == team

"""Simulation physics: ball models, robot motion under limits, contacts, kicks, receiving."""

from __future__ import annotations

import itertools
import math
import pickle

import numpy as np
import pytest

from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.bang_bang import BangBang2D
from heuristics.geometry import Field
from heuristics.passes import KickType
from heuristics.world import GameState
from ssl_env.physics import (
    TEAMS,
    KickCommand,
    PhysicsConfig,
    RobotCommand,
    Simulation,
    ball_ground_motion,
)

FIELD = Field.div_a()
NONE = np.zeros((0, 2))
FRONT = 0.0715
BALL_R = 0.0215


def rng() -> np.random.Generator:
    return np.random.default_rng(0)


def ball_only(**kwargs: object) -> Simulation:
    sim = Simulation(FIELD, 0, 0, PhysicsConfig(**kwargs))  # type: ignore[arg-type]
    return sim


def run(sim: Simulation, frames: int, gen: np.random.Generator | None = None) -> list[str]:
    gen = gen or rng()
    kinds: list[str] = []
    for _ in range(frames):
        kinds += [e.kind for e in sim.step(gen)]
    return kinds


# ----------------------------------------------------------------------------- ball on the ground
@pytest.mark.parametrize("spin", ["sliding", "rolling"])
def test_free_roll_matches_flat_model_within_1cm_over_5m(spin: str) -> None:
    sim = ball_only()
    kicked = spin == "sliding"
    start = np.array([-5.5, -3.0])
    vel = np.array([3.0, 1.0]) if kicked else np.array([1.7, 0.5])
    sim.reset(start, NONE, NONE, ball_vel=vel, ball_spin=(0.0, 0.0) if kicked else None)
    params = BallParams()
    traj = (
        FlatBallTrajectory.from_kick(start, vel, params)
        if kicked
        else FlatBallTrajectory.from_rolling(start, vel, params)
    )
    worst = 0.0
    while sim.time < float(traj.time_at_rest) + 0.5:
        sim.step(rng())
        worst = max(worst, float(np.linalg.norm(sim.ball_pos - traj.pos_at(sim.time))))
    assert np.linalg.norm(sim.ball_pos - start) > 5.0
    assert worst < 0.01
    np.testing.assert_allclose(sim.ball_vel, 0.0, atol=1e-12)


def test_simulated_ball_parameters_are_separate_from_the_pipeline_ones() -> None:
    """A mismatched simulator ball stops visibly short of what the default model predicts."""
    start, vel = np.array([-5.0, 0.0]), np.array([3.0, 0.0])
    sim = ball_only(ball=BallParams(acc_roll=-0.4))
    sim.reset(start, NONE, NONE, ball_vel=vel)
    run(sim, 600)
    predicted = FlatBallTrajectory.from_rolling(start, vel, BallParams()).final_pos
    assert np.linalg.norm(sim.ball_pos - predicted) > 1.0


def test_ground_motion_switches_from_sliding_to_rolling_at_the_model_point() -> None:
    params = BallParams()
    v0 = 2.0
    t_switch = v0 * params.inertia_distribution / ((1 + params.inertia_distribution) * 3.0)
    _, _, vx, _, wx, _ = ball_ground_motion((v0, 0.0), (0.0, 0.0), t_switch + 1e-9, params)
    assert vx == pytest.approx(v0 / (1 + params.inertia_distribution), abs=1e-6)
    assert wx == pytest.approx(vx)


def test_chip_follows_the_chip_model_touchdowns_and_passes_over_robots() -> None:
    v3 = np.array([3.0, 0.0, 3.0])
    params = BallParams()
    traj = ChipBallTrajectory.from_kick(np.array([-4.0, 0.0]), v3, params)
    # a robot right under the first hop must not deflect the ball
    sim = Simulation(FIELD, 1, 0)
    sim.reset([-4.0, 0.0], [[-3.0, 0.0]], NONE, ball_vel=v3[:2], ball_vel_z=v3[2], ball_spin=(0, 0))
    touchdowns = []
    prev_vz = v3[2]
    worst = 0.0
    for _ in range(240):
        before = sim.ball_pos3, sim.ball_vel3
        events = sim.step(rng())
        assert not [e for e in events if e.kind == "touch"]
        worst = max(worst, float(np.linalg.norm(sim.ball_pos3 - traj.pos_at(sim.time))))
        vz = sim.ball_vel3[2]
        if prev_vz < 0 <= vz or (prev_vz < 0 and sim.ball_pos3[2] == 0):
            (p, v) = before  # touchdown during this frame: solve the parabola of the last frame
            g = params.gravity
            t = (v[2] + math.sqrt(v[2] ** 2 + 2 * g * p[2])) / g
            touchdowns.append(p[:2] + v[:2] * t)
        prev_vz = vz
    expected = traj.touchdown_locations
    assert len(touchdowns) >= 2
    np.testing.assert_allclose(np.array(touchdowns[:2]), expected[:2], atol=0.03)
    assert worst < 0.03


def test_ball_stays_inside_the_walls_and_goal_counts_as_walls() -> None:
    sim = ball_only()
    sim.reset([5.0, 3.0], NONE, NONE, ball_vel=[6.5, 6.5])
    walls = FIELD.rect_with_boundary.with_margin(-BALL_R + 1e-6)
    for _ in range(300):
        sim.step(rng())
        assert bool(walls.contains(sim.ball_pos))
    sim.reset([5.0, 0.0], NONE, NONE, ball_vel=[6.5, 0.0])
    run(sim, 120)
    x, y = sim.ball_pos
    assert FIELD.half_length < x < FIELD.half_length + FIELD.goal_depth
    assert abs(y) < FIELD.goal_width / 2


# ----------------------------------------------------------------------------- robots
@pytest.mark.parametrize("team", TEAMS)
def test_robot_reaches_target_in_about_the_bang_bang_time_under_its_limits(team: str) -> None:
    sim = Simulation(FIELD, 1, 1)
    start, target = np.array([-2.0, -1.0]), np.array([1.5, 1.0])
    other = np.array([[4.0, -3.0]])
    blue, yellow = (start[None], other) if team == "blue" else (other, start[None])
    sim.reset([0.0, 4.0], blue, yellow)
    limits = sim.limits(team)
    sim.set_command(team, 0, RobotCommand(tuple(target), 1.0))
    expected = BangBang2D(start, target, np.zeros(2), limits.v_max, limits.acc_max).total_time
    arrived = None
    prev = np.zeros(2)
    for _ in range(300):
        sim.step(rng())
        vel = sim.robot_vel(team)[0]
        assert np.linalg.norm(vel) <= limits.v_max * 1.01
        assert np.linalg.norm(vel - prev) <= limits.brk_max * sim.config.frame_dt * 1.05
        prev = vel
        near = np.linalg.norm(sim.robot_pos(team)[0] - target) < 0.01
        if arrived is None and near and np.linalg.norm(vel) < 0.05:
            arrived = sim.time
    assert arrived is not None
    assert arrived == pytest.approx(expected, rel=0.05)
    assert sim.robot_orientation(team)[0] == pytest.approx(1.0, abs=0.01)


def test_arrival_time_with_initial_velocity_close_to_bang_bang() -> None:
    """Moving robots given a new target arrive within a few per cent of BangBang2D's time
    (slightly earlier: shedding velocity may use the brake limit)."""
    gen = np.random.default_rng(5)
    for _ in range(5):
        sim = Simulation(FIELD, 1, 0)
        sim.reset([0.0, 4.3], [gen.uniform(-3, 3, 2)], NONE)
        sim.set_command("blue", 0, RobotCommand(tuple(gen.uniform(-3, 3, 2))))
        run(sim, 30)
        p0, v0 = sim.robot_pos("blue")[0], sim.robot_vel("blue")[0]
        target = gen.uniform(-3, 3, 2)
        sim.set_command("blue", 0, RobotCommand(tuple(target)))
        expected = BangBang2D(p0, target, v0, 3.0, 3.0).total_time
        start = sim.time
        for _ in range(400):
            sim.step(rng())
            pos, vel = sim.robot_pos("blue")[0], sim.robot_vel("blue")[0]
            if np.linalg.norm(pos - target) < 0.01 and np.linalg.norm(vel) < 0.05:
                break
        assert 0.93 * expected <= sim.time - start <= 1.05 * expected


def test_opponents_accelerate_faster_by_default() -> None:
    sim = Simulation(FIELD, 1, 1)
    sim.reset([0.0, 4.0], [[-3.0, 0.0]], [[3.0, 0.0]])
    sim.set_command("blue", 0, RobotCommand((-1.0, 0.0)))
    sim.set_command("yellow", 0, RobotCommand((5.0, 0.0), math.pi))
    run(sim, 20)
    assert np.linalg.norm(sim.robot_vel("yellow")[0]) > np.linalg.norm(sim.robot_vel("blue")[0])


def test_no_tunnelling_through_walls_robots_or_ball() -> None:
    sim = Simulation(FIELD, 2, 1)
    sim.reset([2.0, -1.0], [[5.0, 3.5], [-2.0, 0.0]], [[2.0, 0.0]])
    sim.set_command("blue", 0, RobotCommand((9.0, 6.0)))  # far beyond the corner
    sim.set_command("blue", 1, RobotCommand((6.0, 0.0)))  # through the robot at (2, 0)
    sim.set_command("yellow", 0, RobotCommand((-6.0, 0.0), math.pi))  # head-on
    walls = FIELD.rect_with_boundary
    for _ in range(240):
        sim.step(rng())
        assert sim.max_penetration() < 0.01
        pos = np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")])
        assert bool(np.all(walls.with_margin(-FRONT + 1e-3).contains(pos)))
    # the two robots that met head-on cannot have passed through each other
    assert sim.robot_pos("blue")[1, 0] < sim.robot_pos("yellow")[0, 0]


def test_fast_ball_bounces_off_a_robot() -> None:
    sim = Simulation(FIELD, 1, 0)
    sim.reset([-2.0, 0.0], [[0.0, 0.0]], NONE, ball_vel=[6.5, 0.0], blue_orientation=[math.pi / 2])
    kinds = run(sim, 60)
    assert "touch" in kinds
    assert sim.ball_pos[0] < -0.1 and sim.ball_vel[0] < 0


def ball_depth_in_robot(robot: np.ndarray, orientation: float, ball: np.ndarray) -> float:
    """How deep [m] a ball centred at ``ball`` (2,) reaches into the robot at ``robot`` (2,)
    (circle of radius 0.09 m cut flat at FRONT): ball radius minus the exact distance to that
    convex shape (negative: a gap). Independent of pymunk's contact read-out."""
    c, s = math.cos(orientation), math.sin(orientation)
    rel = ball - robot
    x, y = c * rel[0] + s * rel[1], abs(-s * rel[0] + c * rel[1])
    r, half = math.hypot(x, y), math.sqrt(0.09**2 - FRONT**2)
    if r <= 0.09 and x <= FRONT:
        distance = max(r - 0.09, x - FRONT)
    elif x >= FRONT and y <= half:
        distance = x - FRONT
    elif x * half <= FRONT * y:
        distance = r - 0.09
    else:
        distance = math.hypot(x - FRONT, y - half)
    return BALL_R - distance


def robot_with_gap(kick_point: np.ndarray, orientation: float, gap: float, lateral: float) -> list:
    """Centre of a robot (facing ``orientation``) on the +x side of ``kick_point`` with ``gap``
    [m] between its outline and a ball there, ``lateral`` [m] off the kick line."""
    lo, hi = 0.0, 0.5
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        centre = kick_point + np.array([mid, lateral])
        if -ball_depth_in_robot(centre, orientation, kick_point) < gap:
            lo = mid
        else:
            hi = mid
    return [float(kick_point[0] + hi), float(kick_point[1] + lateral)]


@pytest.mark.parametrize("noise", [0.0, 0.1])
def test_full_speed_kick_into_a_robot_overlaps_it_by_at_most_1cm(noise: float) -> None:
    """A 6.5 m/s kick from one dribbler into another robot's front, side or back, near and
    far, the target plain / dribbling (fast balls bounce) / armed (its kick is pending on
    contact), both robots standing or driving at each other, the kicker turning onto its
    target so the kick fires at different substeps of a frame (mid-frame kicks once ran the
    rest of the frame on coarse steps: 1.1 cm deep). Every frame: <= 1 cm geometrically and by
    pymunk's own read-out."""
    cfg = PhysicsConfig(kick_speed_noise=noise, kick_direction_noise=noise / 10)
    gen = np.random.default_rng(7)
    kick = KickCommand(KickType.STRAIGHT, 6.5)
    kick_point = np.array([FRONT + BALL_R + 0.002, 0.0])
    worst, kicks = 0.0, 0
    for gap, facing, state, turn, driving in itertools.product(
        (0.002, 0.02, 0.05),
        (math.pi, 0.75 * math.pi, 0.5 * math.pi, 0.0),
        ("plain", "dribble", "armed"),
        (0.0, 0.045),
        (False, True),
    ):
        lateral = 0.03 if facing == 0.5 * math.pi else 0.0
        other = robot_with_gap(kick_point, facing, gap, lateral)
        sim = Simulation(FIELD, 2, 0, cfg)
        sim.reset(ball_at_front(), [[0.0, 0.0], other], NONE, blue_orientation=[turn, facing])
        ahead = (0.5, 0.0) if driving else (0.0, 0.0)
        sim.set_command("blue", 0, RobotCommand(ahead, 0.0, dribble=True, kick=kick))
        target = (-0.5, lateral) if driving else tuple(other)
        armed = kick if state == "armed" else None
        cmd = RobotCommand(target, facing, dribble=state != "plain", kick=armed)
        sim.set_command("blue", 1, cmd)
        for _ in range(30):
            kicks += sum(e.kind == "kick" and e.robot == 0 for e in sim.step(gen))
            ori = sim.robot_orientation("blue")
            pos = sim.robot_pos("blue")
            depth = max(ball_depth_in_robot(pos[i], ori[i], sim.ball_pos) for i in range(2))
            worst = max(worst, depth, sim.max_penetration())
            assert worst <= 0.01, (gap, facing, state, turn, driving)
    assert kicks >= 3 * 4 * 3 * 2 * 2  # every case fired its kick
    assert worst > 0.002  # the ball did hit the robots


def soak(seed: int, frames: int) -> None:
    """Random targets (often onto the ball), random dribbling and kicks, both divisions."""
    gen = np.random.default_rng(seed)
    for field, n in ((Field.div_a(), 11), (Field.div_b(), 6)):
        sim = Simulation(field, n, n)
        hx, hy = field.rect_with_boundary.x_max, field.rect_with_boundary.y_max
        inside = field.rect_with_boundary.with_margin(-BALL_R + 1e-6)
        for k in range(frames):
            if k % 20 == 0:
                for team in TEAMS:
                    for i in range(n):
                        target = (gen.uniform(-hx, hx), gen.uniform(-hy, hy))
                        if gen.random() < 0.3:
                            target = tuple(sim.ball_pos + gen.normal(0, 0.1, 2))
                        kick = KickCommand(KickType(int(gen.integers(2))), gen.uniform(1, 8))
                        cmd = RobotCommand(
                            target,
                            gen.uniform(-4, 4),
                            dribble=bool(gen.random() < 0.5),
                            kick=kick if gen.random() < 0.5 else None,
                        )
                        sim.set_command(team, i, cmd)
            sim.step(gen)
            assert sim.max_penetration() < 0.01, (field.name, k)
            assert bool(inside.contains(sim.ball_pos)), (field.name, k)


def test_random_commands_keep_overlaps_below_1cm() -> None:
    soak(1, 1500)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [2, 3, 4])
def test_random_commands_keep_overlaps_below_1cm_long(seed: int) -> None:
    soak(seed, 6000)


# ----------------------------------------------------------------------------- kicking / receiving
def ball_at_front(x: float = 0.0) -> list[float]:
    return [x + FRONT + BALL_R + 0.001, 0.0]


def test_kick_fires_only_with_the_ball_at_the_dribbler() -> None:
    sim = Simulation(FIELD, 1, 0)
    kick = KickCommand(KickType.STRAIGHT, 4.0)
    # ball behind the robot: it must not be kicked
    sim.reset([-0.2, 0.0], [[0.0, 0.0]], NONE)
    sim.set_command("blue", 0, RobotCommand((0.0, 0.0), 0.0, kick=kick))
    assert "kick" not in run(sim, 60)
    assert np.linalg.norm(sim.ball_vel) < 0.1
    # ball touching the front: kicked straight ahead at the commanded speed, kicker disarmed
    sim.reset(ball_at_front(), [[0.0, 0.0]], NONE)
    sim.set_command("blue", 0, RobotCommand((0.05, 0.0), 0.0, kick=kick))
    events = [e for _ in range(30) for e in sim.step(rng())]
    kicks = [e for e in events if e.kind == "kick"]
    assert len(kicks) == 1
    assert kicks[0].details["speed"] == pytest.approx(4.0)
    assert abs(kicks[0].details["direction"]) < 0.03
    assert sim.ball_vel[0] > 2.0 and sim.ball_pos[0] > 1.0
    assert sim.command("blue", 0).kick is None


def test_kick_speed_is_capped_and_noise_comes_from_the_rng() -> None:
    def kick_dir(seed: int, noise: float, speed: float) -> tuple[float, float]:
        cfg = PhysicsConfig(kick_direction_noise=noise, kick_speed_noise=noise)
        sim = Simulation(FIELD, 1, 0, cfg)
        sim.reset(ball_at_front(), [[0.0, 0.0]], NONE)
        cmd = RobotCommand((0.05, 0.0), 0.0, kick=KickCommand(KickType.STRAIGHT, speed))
        sim.set_command("blue", 0, cmd)
        gen = np.random.default_rng(seed)
        for _ in range(30):
            for e in sim.step(gen):
                if e.kind == "kick":
                    return float(e.details["direction"]), float(e.details["speed"])
        raise AssertionError("no kick")

    assert kick_dir(0, 0.0, 9.0)[1] == pytest.approx(6.5)
    assert kick_dir(1, 0.05, 4.0) == kick_dir(1, 0.05, 4.0)
    assert kick_dir(1, 0.05, 4.0) != kick_dir(2, 0.05, 4.0)


def test_chip_kick_flies_at_the_configured_angle() -> None:
    sim = Simulation(FIELD, 1, 0, PhysicsConfig(chip_angle=math.pi / 3))
    sim.reset(ball_at_front(), [[0.0, 0.0]], NONE)
    sim.set_command("blue", 0, RobotCommand((0.05, 0.0), 0.0, kick=KickCommand(KickType.CHIP, 4)))
    kick = next(e for _ in range(30) for e in sim.step(rng()) if e.kind == "kick")
    vx, vy, vz = kick.details["vel3"]
    assert math.atan2(vz, math.hypot(vx, vy)) == pytest.approx(math.pi / 3)
    assert sim.ball_pos3[2] > 0


@pytest.mark.parametrize(("speed", "captured"), [(3.0, True), (6.0, False)])
def test_capture_below_threshold_bounce_above(speed: float, captured: bool) -> None:
    sim = Simulation(FIELD, 1, 0)
    sim.reset([-1.0, 0.0], [[0.0, 0.0]], NONE, ball_vel=[speed, 0.0], blue_orientation=[math.pi])
    sim.set_command("blue", 0, RobotCommand((0.0, 0.0), math.pi, dribble=True))
    kinds = run(sim, 150)
    assert ("capture" in kinds) is captured
    if captured:
        assert sim.possession == ("blue", 0)
        # the ball stays at the dribbler while the robot turns and drives
        sim.set_command("blue", 0, RobotCommand((1.0, 1.0), 0.5, dribble=True))
        run(sim, 120)
        assert sim.possession == ("blue", 0)
        expected = sim.robot_pos("blue")[0] + (FRONT + BALL_R) * np.array(
            [math.cos(0.5), math.sin(0.5)]
        )
        np.testing.assert_allclose(sim.ball_pos, expected, atol=0.005)
        # switching the dribbler off releases the ball
        sim.set_command("blue", 0, RobotCommand((1.0, 1.0), 0.5))
        run(sim, 1)
        assert sim.possession is None
    else:
        assert sim.possession is None
        assert sim.ball_vel[0] < 0


def test_pass_received_and_interception_events() -> None:
    sim = Simulation(FIELD, 2, 1)
    sim.reset(ball_at_front(-2.0), [[-2.0, 0.0], [1.0, 0.0]], [[3.0, 2.0]])
    sim.set_command(
        "blue", 0, RobotCommand((-1.95, 0.0), 0.0, kick=KickCommand(KickType.STRAIGHT, 3))
    )
    sim.set_command("blue", 1, RobotCommand((1.0, 0.0), math.pi, dribble=True))
    events = [e for _ in range(180) for e in sim.step(rng())]
    received = [e for e in events if e.kind == "pass_received"]
    assert len(received) == 1 and received[0].robot == 1
    assert received[0].details["kicker"] == 0 and received[0].details["kicker_team"] == "blue"
    assert sim.possession == ("blue", 1)
    # now blue 1 passes and yellow 0 stands in the way
    sim.reset(ball_at_front(-2.0), [[-2.0, 0.0], [1.0, 0.0]], [[-0.5, 0.0]])
    sim.set_command(
        "blue", 0, RobotCommand((-1.95, 0.0), 0.0, kick=KickCommand(KickType.STRAIGHT, 3))
    )
    sim.set_command("yellow", 0, RobotCommand((-0.5, 0.0), math.pi, dribble=True))
    events = [e for _ in range(120) for e in sim.step(rng())]
    assert [e.team for e in events if e.kind == "interception"] == ["yellow"]
    assert sim.possession == ("yellow", 0)


def test_redirect_kicks_on_contact_towards_the_orientation() -> None:
    sim = Simulation(FIELD, 1, 0)
    facing = math.radians(150)  # a 30 degree redirect
    sim.reset([-1.5, 0.0], [[0.0, 0.0]], NONE, ball_vel=[3.0, 0.0], blue_orientation=[facing])
    kick = KickCommand(KickType.STRAIGHT, 5.0)
    sim.set_command("blue", 0, RobotCommand((0.0, 0.0), facing, kick=kick, redirect=True))
    events = [e for _ in range(90) for e in sim.step(rng())]
    kicks = [e for e in events if e.kind == "kick"]
    assert len(kicks) == 1 and kicks[0].details["redirect"]
    assert sim.possession is None
    direction = math.atan2(sim.ball_vel[1], sim.ball_vel[0])
    assert direction == pytest.approx(facing, abs=0.05)


def test_another_robot_pressing_on_a_held_ball_is_stopped_by_it() -> None:
    sim = Simulation(FIELD, 1, 1)
    sim.reset(ball_at_front(), [[0.0, 0.0]], [[0.5, 0.0]])
    sim.set_command("blue", 0, RobotCommand((0.0, 0.0), 0.0, dribble=True))
    run(sim, 10)
    assert sim.possession == ("blue", 0)
    sim.set_command("yellow", 0, RobotCommand((0.0, 0.0), math.pi, dribble=True))
    for _ in range(90):
        sim.step(rng())
        assert sim.max_penetration() < 0.01
        assert sim.possession == ("blue", 0)
    gap = sim.robot_pos("yellow")[0, 0] - sim.ball_pos[0]
    assert gap == pytest.approx(FRONT + BALL_R, abs=0.01)  # front to front with the ball between


# ----------------------------------------------------------------------------- read-outs and state
def test_world_state_is_in_the_team_attacking_frame() -> None:
    sim = Simulation(FIELD, 2, 1)
    sim.reset(ball_at_front(1.0), [[-1.0, 2.0], [1.0, 0.0]], [[3.0, -1.0]])
    sim.set_command("blue", 1, RobotCommand((1.0, 0.0), 0.0, dribble=True))
    run(sim, 5)
    blue = sim.world_state("blue", GameState.FREE_KICK_US)
    yellow = sim.world_state("yellow", GameState.FREE_KICK_THEM)
    np.testing.assert_allclose(blue.our_pos, sim.robot_pos("blue"))
    np.testing.assert_allclose(yellow.our_pos, -sim.robot_pos("yellow"))
    np.testing.assert_allclose(yellow.their_pos, -sim.robot_pos("blue"))
    np.testing.assert_allclose(yellow.ball_pos, -blue.ball_pos)
    assert yellow.our_orientation[0] == pytest.approx(0.0, abs=1e-6)  # faced -x in the field
    assert blue.ball_handler == 1 and yellow.ball_handler is None
    assert blue.our_limits == sim.limits("blue") and yellow.our_limits == sim.limits("yellow")


def test_observation_noise_needs_an_rng_and_latency_delays() -> None:
    sim = Simulation(FIELD, 1, 0, PhysicsConfig(obs_pos_noise=0.01))
    with pytest.raises(ValueError, match="rng"):
        sim.world_state("blue")
    noisy = sim.world_state("blue", rng=rng())
    assert not np.allclose(noisy.our_pos, sim.robot_pos("blue"))
    sim = Simulation(FIELD, 0, 0, PhysicsConfig(obs_latency_frames=3))
    sim.reset([0.0, 0.0], NONE, NONE, ball_vel=[2.0, 0.0])
    run(sim, 10)
    late = sim.world_state("blue")
    assert late.time == pytest.approx(sim.time - 3 / 60)
    assert late.ball_pos[0] < sim.ball_pos[0]


def scripted_run(sim: Simulation, seed: int, frames: int = 200) -> None:
    gen = np.random.default_rng(seed)
    for k in range(frames):
        if k % 25 == 0:
            for team in TEAMS:
                n = sim.n_blue if team == "blue" else sim.n_yellow
                for i in range(n):
                    target = tuple(gen.uniform(-2, 2, 2)) if gen.random() < 0.7 else sim.ball_pos
                    kick = KickCommand(KickType.STRAIGHT, 3.0) if gen.random() < 0.5 else None
                    sim.set_command(
                        team,
                        i,
                        RobotCommand(tuple(target), gen.uniform(-3, 3), dribble=True, kick=kick),
                    )
        sim.step(gen)


def assert_same_state(a: Simulation, b: Simulation) -> None:
    sa, sb = a.get_state(), b.get_state()
    for key in sa.__dataclass_fields__:
        va, vb = getattr(sa, key), getattr(sb, key)
        if isinstance(va, np.ndarray):
            assert np.array_equal(va, vb), key
        else:
            assert va == vb, key


def test_same_seed_and_commands_are_bit_identical() -> None:
    a, b = Simulation(FIELD, 3, 3), Simulation(FIELD, 3, 3)
    scripted_run(a, 5)
    scripted_run(b, 5)
    assert_same_state(a, b)
    c = Simulation(FIELD, 3, 3)
    scripted_run(c, 6)
    assert not np.array_equal(a.robot_pos("blue"), c.robot_pos("blue"))


def test_set_state_and_pickling_rebuild_the_simulation() -> None:
    sim = Simulation(FIELD, 3, 3)
    scripted_run(sim, 3, frames=100)
    copy = pickle.loads(pickle.dumps(sim))
    assert_same_state(sim, copy)
    assert copy.command("yellow", 2) == sim.command("yellow", 2)
    twin = pickle.loads(pickle.dumps(sim))
    scripted_run(copy, 9)
    scripted_run(twin, 9)
    assert_same_state(copy, twin)
    other = Simulation(FIELD, 3, 3)
    other.set_state(sim.get_state())
    assert_same_state(sim, other)


# ----------------------------------------------------------------------------- bad input
def test_bad_input_raises_clear_errors() -> None:
    sim = Simulation(FIELD, 1, 1)
    with pytest.raises(ValueError, match="target_pos"):
        RobotCommand((math.nan, 0.0))
    with pytest.raises(ValueError, match="target_orientation"):
        RobotCommand((0.0, 0.0), math.inf)
    with pytest.raises(ValueError, match="target_orientation"):
        RobotCommand((0.0, 0.0), "north")  # type: ignore[arg-type]
    for bad in ((1.0, 2.0, 3.0), (1.0,), "ab", None, (1.0, "x")):
        with pytest.raises(ValueError, match="target_pos"):
            RobotCommand(bad)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="max_speed"):
        RobotCommand((0.0, 0.0), max_speed=0.0)
    with pytest.raises(ValueError, match="max_speed"):
        RobotCommand((0.0, 0.0), max_speed=math.nan)
    cmd = RobotCommand(np.array([1.5, -2.0]), np.float64(0.25))  # type: ignore[arg-type]
    assert cmd.target_pos == (1.5, -2.0) and type(cmd.target_pos[0]) is float
    assert type(cmd.target_orientation) is float
    with pytest.raises(ValueError, match="team"):
        sim.set_command("red", 0, RobotCommand((0.0, 0.0)))
    with pytest.raises(ValueError, match="out of range"):
        sim.set_command("blue", 3, RobotCommand((0.0, 0.0)))
    with pytest.raises(ValueError, match="RobotCommand"):
        sim.set_command("blue", 0, (0.0, 0.0))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="redirect"):
        RobotCommand((0.0, 0.0), redirect=True)
    with pytest.raises(ValueError, match="kick speed"):
        KickCommand(KickType.STRAIGHT, -1.0)
    with pytest.raises(ValueError, match="blue_pos"):
        sim.reset([0.0, 0.0], [[0.0, 0.0], [1.0, 1.0]], [[1.0, 0.0]])
    with pytest.raises(ValueError, match="outside"):
        sim.reset([0.0, 0.0], [[20.0, 0.0]], [[1.0, 0.0]])
    with pytest.raises(ValueError, match="NaN"):
        sim.reset([math.nan, 0.0], [[0.0, 0.0]], [[1.0, 0.0]])
    with pytest.raises(ValueError, match="substeps"):
        PhysicsConfig(substeps=2)
    with pytest.raises(TypeError, match="unknown"):
        PhysicsConfig().replace(gravity=1.0)
    with pytest.raises(ValueError, match="rng"):
        sim.step(None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="team"):
        sim.robot_pos("green")


def test_world_state_is_cached_within_a_frame_only() -> None:
    sim = Simulation(FIELD, 1, 1)
    a = sim.world_state("blue")
    assert sim.world_state("blue") is a
    assert sim.world_state("blue", GameState.STOP) is not a
    assert sim.world_state("yellow").our_pos[0, 0] == pytest.approx(-sim.robot_pos("yellow")[0, 0])
    sim.step(rng())
    assert sim.world_state("blue") is not a
    sim.place_ball([1.0, 1.0])
    np.testing.assert_allclose(sim.world_state("blue").ball_pos, [1.0, 1.0])


def test_ball_dropped_while_pressed_into_its_holder_is_pushed_out() -> None:
    """Regression (soak, 4.4 cm overlap for ~6 frames): an opponent pressed a held ball into
    its holder, so a ball-holder contact began, disabled while held; the blocked hold dropped
    the ball and the robot kept dribbling forward. pymunk keeps ``process_collision = False``
    for a contact's lifetime, so the dropped ball passed into the robot. The press and the
    blocked hold are crafted here (ball nudged 4 mm into the front, then the drop a blocked
    hold makes); the contact must push the ball out at once."""
    sim = Simulation(FIELD, 1, 0)
    sim.reset(ball_at_front(), [[0.0, 0.0]], NONE)
    sim.set_command("blue", 0, RobotCommand((0.0, 0.0), 0.0, dribble=True))
    run(sim, 10)
    assert sim.possession == ("blue", 0)
    sim.set_command("blue", 0, RobotCommand((1.0, 0.0), 0.0, dribble=True, max_speed=1.0))
    run(sim, 5)
    # crafted through internals: the pressed contact and the drop a blocked hold makes
    ball = sim._ball
    x, y = ball.position
    ball.position = (x - 0.0005 - 0.004, y)
    sim._space.step(1e-4)  # the contact begins while held, disabled
    sim._drop(0)
    assert sim.possession is None
    for _ in range(40):
        sim.step(rng())
        depth = ball_depth_in_robot(sim.robot_pos("blue")[0], 0.0, sim.ball_pos)
        assert depth < 0.01


# ----------------------------------------------------------------------------- compiled kernel
def test_compiled_control_law_obeys_its_limits_and_stops_on_the_target() -> None:
    """The per-frame bang-bang law (control_into): speed within v_max and the discrete braking
    curve, velocity change within the acceleration (braking) limit, at rest on the target;
    bodies that are not control bodies keep their velocities."""
    from ssl_env._kernels import control_into

    gen = np.random.default_rng(3)
    dt = 1.0 / 60.0
    for trial in range(200):
        n = int(gen.integers(1, 23))
        n_bodies = 2 * n + 1
        data = gen.normal(0.0, 2.0, (n_bodies, 6))
        data[:, 4] *= 1.0 if trial % 2 else 40.0  # unwrapped angles too
        rows = gen.permutation(n_bodies)
        robot_rows, control_rows = rows[:n].astype(np.intp), rows[n : 2 * n].astype(np.intp)
        target = gen.normal(0.0, 3.0, (n, 2))
        if trial % 5 == 0:
            target = data[robot_rows, :2].copy()  # at the target: zero distance
            data[robot_rows, 2:4] = 0.0
        target_ori = gen.uniform(-10.0, 10.0, n)
        limits = [gen.uniform(lo, hi, n) for lo, hi in ((0.5, 3), (1, 4), (1, 6), (1, 10), (1, 50))]
        v_cap, acc, brk, w_max, alpha = limits
        out = np.zeros((n_bodies, 3))
        control_into(
            data, robot_rows, control_rows, 0, 2, 4, 5, target, target_ori,
            v_cap, acc, brk, w_max, alpha, dt, out, 0, 2,
        )  # fmt: skip
        others = np.setdiff1d(np.arange(n_bodies), control_rows)
        assert np.array_equal(out[others, :2], data[others, 2:4])
        assert np.array_equal(out[others, 2], data[others, 5])
        r = data[robot_rows]
        vel, cmd = r[:, 2:4], out[control_rows, :2]
        change = np.hypot(*(cmd - vel).T)
        assert np.all(change <= np.maximum(acc, brk) * dt * (1 + 1e-12) + 1e-15), trial
        dist = np.hypot(*(target - r[:, :2]).T)
        speed_goal = np.minimum(
            np.sqrt((0.5 * dt * acc) ** 2 + 2 * acc * dist) - 0.5 * dt * acc, v_cap
        )
        # the commanded speed never exceeds the goal speed by more than the allowed change
        assert np.all(np.hypot(*cmd.T) <= np.maximum(speed_goal, np.hypot(*vel.T)) + 1e-9)
        if trial % 5 == 0:
            assert np.all(cmd == 0.0)
        w, w_cmd = r[:, 5], out[control_rows, 2]
        assert np.all(np.abs(w_cmd - w) <= alpha * dt * (1 + 1e-12)), trial

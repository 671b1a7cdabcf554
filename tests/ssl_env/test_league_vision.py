"""Vision adapter, Kalman filter, referee mapping and geometry mapping (issue 17 §2, §4)."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("google.protobuf")

from heuristics.ball import BallParams
from heuristics.geometry import Field
from heuristics.world import GameState
from ssl_env.league.filter import ConstantVelocityBank
from ssl_env.league.geometry import (
    ball_params_from_geometry,
    field_from_geometry,
    geometry_from_field,
    inertia_from_k_switch,
)
from ssl_env.league.log import LogRecord, MessageType
from ssl_env.league.proto import ssl_gc_referee_message_pb2 as ref_pb2
from ssl_env.league.proto import ssl_vision_wrapper_pb2 as wrap_pb2
from ssl_env.league.referee import GameStateMapper, referee_message
from ssl_env.league.vision import AdapterConfig, FilterConfig, VisionAdapter

R = ref_pb2.Referee
T0 = 1_767_225_600.0


def frame(
    t: float,
    blue: dict[int, tuple[float, float, float | None]] | None = None,
    yellow: dict[int, tuple[float, float, float | None]] | None = None,
    ball: tuple[float, float] | None = (0.0, 0.0),
    camera: int = 0,
    confidence: float = 0.9,
) -> bytes:
    """A wrapper packet with a detection; positions in mm, orientation in rad or None."""
    p = wrap_pb2.SSL_WrapperPacket()
    d = p.detection
    d.frame_number, d.t_capture, d.t_sent, d.camera_id = 1, T0 + t, T0 + t, camera
    if ball is not None:
        b = d.balls.add()
        b.confidence, b.x, b.y, b.pixel_x, b.pixel_y = 0.9, ball[0], ball[1], 0, 0
    for robots, team in ((d.robots_blue, blue or {}), (d.robots_yellow, yellow or {})):
        for rid, (x, y, o) in team.items():
            r = robots.add()
            r.confidence, r.robot_id, r.x, r.y, r.pixel_x, r.pixel_y = confidence, rid, x, y, 0, 0
            if o is not None:
                r.orientation = o
    return p.SerializeToString()


def referee(command: int, counter: int, t: float = 0.0, **kw: object) -> bytes:
    return referee_message(T0 + t, command, counter, T0 + t, **kw).SerializeToString()  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------- filter
def test_filter_recovers_a_constant_velocity() -> None:
    bank = ConstantVelocityBank(1, 2, measurement_noise=0.002, acceleration_noise=5.0)
    rng = np.random.default_rng(0)
    v = np.array([1.5, -0.7])
    errs, vels = [], []
    for k in range(240):
        t = k / 60
        z = np.array([[0.3, 0.2]]) + v * t + rng.normal(0, 0.002, (1, 2))
        bank.update(np.array([0]), t, z)
        p, vel, std = bank.predict(np.array([0]), t)
        errs.append(np.abs(p[0] - (np.array([0.3, 0.2]) + v * t)).max())
        vels.append(vel[0])
    # the estimate is unbiased and its scatter is what the filter's covariance says
    assert np.allclose(np.mean(vels[120:], axis=0), v, atol=0.03)
    vel_std = math.sqrt(bank.cov[0, 2])
    assert np.std(np.asarray(vels[120:])[:, 0]) < 2 * vel_std
    assert np.mean(errs[60:]) < 0.002
    assert 0 < std[0] < 0.002


def test_filter_gate_restarts_and_late_measurements_are_ignored() -> None:
    bank = ConstantVelocityBank(2, 2, 0.002, 5.0, gate=0.2)
    for k in range(10):
        bank.update(np.array([0, 1]), k / 60, np.array([[k * 0.01, 0.0], [1.0, 1.0]]))
    assert bank.update(np.array([0]), 10 / 60, np.array([[2.0, 2.0]])) == 1
    p, v, _ = bank.predict(np.array([0]), 10 / 60)
    assert np.allclose(p[0], (2, 2)) and np.allclose(v[0], 0)
    before = bank.pos[1].copy()
    bank.update(np.array([1]), 0.05, np.array([[5.0, 5.0]]))  # older than its last update
    assert np.array_equal(bank.pos[1], before)


def test_angular_filter_crosses_pi_smoothly() -> None:
    bank = ConstantVelocityBank(1, 1, 0.01, 50.0, angular=True)
    w = 2.0
    for k in range(90):
        t = k / 60
        angle = (3.0 + w * t + math.pi) % (2 * math.pi) - math.pi
        bank.update(np.array([0]), t, np.array([[angle]]))
    _, vel, _ = bank.predict(np.array([0]), 89 / 60)
    assert vel[0, 0] == pytest.approx(w, abs=0.05)
    assert -math.pi <= bank.pos[0, 0] < math.pi


# ---------------------------------------------------------------------------------- adapter
def test_frame_units_ids_and_velocities() -> None:
    ad = VisionAdapter(AdapterConfig(team="blue", side="negative"))
    for k in range(30):
        t = k / 60
        ad.feed_vision(
            frame(
                t,
                blue={3: (1000.0 + 600 * t, -500.0, 0.5), 9: (-2000.0, 0.0, 0.0)},
                yellow={1: (3000.0, 1000.0, 1.0)},
                ball=(100.0, 200.0),
            )
        )
    w = ad.world()
    assert w is not None
    assert list(ad.our_ids) == [3, 9] and list(ad.their_ids) == [1]
    assert w.our_pos[0] == pytest.approx((1.0 + 0.6 * 29 / 60, -0.5), abs=1e-3)
    assert w.our_vel[0] == pytest.approx((0.6, 0.0), abs=0.05)
    assert w.ball_pos == pytest.approx((0.1, 0.2), abs=1e-4)
    assert w.our_orientation[0] == pytest.approx(0.5, abs=1e-3)
    assert w.time == pytest.approx(29 / 60)
    assert w.game_state is GameState.RUNNING  # no referee
    assert ad.issues["referee_missing"] == 1 and ad.issues["geometry_missing"] == 1


@pytest.mark.parametrize(
    ("team", "blue_positive", "mirrored"),
    [
        ("blue", True, True),
        ("blue", False, False),
        ("yellow", True, False),
        ("yellow", False, True),
    ],
)
def test_side_from_the_referee(team: str, blue_positive: bool, mirrored: bool) -> None:
    ad = VisionAdapter(AdapterConfig(team=team))
    ad.feed_referee(referee(R.FORCE_START, 1, blue_on_positive_half=blue_positive, blue_keeper=4))
    ad.feed_vision(
        frame(
            0.0,
            blue={4: (2000.0, 1000.0, 0.25)},
            yellow={4: (-1000.0, 0.0, 0.0)},
            ball=(500.0, -300.0),
        )
    )
    w = ad.world()
    assert w is not None
    sign = -1.0 if mirrored else 1.0
    assert w.ball_pos == pytest.approx((sign * 0.5, sign * -0.3))
    ours = (2.0, 1.0) if team == "blue" else (-1.0, 0.0)
    assert w.our_pos[0] == pytest.approx((sign * ours[0], sign * ours[1]))
    if team == "blue":
        expected = 0.25 - math.pi if mirrored else 0.25
        assert w.our_orientation[0] == pytest.approx(expected)
    assert w.our_keeper == (0 if team == "blue" else None)
    assert ad.issues["side_unknown"] == 0


def test_side_parameter_without_referee() -> None:
    ad = VisionAdapter(AdapterConfig(side="positive"))
    ad.feed_vision(frame(0.0, ball=(1000.0, 0.0)))
    w = ad.world()
    assert w is not None and w.ball_pos[0] == pytest.approx(-1.0)
    auto = VisionAdapter(AdapterConfig(side="auto"))
    auto.feed_vision(frame(0.0, ball=(1000.0, 0.0)))
    w = auto.world()
    assert w is not None and w.ball_pos[0] == pytest.approx(1.0)
    assert auto.issues["side_unknown"] == 1


def test_keeper_rows_from_team_info() -> None:
    ad = VisionAdapter(AdapterConfig(team="yellow"))
    ad.feed_referee(referee(R.STOP, 1, blue_keeper=9, yellow_keeper=7))
    ad.feed_vision(
        frame(
            0.0,
            blue={9: (0, 0, 0.0)},
            yellow={3: (0, 500, 0.0), 7: (0, 1000, 0.0), 9: (0, 2000, 0.0)},
        )
    )
    w = ad.world()
    assert w is not None
    assert w.our_keeper == 1 and w.their_keeper == 0
    assert w.game_state is GameState.STOP


def test_two_cameras_merge_into_one_robot() -> None:
    ad = VisionAdapter()
    for k in range(20):
        t = k / 60
        cam = k % 2
        ad.feed_vision(frame(t, blue={2: (1000.0 + 1200 * t, 0.0, 0.0)}, camera=cam, ball=(0, 0)))
    w = ad.world()
    assert w is not None and w.n_ours == 1
    assert w.our_vel[0, 0] == pytest.approx(1.2, abs=0.05)
    assert ad.counts["detection_frames"] == 20


def test_bad_detections_are_counted_not_fatal() -> None:
    ad = VisionAdapter()
    ad.feed_vision(frame(0.0, blue={1: (0, 0, 0.3)}))
    ad.feed_vision(frame(1 / 60, blue={1: (0, 0, None)}))  # without orientation
    w = ad.world()
    assert w is not None and w.our_orientation[0] == pytest.approx(0.3, abs=1e-6)
    assert ad.issues["robot_without_orientation"] == 1
    # duplicate id in one frame: the more confident one is kept
    p = wrap_pb2.SSL_WrapperPacket()
    p.ParseFromString(frame(2 / 60, blue={1: (0, 0, 0.3)}))
    extra = p.detection.robots_blue.add()
    extra.CopyFrom(p.detection.robots_blue[0])
    extra.x, extra.confidence = 50.0, 0.99
    ad.feed_vision(p.SerializeToString())
    assert ad.issues["duplicate_robot"] == 1
    # out of order: an older frame of the same camera
    assert not ad.feed_vision(frame(1 / 120, blue={1: (4000, 0, 0.0)}))
    assert ad.issues["out_of_order_frame"] == 1
    # NaN coordinates, id out of range, robot without id, garbage bytes
    bad = wrap_pb2.SSL_WrapperPacket()
    bad.ParseFromString(frame(3 / 60, blue={1: (float("nan"), 0, 0.0), 20: (0, 0, 0.0)}))
    noid = bad.detection.robots_blue.add()
    noid.confidence, noid.x, noid.y, noid.pixel_x, noid.pixel_y = 1, 0, 0, 0, 0
    ad.feed_vision(bad.SerializeToString())
    assert ad.issues["invalid_value"] == 1 and ad.issues["invalid_robot_id"] == 1
    assert ad.issues["robot_without_id"] == 1
    assert not ad.feed_vision(b"\x0a\x03\x08")
    ad.feed_referee(b"\x08\x01")  # parses, lacks required fields
    assert ad.issues["malformed_packet"] == 2


def test_ball_missing_is_interpolated_then_held() -> None:
    cfg = AdapterConfig(filter=FilterConfig(ball_coast=0.2))
    ad = VisionAdapter(cfg)
    for k in range(30):
        ad.feed_vision(frame(k / 60, ball=(1000.0 * k / 60, 0.0)))
    states = []
    for k in range(30, 90):
        ad.feed_vision(frame(k / 60, ball=None))
        w = ad.world()
        assert w is not None
        states.append((w.ball_pos[0], w.ball_speed))
    assert states[5][0] == pytest.approx(35 / 60, abs=0.01)  # predicted on
    assert states[-1][1] == 0.0 and states[-1][0] == pytest.approx(states[-2][0])
    # 0.2 s of 60 Hz frames predicted (12, or 11 where 12/60 rounds above 0.2), the rest held
    assert ad.issues["ball_interpolated"] + ad.issues["ball_missing"] == 60
    assert ad.issues["ball_interpolated"] in (11, 12)


def test_no_world_before_the_first_ball() -> None:
    ad = VisionAdapter()
    ad.feed_vision(frame(0.0, blue={0: (0, 0, 0.0)}, ball=None))
    assert ad.world() is None and ad.issues["no_ball"] == 1


def test_robots_leave_after_the_timeout_and_outside_the_walls() -> None:
    ad = VisionAdapter(AdapterConfig(filter=FilterConfig(robot_timeout=0.5)))
    ad.feed_vision(frame(0.0, blue={0: (0, 0, 0.0), 1: (1000, 0, 0.0), 2: (9000.0, 0, 0.0)}))
    w = ad.world()
    assert w is not None and list(ad.our_ids) == [0, 1]
    assert ad.issues["robot_outside_field"] == 1
    ad.feed_vision(frame(0.4, blue={0: (0, 0, 0.0)}))
    assert ad.world() is not None and list(ad.our_ids) == [0, 1]
    ad.feed_vision(frame(0.7, blue={0: (0, 0, 0.0)}))
    assert ad.world() is not None and list(ad.our_ids) == [0]


def test_unknown_and_guessed_record_types() -> None:
    ad = VisionAdapter()
    assert not ad.feed(LogRecord(0, 99, b"\x01"))
    assert not ad.feed(LogRecord(0, MessageType.SSL_VISION_TRACKER_2020, b""))
    assert not ad.feed(LogRecord(0, MessageType.BLANK, b""))
    assert ad.feed(LogRecord(0, MessageType.UNKNOWN, frame(0.0)))  # guessed: vision
    ad.feed(LogRecord(0, MessageType.UNKNOWN, referee(R.STOP, 1)))  # guessed: referee
    assert ad.counts["referee_messages"] == 1
    assert ad.feed(LogRecord(0, MessageType.SSL_VISION_2010, frame(0.1)))
    assert ad.issues == {"unknown_message_type": 1, "skipped_tracker": 1}


# ---------------------------------------------------------------------------------- geometry
def test_field_and_ball_models_from_geometry() -> None:
    ball = BallParams(acc_slide=-3.4, acc_roll=-0.31, inertia_distribution=0.5625)
    geo = geometry_from_field(Field.div_b(), ball)
    assert geo.models.straight_two_phase.k_switch == pytest.approx(0.64)
    field = field_from_geometry(geo.field)
    ref = Field.div_b()
    for key in (
        "length",
        "width",
        "goal_width",
        "goal_depth",
        "penalty_area_depth",
        "penalty_area_width",
        "boundary_width",
        "center_circle_radius",
    ):
        assert getattr(field, key) == pytest.approx(getattr(ref, key)), key
    back = ball_params_from_geometry(geo)
    assert back.inertia_distribution == pytest.approx(0.5625)
    assert back.switch_speed_ratio == pytest.approx(0.64)
    assert (back.acc_slide, back.acc_roll) == (-3.4, pytest.approx(-0.31))
    assert back.chip_damping_z == pytest.approx(ball.chip_damping_z)


def test_k_switch_mapping() -> None:
    assert inertia_from_k_switch(2 / 3) == pytest.approx(0.5)
    assert inertia_from_k_switch(5 / 7) == pytest.approx(0.4)  # solid sphere
    for bad in (0.0, 1.0, 1.2):
        with pytest.raises(ValueError, match="k_switch"):
            inertia_from_k_switch(bad)


def test_adapter_takes_the_geometry_and_counts_a_bad_one() -> None:
    ad = VisionAdapter(AdapterConfig(field=Field.div_a()))
    geo = wrap_pb2.SSL_WrapperPacket()
    geo.geometry.CopyFrom(geometry_from_field(Field.div_b()))
    ad.feed_vision(geo.SerializeToString())
    assert ad.geometry_received and ad.field.length == pytest.approx(9.0)
    broken = wrap_pb2.SSL_WrapperPacket()
    broken.geometry.CopyFrom(geometry_from_field(Field.div_b()))
    broken.geometry.field.field_width = -5
    ad.feed_vision(broken.SerializeToString())
    assert ad.issues["invalid_geometry"] == 1 and ad.field.width == pytest.approx(6.0)


# ---------------------------------------------------------------------------------- referee
@pytest.mark.parametrize(
    ("command", "blue_state", "yellow_state"),
    [
        (R.HALT, GameState.STOP, GameState.STOP),
        (R.STOP, GameState.STOP, GameState.STOP),
        (R.BALL_PLACEMENT_BLUE, GameState.STOP, GameState.STOP),
        (R.BALL_PLACEMENT_YELLOW, GameState.STOP, GameState.STOP),
        (R.TIMEOUT_BLUE, GameState.STOP, GameState.STOP),
        (R.TIMEOUT_YELLOW, GameState.STOP, GameState.STOP),
        (R.PREPARE_KICKOFF_BLUE, GameState.KICKOFF_US, GameState.KICKOFF_THEM),
        (R.PREPARE_KICKOFF_YELLOW, GameState.KICKOFF_THEM, GameState.KICKOFF_US),
        (R.DIRECT_FREE_BLUE, GameState.FREE_KICK_US, GameState.FREE_KICK_THEM),
        (R.DIRECT_FREE_YELLOW, GameState.FREE_KICK_THEM, GameState.FREE_KICK_US),
        (R.INDIRECT_FREE_BLUE, GameState.FREE_KICK_US, GameState.FREE_KICK_THEM),
        (R.NORMAL_START, GameState.RUNNING, GameState.RUNNING),
        (R.FORCE_START, GameState.RUNNING, GameState.RUNNING),
        (R.PREPARE_PENALTY_BLUE, GameState.STOP, GameState.STOP),
    ],
)
def test_command_mapping(command: int, blue_state: GameState, yellow_state: GameState) -> None:
    for team, expected in (("blue", blue_state), ("yellow", yellow_state)):
        m = GameStateMapper(team)
        m.update(referee_message(T0, command, 1, T0))
        assert m.state(np.zeros(2)) is expected, (team, command)


def test_kickoff_lasts_until_the_ball_moved() -> None:
    m = GameStateMapper("yellow")
    m.update(referee_message(T0, R.PREPARE_KICKOFF_YELLOW, 1, T0))
    assert m.state(np.array([0.0, 0.0])) is GameState.KICKOFF_US
    assert m.state(np.array([0.3, 0.0])) is GameState.KICKOFF_US  # before NORMAL_START
    m.update(referee_message(T0 + 1, R.NORMAL_START, 2, T0 + 1))
    assert m.state(np.array([0.3, 0.0])) is GameState.KICKOFF_US
    assert m.state(np.array([0.34, 0.0])) is GameState.KICKOFF_US
    assert m.state(np.array([0.36, 0.0])) is GameState.RUNNING
    # the same message again (same counter) changes nothing
    m.update(referee_message(T0 + 1.1, R.NORMAL_START, 2, T0 + 1))
    assert m.state(np.array([0.0, 0.0])) is GameState.RUNNING


def test_free_kick_and_penalty_end_when_the_ball_moved() -> None:
    m = GameStateMapper("blue")
    m.update(referee_message(T0, R.DIRECT_FREE_YELLOW, 1, T0))
    assert m.state(np.array([1.0, 1.0])) is GameState.FREE_KICK_THEM
    assert m.state(np.array([1.0, 1.06])) is GameState.RUNNING
    m.update(referee_message(T0, R.PREPARE_PENALTY_BLUE, 2, T0))
    assert m.state(np.array([4.0, 0.0])) is GameState.STOP
    m.update(referee_message(T0, R.NORMAL_START, 3, T0))
    assert m.state(np.array([4.0, 0.0])) is GameState.FREE_KICK_US
    assert m.state(np.array([4.1, 0.0])) is GameState.RUNNING


def test_bad_config_is_a_clear_error() -> None:
    with pytest.raises(ValueError, match="team"):
        AdapterConfig(team="red")
    with pytest.raises(ValueError, match="side"):
        AdapterConfig(side="left")
    with pytest.raises(ValueError, match="robot_timeout"):
        FilterConfig(robot_timeout=0.0)

"""Wire compatibility of the project's .proto files with the league's (issue 17 §1).

Two independent checks, so that a wrong field number, type or label cannot pass:
1. every field of every message against a table transcribed from the spec page
   (../shared/spec/ssl_protocols.md: "number name type label");
2. packets built byte by byte from that table with a hand-written encoder, parsed by the
   generated classes, and the generated classes' own bytes compared with the hand-built ones.
"""

from __future__ import annotations

import struct

import pytest

pytest.importorskip("google.protobuf")

from google.protobuf.descriptor import FieldDescriptor

from ssl_env.league.proto import ssl_gc_referee_message_pb2 as ref_pb2
from ssl_env.league.proto import ssl_vision_detection_pb2 as det_pb2
from ssl_env.league.proto import ssl_vision_geometry_pb2 as geo_pb2
from ssl_env.league.proto import ssl_vision_wrapper_pb2 as wrap_pb2

# ---------------------------------------------------------------------------------------------
# 1. the spec page's table
# ---------------------------------------------------------------------------------------------
SPEC = {
    det_pb2.SSL_DetectionBall: "1 confidence float req; 2 area uint32 opt; 3 x float req; "
    "4 y float req; 5 z float opt; 6 pixel_x float req; 7 pixel_y float req",
    det_pb2.SSL_DetectionRobot: "1 confidence float req; 2 robot_id uint32 opt; 3 x float req; "
    "4 y float req; 5 orientation float opt; 6 pixel_x float req; 7 pixel_y float req; "
    "8 height float opt",
    det_pb2.SSL_DetectionFrame: "1 frame_number uint32 req; 2 t_capture double req; "
    "3 t_sent double req; 8 t_capture_camera double opt; 4 camera_id uint32 req; "
    "5 balls message rep; 6 robots_yellow message rep; 7 robots_blue message rep",
    geo_pb2.Vector2f: "1 x float req; 2 y float req",
    geo_pb2.SSL_FieldLineSegment: "1 name string req; 2 p1 message req; 3 p2 message req; "
    "4 thickness float req; 5 type enum opt",
    geo_pb2.SSL_FieldCircularArc: "1 name string req; 2 center message req; 3 radius float req; "
    "4 a1 float req; 5 a2 float req; 6 thickness float req; 7 type enum opt",
    geo_pb2.SSL_GeometryFieldSize: "1 field_length int32 req; 2 field_width int32 req; "
    "3 goal_width int32 req; 4 goal_depth int32 req; 5 boundary_width int32 req; "
    "6 field_lines message rep; 7 field_arcs message rep; 8 penalty_area_depth int32 opt; "
    "9 penalty_area_width int32 opt; 10 center_circle_radius int32 opt; "
    "11 line_thickness int32 opt; 12 goal_center_to_penalty_mark int32 opt; "
    "13 goal_height int32 opt; 14 ball_radius float opt; 15 max_robot_radius float opt; "
    "16 boundary_width_goal_line int32 opt; 17 goal_substitution_area_width int32 opt",
    geo_pb2.SSL_GeometryCameraCalibration: "1 camera_id uint32 req; 2 focal_length float req; "
    "3 principal_point_x float req; 4 principal_point_y float req; 5 distortion float req; "
    "6 q0 float req; 7 q1 float req; 8 q2 float req; 9 q3 float req; 10 tx float req; "
    "11 ty float req; 12 tz float req; 13 derived_camera_world_tx float opt; "
    "14 derived_camera_world_ty float opt; 15 derived_camera_world_tz float opt; "
    "16 pixel_image_width uint32 opt; 17 pixel_image_height uint32 opt",
    geo_pb2.SSL_BallModelStraightTwoPhase: "1 acc_slide double req; 2 acc_roll double req; "
    "3 k_switch double req",
    geo_pb2.SSL_BallModelChipFixedLoss: "1 damping_xy_first_hop double req; "
    "2 damping_xy_other_hops double req; 3 damping_z double req",
    geo_pb2.SSL_GeometryModels: "1 straight_two_phase message opt; 2 chip_fixed_loss message opt",
    geo_pb2.SSL_GeometryData: "1 field message req; 2 calib message rep; 3 models message opt",
    wrap_pb2.SSL_WrapperPacket: "1 detection message opt; 2 geometry message opt; "
    "3 source enum opt",
    ref_pb2.Referee: "1 packet_timestamp uint64 req; 2 stage enum req; "
    "3 stage_time_left sint64 opt; 4 command enum req; 5 command_counter uint32 req; "
    "6 command_timestamp uint64 req; 7 yellow message req; 8 blue message req; "
    "9 designated_position message opt; 10 blue_team_on_positive_half bool opt; "
    "12 next_command enum opt; 15 current_action_time_remaining int64 opt; "
    "18 source_identifier string opt; 19 match_type enum opt; 20 status_message string opt",
    ref_pb2.Referee.Point: "1 x float req; 2 y float req",
    ref_pb2.Referee.TeamInfo: "1 name string req; 2 score uint32 req; 3 red_cards uint32 req; "
    "4 yellow_card_times uint32 rep; 5 yellow_cards uint32 req; 6 timeouts uint32 req; "
    "7 timeout_time uint32 req; 8 goalkeeper uint32 req; 9 foul_counter uint32 opt; "
    "10 ball_placement_failures uint32 opt; 12 can_place_ball bool opt; "
    "13 max_allowed_bots uint32 opt; 14 bot_substitution_intent bool opt; "
    "15 ball_placement_failures_reached bool opt; 16 bot_substitution_allowed bool opt; "
    "17 bot_substitutions_left uint32 opt; 18 bot_substitution_time_left uint32 opt",
}
_TYPES = {
    "float": FieldDescriptor.TYPE_FLOAT,
    "double": FieldDescriptor.TYPE_DOUBLE,
    "uint32": FieldDescriptor.TYPE_UINT32,
    "int32": FieldDescriptor.TYPE_INT32,
    "uint64": FieldDescriptor.TYPE_UINT64,
    "int64": FieldDescriptor.TYPE_INT64,
    "sint64": FieldDescriptor.TYPE_SINT64,
    "bool": FieldDescriptor.TYPE_BOOL,
    "string": FieldDescriptor.TYPE_STRING,
    "enum": FieldDescriptor.TYPE_ENUM,
    "message": FieldDescriptor.TYPE_MESSAGE,
}
ENUMS = {
    geo_pb2.SSL_FieldShapeType: "Undefined 0, CenterCircle 1, TopTouchLine 2, BottomTouchLine 3, "
    "LeftGoalLine 4, RightGoalLine 5, HalfwayLine 6, CenterLine 7, LeftPenaltyStretch 8, "
    "RightPenaltyStretch 9, LeftFieldLeftPenaltyStretch 10, LeftFieldRightPenaltyStretch 11, "
    "RightFieldLeftPenaltyStretch 12, RightFieldRightPenaltyStretch 13",
    wrap_pb2.SSL_Source: "SSL_SOURCE_UNKNOWN 0, SSL_SOURCE_OTHER 1, SSL_SOURCE_SSL_VISION 2, "
    "SSL_SOURCE_VISION_PROCESSOR 3, SSL_SOURCE_GRSIM 4, SSL_SOURCE_ERFORCE_SIM 5",
    ref_pb2.Referee.Stage: "NORMAL_FIRST_HALF_PRE 0, NORMAL_FIRST_HALF 1, NORMAL_HALF_TIME 2, "
    "NORMAL_SECOND_HALF_PRE 3, NORMAL_SECOND_HALF 4, EXTRA_TIME_BREAK 5, EXTRA_FIRST_HALF_PRE 6, "
    "EXTRA_FIRST_HALF 7, EXTRA_HALF_TIME 8, EXTRA_SECOND_HALF_PRE 9, EXTRA_SECOND_HALF 10, "
    "PENALTY_SHOOTOUT_BREAK 11, PENALTY_SHOOTOUT 12, POST_GAME 13",
    ref_pb2.Referee.Command: "HALT 0, STOP 1, NORMAL_START 2, FORCE_START 3, "
    "PREPARE_KICKOFF_YELLOW 4, PREPARE_KICKOFF_BLUE 5, PREPARE_PENALTY_YELLOW 6, "
    "PREPARE_PENALTY_BLUE 7, DIRECT_FREE_YELLOW 8, DIRECT_FREE_BLUE 9, INDIRECT_FREE_YELLOW 10, "
    "INDIRECT_FREE_BLUE 11, TIMEOUT_YELLOW 12, TIMEOUT_BLUE 13, GOAL_YELLOW 14, GOAL_BLUE 15, "
    "BALL_PLACEMENT_YELLOW 16, BALL_PLACEMENT_BLUE 17",
    ref_pb2.MatchType: "UNKNOWN_MATCH 0, GROUP_PHASE 1, ELIMINATION_PHASE 2, FRIENDLY 3",
}


@pytest.mark.parametrize("cls", list(SPEC), ids=lambda c: c.DESCRIPTOR.name)
def test_fields_match_the_spec_table(cls: type) -> None:
    desc = cls.DESCRIPTOR
    expected = {}
    for item in SPEC[cls].split(";"):
        number, name, kind, label = item.split()
        expected[name] = (int(number), _TYPES[kind], label)
    assert set(desc.fields_by_name) == set(expected), desc.name
    for name, (number, kind, label) in expected.items():
        f = desc.fields_by_name[name]
        assert f.number == number, f"{desc.name}.{name}"
        assert f.type == kind, f"{desc.name}.{name}"
        assert ("rep" if f.is_repeated else "req" if f.is_required else "opt") == label, (
            f"{desc.name}.{name}"
        )


def test_packed_and_reserved_fields() -> None:
    assert ref_pb2.Referee.TeamInfo.DESCRIPTOR.fields_by_name["yellow_card_times"].is_packed
    numbers = {f.number for f in ref_pb2.Referee.DESCRIPTOR.fields}
    assert not numbers & {11, 13, 14}


@pytest.mark.parametrize("enum", list(ENUMS), ids=lambda e: e.DESCRIPTOR.name)
def test_enum_values_match_the_spec(enum: object) -> None:
    expected = {}
    for item in ENUMS[enum].split(","):  # type: ignore[index]
        name, value = item.split()
        expected[name] = int(value)
    desc = enum.DESCRIPTOR  # type: ignore[attr-defined]
    assert {v.name: v.number for v in desc.values} == expected


def test_nested_message_types() -> None:
    frame = det_pb2.SSL_DetectionFrame.DESCRIPTOR.fields_by_name
    assert frame["balls"].message_type.name == "SSL_DetectionBall"
    assert frame["robots_blue"].message_type.name == "SSL_DetectionRobot"
    wrapper = wrap_pb2.SSL_WrapperPacket.DESCRIPTOR.fields_by_name
    assert wrapper["detection"].message_type.name == "SSL_DetectionFrame"
    assert wrapper["geometry"].message_type.name == "SSL_GeometryData"
    assert wrapper["source"].enum_type.name == "SSL_Source"
    referee = ref_pb2.Referee.DESCRIPTOR.fields_by_name
    assert referee["yellow"].message_type.name == "TeamInfo"
    assert referee["next_command"].enum_type.name == "Command"
    assert referee["match_type"].enum_type.name == "MatchType"


# ---------------------------------------------------------------------------------------------
# 2. bytes built by hand
# ---------------------------------------------------------------------------------------------
def varint(n: int) -> bytes:
    n &= (1 << 64) - 1  # negative int32/int64: ten bytes of two's complement
    out = bytearray()
    while True:
        byte = n & 0x7F
        n >>= 7
        if n:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return bytes(out)


def key(field: int, wire: int) -> bytes:
    return varint(field << 3 | wire)


def f_var(field: int, n: int) -> bytes:
    return key(field, 0) + varint(n)


def f_sint(field: int, n: int) -> bytes:
    return key(field, 0) + varint((n << 1) ^ (n >> 63))


def f_float(field: int, x: float) -> bytes:
    return key(field, 5) + struct.pack("<f", x)


def f_double(field: int, x: float) -> bytes:
    return key(field, 1) + struct.pack("<d", x)


def f_len(field: int, payload: bytes) -> bytes:
    return key(field, 2) + varint(len(payload)) + payload


def ball_bytes() -> bytes:
    return (
        f_float(1, 0.875)
        + f_var(2, 42)
        + f_float(3, 1234.5)
        + f_float(4, -250.25)
        + f_float(5, 60.0)
        + f_float(6, 320.0)
        + f_float(7, 240.5)
    )


def robot_bytes(rid: int, x: float, y: float, orientation: float) -> bytes:
    return (
        f_float(1, 0.5)
        + f_var(2, rid)
        + f_float(3, x)
        + f_float(4, y)
        + f_float(5, orientation)
        + f_float(6, 10.0)
        + f_float(7, 20.0)
        + f_float(8, 150.0)
    )


def frame_bytes() -> bytes:
    return (
        f_var(1, 777)
        + f_double(2, 1767225600.125)
        + f_double(3, 1767225600.135)
        + f_var(4, 3)
        + f_len(5, ball_bytes())
        + f_len(6, robot_bytes(4, -1000.0, 500.0, -1.5))
        + f_len(7, robot_bytes(11, 2000.0, -750.0, 3.0))
        + f_double(8, 12.5)
    )


def test_detection_frame_parses_from_hand_built_bytes() -> None:
    packet = wrap_pb2.SSL_WrapperPacket()
    packet.ParseFromString(f_len(1, frame_bytes()) + f_var(3, 2))
    det = packet.detection
    assert packet.source == wrap_pb2.SSL_SOURCE_SSL_VISION
    assert det.frame_number == 777 and det.camera_id == 3
    assert det.t_capture == 1767225600.125 and det.t_sent == 1767225600.135
    assert det.t_capture_camera == 12.5
    (ball,) = det.balls
    assert (ball.confidence, ball.area, ball.x, ball.y, ball.z) == (0.875, 42, 1234.5, -250.25, 60)
    assert (ball.pixel_x, ball.pixel_y) == (320.0, 240.5)
    (yellow,) = det.robots_yellow
    (blue,) = det.robots_blue
    assert (yellow.robot_id, yellow.x, yellow.y, yellow.orientation) == (4, -1000.0, 500.0, -1.5)
    assert (blue.robot_id, blue.x, blue.y, blue.orientation) == (11, 2000.0, -750.0, 3.0)
    assert blue.height == 150.0 and blue.confidence == 0.5


def test_generated_classes_write_the_hand_built_bytes() -> None:
    ball = det_pb2.SSL_DetectionBall(
        confidence=0.875, area=42, x=1234.5, y=-250.25, z=60.0, pixel_x=320.0, pixel_y=240.5
    )
    assert ball.SerializeToString() == ball_bytes()
    robot = det_pb2.SSL_DetectionRobot(
        confidence=0.5,
        robot_id=4,
        x=-1000.0,
        y=500.0,
        orientation=-1.5,
        pixel_x=10.0,
        pixel_y=20.0,
        height=150.0,
    )
    assert robot.SerializeToString() == robot_bytes(4, -1000.0, 500.0, -1.5)


def geometry_bytes() -> bytes:
    line = (
        f_len(1, b"TopTouchLine")
        + f_len(2, f_float(1, -6000.0) + f_float(2, 4500.0))
        + f_len(3, f_float(1, 6000.0) + f_float(2, 4500.0))
        + f_float(4, 10.0)
        + f_var(5, 2)
    )
    arc = (
        f_len(1, b"CenterCircle")
        + f_len(2, f_float(1, 0.0) + f_float(2, 0.0))
        + f_float(3, 500.0)
        + f_float(4, 0.0)
        + f_float(5, 6.25)
        + f_float(6, 10.0)
        + f_var(7, 1)
    )
    size = (
        f_var(1, 12000)
        + f_var(2, 9000)
        + f_var(3, 1800)
        + f_var(4, 180)
        + f_var(5, 300)
        + f_len(6, line)
        + f_len(7, arc)
        + f_var(8, 1800)
        + f_var(9, 3600)
        + f_var(10, 500)
        + f_var(11, 10)
        + f_var(12, 8000)
        + f_var(13, 155)
        + f_float(14, 21.5)
        + f_float(15, 90.0)
        + f_var(16, 250)
        + f_var(17, 2000)
    )
    calib = f_var(1, 3) + b"".join(f_float(n, float(n)) for n in range(2, 16))
    calib += f_var(16, 1280) + f_var(17, 1024)
    models = f_len(1, f_double(1, -3.5) + f_double(2, -0.3) + f_double(3, 0.64)) + f_len(
        2, f_double(1, 0.75) + f_double(2, 0.95) + f_double(3, 0.5)
    )
    return f_len(1, size) + f_len(2, calib) + f_len(3, models)


def test_geometry_parses_from_hand_built_bytes() -> None:
    packet = wrap_pb2.SSL_WrapperPacket()
    packet.ParseFromString(f_len(2, geometry_bytes()))
    size = packet.geometry.field
    assert (size.field_length, size.field_width, size.goal_width, size.goal_depth) == (
        12000,
        9000,
        1800,
        180,
    )
    assert (size.boundary_width, size.penalty_area_depth, size.penalty_area_width) == (
        300,
        1800,
        3600,
    )
    assert (size.center_circle_radius, size.line_thickness, size.goal_center_to_penalty_mark) == (
        500,
        10,
        8000,
    )
    assert (size.goal_height, size.ball_radius, size.max_robot_radius) == (155, 21.5, 90.0)
    assert (size.boundary_width_goal_line, size.goal_substitution_area_width) == (250, 2000)
    (line,) = size.field_lines
    assert line.name == "TopTouchLine" and line.type == geo_pb2.TopTouchLine
    assert (line.p1.x, line.p1.y, line.p2.x, line.thickness) == (-6000.0, 4500.0, 6000.0, 10.0)
    (arc,) = size.field_arcs
    assert arc.type == geo_pb2.CenterCircle and (arc.radius, arc.a2) == (500.0, 6.25)
    (calib,) = packet.geometry.calib
    assert calib.camera_id == 3 and calib.focal_length == 2.0 and calib.tz == 12.0
    assert calib.derived_camera_world_tz == 15.0
    assert (calib.pixel_image_width, calib.pixel_image_height) == (1280, 1024)
    flat = packet.geometry.models.straight_two_phase
    chip = packet.geometry.models.chip_fixed_loss
    assert (flat.acc_slide, flat.acc_roll, flat.k_switch) == (-3.5, -0.3, 0.64)
    assert (chip.damping_xy_first_hop, chip.damping_xy_other_hops, chip.damping_z) == (
        0.75,
        0.95,
        0.5,
    )
    # and the generated classes write exactly these bytes back
    assert packet.geometry.SerializeToString() == geometry_bytes()


def team_bytes(name: bytes, keeper: int) -> bytes:
    return (
        f_len(1, name)
        + f_var(2, 3)
        + f_var(3, 1)
        + f_len(4, varint(120_000_000) + varint(5_000_000))  # packed
        + f_var(5, 2)
        + f_var(6, 4)
        + f_var(7, 300_000_000)
        + f_var(8, keeper)
        + f_var(9, 7)
        + f_var(10, 1)
        + f_var(12, 1)
        + f_var(13, 11)
    )


def referee_bytes() -> bytes:
    return (
        f_var(1, 1_767_225_600_123_456)
        + f_var(2, 1)
        + f_sint(3, -2_500_000)
        + f_var(4, 9)
        + f_var(5, 17)
        + f_var(6, 1_767_225_599_000_000)
        + f_len(7, team_bytes(b"TIGERs", 5))
        + f_len(8, team_bytes(b"ER-Force", 2))
        + f_len(9, f_float(1, -1500.0) + f_float(2, 250.0))
        + f_var(10, 1)
        + f_var(12, 2)
        + f_var(15, -1)  # int64, negative: ten bytes
        + f_len(18, b"gc-1")
        + f_var(19, 2)
        + f_len(20, b"hello")
    )


def test_referee_parses_from_hand_built_bytes() -> None:
    msg = ref_pb2.Referee()
    msg.ParseFromString(referee_bytes())
    assert msg.packet_timestamp == 1_767_225_600_123_456
    assert msg.stage == ref_pb2.Referee.NORMAL_FIRST_HALF
    assert msg.stage_time_left == -2_500_000
    assert msg.command == ref_pb2.Referee.DIRECT_FREE_BLUE
    assert msg.command_counter == 17
    assert msg.command_timestamp == 1_767_225_599_000_000
    assert msg.yellow.name == "TIGERs" and msg.yellow.goalkeeper == 5
    assert msg.blue.name == "ER-Force" and msg.blue.goalkeeper == 2
    assert list(msg.yellow.yellow_card_times) == [120_000_000, 5_000_000]
    assert (msg.yellow.score, msg.yellow.red_cards, msg.yellow.yellow_cards) == (3, 1, 2)
    assert (msg.yellow.timeouts, msg.yellow.timeout_time, msg.yellow.foul_counter) == (
        4,
        300_000_000,
        7,
    )
    assert msg.yellow.can_place_ball and msg.yellow.max_allowed_bots == 11
    assert (msg.designated_position.x, msg.designated_position.y) == (-1500.0, 250.0)
    assert msg.blue_team_on_positive_half
    assert msg.next_command == ref_pb2.Referee.NORMAL_START
    assert msg.current_action_time_remaining == -1
    assert msg.source_identifier == "gc-1" and msg.status_message == "hello"
    assert msg.match_type == ref_pb2.ELIMINATION_PHASE
    assert msg.SerializeToString() == referee_bytes()


def test_unknown_referee_fields_are_kept_not_fatal() -> None:
    """game_events (16) and proposals (17) are not declared: they parse as unknown fields."""
    extra = f_len(16, f_var(1, 3) + f_len(2, b"x")) + f_len(17, b"\x08\x01")
    msg = ref_pb2.Referee()
    msg.ParseFromString(referee_bytes() + extra)
    assert msg.command_counter == 17
    assert msg.SerializeToString().endswith(extra)


def test_missing_required_field_is_detected() -> None:
    """The runtime parses a frame without its required fields; parse_message refuses it."""
    from ssl_env.league.vision import parse_message

    cut = f_var(1, 5) + f_double(2, 1.0)  # a frame without t_sent and camera_id
    frame = det_pb2.SSL_DetectionFrame()
    frame.ParseFromString(cut)
    assert not frame.IsInitialized()
    assert parse_message(det_pb2.SSL_DetectionFrame, cut) is None
    assert parse_message(det_pb2.SSL_DetectionFrame, frame_bytes()) is not None
    assert parse_message(ref_pb2.Referee, b"\xff\xff\xff") is None

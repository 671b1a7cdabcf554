"""From the league's vision and referee streams to the pipeline's :class:`WorldState`.

:class:`VisionAdapter` takes ``SSL_WrapperPacket`` and ``Referee`` messages (as bytes, from a log
or a socket) and builds the world of our team in the project's frame:

* **Merging cameras.** Each detection frame is one camera's view. Every detection is a
  measurement for the object's filter (:mod:`ssl_env.league.filter`), in capture-time order, so
  a robot seen by two cameras is fused from both; the world is the filters' state extrapolated
  to the latest capture time.
* **Filtering.** One constant-velocity Kalman filter per robot id and colour (position and,
  separately, orientation) and one for the ball (:class:`FilterConfig` has the noise figures).
  Velocities come from the filters. Of several ball detections in a frame the one closest to the
  ball's prediction is used (the most confident while no ball is tracked).
* **Ids.** Rows of ``our_pos`` / ``their_pos`` are the tracked robots sorted by robot id
  (:attr:`VisionAdapter.our_ids` / :attr:`their_ids` give the ids of the last world); a robot not
  seen for ``robot_timeout`` leaves the world.
* **Frame.** Millimetres → metres; when our team defends the +x half (referee
  ``blue_team_on_positive_half``, else :attr:`AdapterConfig.side`) x and y are mirrored (and
  orientations turned by π), so that we attack +x. World times are seconds since the first
  detection frame.
* **Referee.** :class:`~ssl_env.league.referee.GameStateMapper` (mapping table there); our and
  their keeper rows from ``TeamInfo.goalkeeper``.
* **Field.** From the geometry packet (:mod:`ssl_env.league.geometry`); until one arrives, the
  configured fallback field (and ``geometry_missing`` is counted per world).

Bad input never raises; it is skipped and counted in :attr:`VisionAdapter.issues` (names below):
``malformed_packet`` (bytes that do not parse, missing required fields), ``unknown_message_type``,
``out_of_order_frame`` (a camera frame not newer than that camera's last), ``duplicate_robot`` (one
id twice in a frame: the more confident detection is kept), ``robot_without_id``,
``invalid_robot_id``, ``robot_without_orientation`` (position used, orientation predicted),
``invalid_value`` (NaN or infinite coordinates), ``ball_interpolated`` (worlds with the ball
predicted from its filter: missing up to ``ball_coast``), ``ball_missing`` (worlds with the ball
held at its last position: missing longer), ``no_ball`` (frames before any ball was seen: no
world), ``robot_outside_field`` / ``ball_outside_field`` (dropped / clamped to the walls),
``geometry_missing``, ``invalid_geometry``, ``referee_missing``, ``side_unknown`` (worlds built
without the information), ``skipped_tracker`` / ``skipped_index`` (log types 5 and 6).
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
from google.protobuf.message import DecodeError, Message
from numpy.typing import NDArray

from heuristics.ball import BallParams
from heuristics.geometry import Field
from heuristics.world import GameState, WorldState
from ssl_env.league.filter import ConstantVelocityBank, wrap_angle
from ssl_env.league.geometry import ball_params_from_geometry, field_from_geometry
from ssl_env.league.log import REFEREE_TYPES, VISION_TYPES, LogRecord, MessageType
from ssl_env.league.proto import ssl_gc_referee_message_pb2 as ref_pb2
from ssl_env.league.proto import ssl_vision_detection_pb2 as det_pb2
from ssl_env.league.proto import ssl_vision_wrapper_pb2 as wrapper_pb2
from ssl_env.league.referee import GameStateMapper, check_colour

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

MAX_ROBOTS = 16
"""Robot ids 0 … 15 per colour (the league's id range)."""
_MM = 1e-3
_SIDES = ("auto", "negative", "positive")


@dataclass(frozen=True)
class FilterConfig:
    """Noise figures of the Kalman filters (:mod:`ssl_env.league.filter`) and timeouts.

    Attributes:
        robot_position_noise: measurement noise of a robot position [m] (ssl-vision: 1–3 mm).
        robot_acceleration_noise: white acceleration of a robot [m/s²] (robots accelerate at
            about 3 m/s² and brake at 6 m/s²).
        orientation_noise: measurement noise of an orientation [rad].
        angular_acceleration_noise: white angular acceleration [rad/s²].
        ball_position_noise: measurement noise of the ball [m].
        ball_acceleration_noise: white acceleration of the ball [m/s²] (kicks are far larger
            for one frame; the filter follows them within a few frames).
        robot_gate / ball_gate: a measurement this far from the prediction restarts the filter
            [m] (an id that jumped; a ball picked up elsewhere).
        robot_timeout: a robot not seen for this long leaves the world [s].
        ball_coast: a missing ball is predicted this long, then held still [s].
        min_confidence: detections below this confidence are ignored.
    """

    robot_position_noise: float = 0.003
    robot_acceleration_noise: float = 20.0
    orientation_noise: float = 0.02
    angular_acceleration_noise: float = 60.0
    ball_position_noise: float = 0.003
    ball_acceleration_noise: float = 30.0
    robot_gate: float = 0.2
    ball_gate: float = 0.3
    robot_timeout: float = 0.5
    ball_coast: float = 0.2
    min_confidence: float = 0.1

    def __post_init__(self) -> None:
        for key in self.__dataclass_fields__:
            value = getattr(self, key)
            if not (isinstance(value, int | float) and math.isfinite(value)) or value < 0:
                raise ValueError(f"FilterConfig.{key} must be a finite number >= 0, got {value!r}")
        for key in self.__dataclass_fields__:
            if key != "min_confidence" and getattr(self, key) == 0:
                raise ValueError(f"FilterConfig.{key} must be > 0")


@dataclass(frozen=True)
class AdapterConfig:
    """What the adapter needs to know about us and the game.

    Attributes:
        team: our colour, ``"blue"`` or ``"yellow"``.
        side: which half we defend when the referee does not say (``blue_team_on_positive_half``
            absent): ``"negative"`` (−x, no mirroring), ``"positive"`` (+x, mirrored) or
            ``"auto"`` (the referee's, else ``"negative"`` and counted as ``side_unknown``).
        field: the field until a geometry packet arrives (a scenario's field).
        ball_params: the ball model until a geometry packet with ball models arrives.
        use_geometry: take the field and ball models from geometry packets.
        filter: filter noise figures and timeouts.
        release_distance: a restart is taken once the ball moved this far [m].
    """

    team: str = "blue"
    side: str = "auto"
    field: Field = dataclasses.field(default_factory=Field.div_a)
    ball_params: BallParams = dataclasses.field(default_factory=BallParams)
    use_geometry: bool = True
    filter: FilterConfig = dataclasses.field(default_factory=FilterConfig)
    release_distance: float = 0.05

    def __post_init__(self) -> None:
        check_colour(self.team)
        if self.side not in _SIDES:
            raise ValueError(f"side must be one of {_SIDES}, got {self.side!r}")
        if not isinstance(self.field, Field):
            raise ValueError(f"field must be a Field, got {type(self.field).__name__}")
        if not isinstance(self.ball_params, BallParams):
            raise ValueError(f"ball_params must be BallParams, got {self.ball_params!r}")


_OFFSET = {"blue": 0, "yellow": MAX_ROBOTS}
"""Filter slot of robot ``id`` of a colour: ``_OFFSET[colour] + id`` (one bank for both teams:
one set of array operations per frame)."""


_Message = TypeVar("_Message", bound=Message)


def parse_message(cls: type[_Message], payload: bytes) -> _Message | None:
    """``payload`` parsed as ``cls``, or ``None`` when it does not parse or lacks a required
    field (the protobuf runtime parses such bytes without complaint; proto2's ``required`` is
    checked here)."""
    msg = cls()
    try:
        msg.ParseFromString(payload)
    except DecodeError:
        return None
    return msg if msg.IsInitialized() else None


class VisionAdapter:
    """Vision and referee messages in, :class:`WorldState` of our team out (module docstring).

    Args:
        config: our team, side, fallback field and filter figures (default: blue, auto side,
            Division A).
    """

    def __init__(self, config: AdapterConfig | None = None) -> None:
        self.config = AdapterConfig() if config is None else config
        if not isinstance(self.config, AdapterConfig):
            raise ValueError(f"config must be an AdapterConfig, got {type(config).__name__}")
        cfg = self.config.filter
        self.issues: Counter[str] = Counter()
        self.counts: Counter[str] = Counter()
        """What was received: ``vision_packets``, ``detection_frames``, ``geometry_packets``,
        ``referee_messages``, ``worlds``."""
        self.field = self.config.field
        self.ball_params = self.config.ball_params
        self.geometry_received = False
        self.referee = GameStateMapper(self.config.team, self.config.release_distance)
        self._robots_xy = ConstantVelocityBank(
            2 * MAX_ROBOTS,
            2,
            cfg.robot_position_noise,
            cfg.robot_acceleration_noise,
            gate=cfg.robot_gate,
        )
        self._robots_angle = ConstantVelocityBank(
            2 * MAX_ROBOTS,
            1,
            cfg.orientation_noise,
            cfg.angular_acceleration_noise,
            initial_speed_std=10.0,
            angular=True,
        )
        self._ball = ConstantVelocityBank(
            1, 2, cfg.ball_position_noise, cfg.ball_acceleration_noise, gate=cfg.ball_gate
        )
        self._ball_z = 0.0
        self._ball_raw: FloatArray | None = None
        self._camera_time: dict[int, float] = {}
        self.start_time: float | None = None
        """t_capture [s, Unix] of the first detection frame (world time 0)."""
        self.time: float | None = None
        """Latest t_capture [s, Unix]."""
        self.our_ids: IntArray = np.zeros(0, dtype=np.intp)
        self.their_ids: IntArray = np.zeros(0, dtype=np.intp)

    # ------------------------------------------------------------------ input
    def feed(self, record: LogRecord) -> bool:
        """One log record; returns whether it was a new detection frame."""
        kind = record.message_type
        if kind in VISION_TYPES:
            return self.feed_vision(record.payload)
        if kind in REFEREE_TYPES:
            self.feed_referee(record.payload)
            return False
        if kind == MessageType.BLANK:
            return False
        if kind == MessageType.UNKNOWN:
            return self._guess(record.payload)
        if kind == MessageType.SSL_VISION_TRACKER_2020:
            self.issues["skipped_tracker"] += 1
        elif kind == MessageType.INDEX_2021:
            self.issues["skipped_index"] += 1
        else:
            self.issues["unknown_message_type"] += 1
        return False

    def _guess(self, payload: bytes) -> bool:
        """Type 1 records: a ``Referee`` if it parses with all required fields, else a vision
        wrapper if it parses into a detection or geometry, else unknown."""
        msg = parse_message(ref_pb2.Referee, payload)
        if msg is not None:
            self._referee(msg)
            return False
        packet = parse_message(wrapper_pb2.SSL_WrapperPacket, payload)
        if packet is not None and (packet.HasField("detection") or packet.HasField("geometry")):
            return self._wrapper(packet)
        self.issues["unknown_message_type"] += 1
        return False

    def feed_referee(self, payload: bytes) -> None:
        """One serialised ``Referee`` message."""
        msg = parse_message(ref_pb2.Referee, payload)
        if msg is None:
            self.issues["malformed_packet"] += 1
            return
        self._referee(msg)

    def _referee(self, msg: ref_pb2.Referee) -> None:
        self.counts["referee_messages"] += 1
        self.referee.update(msg)

    def feed_vision(self, payload: bytes) -> bool:
        """One serialised ``SSL_WrapperPacket``; returns whether it held a new detection frame."""
        packet = parse_message(wrapper_pb2.SSL_WrapperPacket, payload)
        if packet is None:
            self.issues["malformed_packet"] += 1
            return False
        return self._wrapper(packet)

    def _wrapper(self, packet: wrapper_pb2.SSL_WrapperPacket) -> bool:
        self.counts["vision_packets"] += 1
        if packet.HasField("geometry"):
            self.counts["geometry_packets"] += 1
            if self.config.use_geometry:
                try:
                    self.field = field_from_geometry(packet.geometry.field)
                    self.ball_params = ball_params_from_geometry(
                        packet.geometry, self.config.ball_params
                    )
                    self.geometry_received = True
                except ValueError:
                    self.issues["invalid_geometry"] += 1
        if packet.HasField("detection"):
            return self._detection(packet.detection)
        return False

    def _detection(self, frame: det_pb2.SSL_DetectionFrame) -> bool:
        t = float(frame.t_capture)
        if not math.isfinite(t):
            self.issues["invalid_value"] += 1
            return False
        camera = int(frame.camera_id)
        last = self._camera_time.get(camera)
        if last is not None and t <= last:
            self.issues["out_of_order_frame"] += 1
            return False
        self._camera_time[camera] = t
        self.counts["detection_frames"] += 1
        if self.start_time is None:
            self.start_time = t
        self.time = t if self.time is None else max(self.time, t)
        cfg = self.config.filter
        slots: list[int] = []
        xy: list[tuple[float, float]] = []
        angle_slots: list[int] = []
        angles: list[float] = []
        for colour, robots in (("yellow", frame.robots_yellow), ("blue", frame.robots_blue)):
            offset = _OFFSET[colour]
            for rid, r in self._robots(robots, cfg.min_confidence).items():
                slots.append(offset + rid)
                xy.append((r.x * _MM, r.y * _MM))
                if r.HasField("orientation") and math.isfinite(r.orientation):
                    angle_slots.append(offset + rid)
                    angles.append(r.orientation)
                else:
                    self.issues["robot_without_orientation"] += 1
        if slots:
            self._robots_xy.update(np.array(slots, dtype=np.intp), t, np.array(xy))
        if angle_slots:
            self._robots_angle.update(
                np.array(angle_slots, dtype=np.intp), t, np.array(angles)[:, None]
            )
        self._balls(frame.balls, t, cfg.min_confidence)
        return True

    def _robots(self, robots: Any, min_confidence: float) -> dict[int, Any]:
        """The usable detections of one colour by robot id (the most confident of duplicates)."""
        best: dict[int, Any] = {}
        for r in robots:
            if not r.HasField("robot_id"):
                self.issues["robot_without_id"] += 1
                continue
            rid = int(r.robot_id)
            if rid >= MAX_ROBOTS:
                self.issues["invalid_robot_id"] += 1
                continue
            if not (math.isfinite(r.x) and math.isfinite(r.y) and math.isfinite(r.confidence)):
                self.issues["invalid_value"] += 1
                continue
            if r.confidence < min_confidence:
                continue
            if rid in best:
                self.issues["duplicate_robot"] += 1
                if r.confidence <= best[rid].confidence:
                    continue
            best[rid] = r
        return best

    def _balls(self, balls: Any, t: float, min_confidence: float) -> None:
        candidates = []
        for b in balls:
            if not (math.isfinite(b.x) and math.isfinite(b.y) and math.isfinite(b.confidence)):
                self.issues["invalid_value"] += 1
                continue
            if b.confidence >= min_confidence:
                candidates.append(b)
        if not candidates:
            return
        slot = np.zeros(1, dtype=np.intp)
        if self._ball.alive[0]:
            pred, _, _ = self._ball.predict(slot, t)
            d = [math.hypot(b.x * _MM - pred[0, 0], b.y * _MM - pred[0, 1]) for b in candidates]
            chosen = candidates[int(np.argmin(d))]
        else:
            chosen = max(candidates, key=lambda b: b.confidence)
        self._ball_raw = np.array([chosen.x * _MM, chosen.y * _MM])
        self._ball.update(slot, t, self._ball_raw[None])
        z = chosen.z * _MM if chosen.HasField("z") and math.isfinite(chosen.z) else 0.0
        self._ball_z = max(z, 0.0)

    # ------------------------------------------------------------------ output
    def defends_positive_half(self) -> bool:
        """Whether our team defends +x now (the referee's word, else the configured side)."""
        blue_pos = self.referee.blue_on_positive_half
        if blue_pos is None:
            return self.config.side == "positive"
        return blue_pos if self.config.team == "blue" else not blue_pos

    def world(self) -> WorldState | None:
        """The world of our team at the latest capture time (``None`` before the first ball)."""
        if self.time is None or self.start_time is None:
            return None
        t = self.time
        cfg = self.config.filter
        slot = np.zeros(1, dtype=np.intp)
        if not self._ball.alive[0]:
            self.issues["no_ball"] += 1
            return None
        self.counts["worlds"] += 1
        if not self.geometry_received:
            self.issues["geometry_missing"] += 1
        if not self.referee.received:
            self.issues["referee_missing"] += 1
        if self.referee.blue_on_positive_half is None and self.config.side == "auto":
            self.issues["side_unknown"] += 1
        field_ = self.field
        missing_for = t - float(self._ball.time[0])
        if missing_for <= cfg.ball_coast:
            bp, bv, _ = self._ball.predict(slot, t)
            ball_pos, ball_vel = bp[0], bv[0]
            if missing_for > 0:
                self.issues["ball_interpolated"] += 1
        else:
            bp, _, _ = self._ball.predict(slot, float(self._ball.time[0]) + cfg.ball_coast)
            ball_pos, ball_vel = bp[0], np.zeros(2)
            self.issues["ball_missing"] += 1
        walls = field_.rect_with_boundary
        clamped = np.clip(ball_pos, [walls.x_min, walls.y_min], [walls.x_max, walls.y_max])
        if not np.array_equal(clamped, ball_pos):
            self.issues["ball_outside_field"] += 1
            ball_pos = clamped
        # the restart rule looks at the measured ball: the filter lags behind a placed ball
        game_state = (
            self.referee.state(self._ball_raw) if self.referee.received else GameState.RUNNING
        )
        ours = self.config.team
        theirs = "yellow" if ours == "blue" else "blue"
        timeout = cfg.robot_timeout
        self._robots_xy.drop_stale(t, timeout)
        self._robots_angle.drop_stale(t, timeout)
        our = self._team_state(_OFFSET[ours], t, field_)
        their = self._team_state(_OFFSET[theirs], t, field_)
        self.our_ids, self.their_ids = our[0], their[0]
        sign = -1.0 if self.defends_positive_half() else 1.0
        turn = math.pi if sign < 0 else 0.0
        return WorldState(
            field=field_,
            ball_pos=sign * ball_pos,
            ball_vel=sign * ball_vel,
            our_pos=sign * our[1],
            our_vel=sign * our[2],
            their_pos=sign * their[1],
            their_vel=sign * their[2],
            our_orientation=_turned(our[3], turn),
            their_orientation=_turned(their[3], turn),
            our_keeper=_row(our[0], self.referee.our_keeper_id()),
            their_keeper=_row(their[0], self.referee.their_keeper_id()),
            game_state=game_state,
            ball_z=self._ball_z if missing_for <= cfg.ball_coast else 0.0,
            time=t - self.start_time,
            our_angular_vel=our[4],
            their_angular_vel=their[4],
        )

    def _team_state(
        self, offset: int, t: float, field_: Field
    ) -> tuple[IntArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """(ids, pos (n, 2), vel (n, 2), orientation (n,), angular velocity (n,)) at ``t`` of
        the colour whose slots start at ``offset``."""
        slots = offset + np.flatnonzero(self._robots_xy.alive[offset : offset + MAX_ROBOTS])
        pos, vel, _ = self._robots_xy.predict(slots, t)
        if slots.size:
            inside = field_.is_inside_walls(pos, margin=0.04)
            if not np.all(inside):
                self.issues["robot_outside_field"] += int(np.count_nonzero(~inside))
                slots, pos, vel = slots[inside], pos[inside], vel[inside]
        angle = np.zeros(slots.size)
        omega = np.zeros(slots.size)
        known = self._robots_angle.alive[slots]
        if np.any(known):
            a, w, _ = self._robots_angle.predict(slots[known], t)
            angle[known], omega[known] = a[:, 0], w[:, 0]
        return slots - offset, pos, vel, angle, omega


def _turned(angle: FloatArray, turn: float) -> FloatArray:
    return angle if turn == 0.0 else wrap_angle(angle + turn)


def _row(ids: IntArray, robot_id: int | None) -> int | None:
    if robot_id is None:
        return None
    rows = np.flatnonzero(ids == robot_id)
    return int(rows[0]) if rows.size else None


__all__ = ["MAX_ROBOTS", "AdapterConfig", "FilterConfig", "VisionAdapter", "parse_message"]

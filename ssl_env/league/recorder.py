"""Record an env episode as a league log (:func:`record_log`, re-exported by
:mod:`ssl_env.render`).

Per physics frame (60 Hz) one ``SSL_WrapperPacket`` with the detection of one camera (id 0): the
ball (with its height) and every robot with id = its index, orientation and confidence 1; a
geometry packet (the env's field and ball model) on the first frame and then every second; a
``Referee`` message whenever the env's game state changes and otherwise ten times a second.

Coordinates: the simulation's field frame in millimetres; blue attacks +x, so
``blue_team_on_positive_half`` is false. The env has no preparation phase before a restart, so
its game states are recorded as the commands that set them at once: STOP, FORCE_START (running),
PREPARE_KICKOFF_x and DIRECT_FREE_x (:func:`~ssl_env.league.referee.command_for`); a repeated
restart of the same kind gets a new ``command_counter``. Timestamps start at ``start_time``
[s, Unix] (a fixed default, so the same seed gives the same bytes).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from heuristics.ball import BallParams
from ssl_env.league.geometry import geometry_from_field
from ssl_env.league.log import LogWriter, MessageType
from ssl_env.league.proto import ssl_vision_wrapper_pb2 as wrapper_pb2
from ssl_env.league.referee import command_for, referee_message
from ssl_env.physics import Simulation
from ssl_env.render import play_episode
from ssl_env.rules import Referee

DEFAULT_START_TIME = 1_767_225_600.0
"""2026-01-01 00:00:00 UTC [s, Unix]: the first timestamp of a recorded log."""
NO_KEEPER_ID = 15
"""Keeper id sent for a team without keeper (``TeamInfo.goalkeeper`` is required)."""

Policy = Callable[[str, Any, dict[str, Any]], int]


@dataclass(frozen=True)
class RecordedLog:
    """What :func:`record_log` wrote: the file, physics frames, log records, steps."""

    path: Path
    frames: int
    records: int
    steps: int


class LogRecorder:
    """A frame listener (``env.frame_listeners``) writing league log records.

    Args:
        writer: the open log.
        ball: ball model sent in the geometry's ball models (default: the simulation's).
        start_time: timestamp of simulation time 0 [s, Unix].
        vision_noise: standard deviation of Gaussian noise on the sent positions [m] (0: exact).
        rng: generator of that noise (required when ``vision_noise > 0``).
    """

    def __init__(
        self,
        writer: LogWriter,
        ball: BallParams | None = None,
        start_time: float = DEFAULT_START_TIME,
        vision_noise: float = 0.0,
        rng: np.random.Generator | None = None,
    ) -> None:
        if vision_noise < 0 or (vision_noise > 0 and rng is None):
            raise ValueError("vision_noise must be >= 0 and needs rng when > 0")
        self.writer = writer
        self.ball = ball
        self.start_time = float(start_time)
        self.vision_noise = float(vision_noise)
        self.rng = rng
        self.frames = 0
        self._command: int | None = None
        self._counter = 0
        self._command_time = 0.0
        self._last_ball: tuple[float, float] | None = None

    def __call__(self, sim: Simulation, referee: Referee) -> None:
        t = self.start_time + float(sim.time)
        stamp = round(t * 1e9)
        if self.frames % 60 == 0:
            packet = wrapper_pb2.SSL_WrapperPacket()
            ball = sim.config.ball if self.ball is None else self.ball
            packet.geometry.CopyFrom(geometry_from_field(referee.field, ball))
            packet.source = wrapper_pb2.SSL_SOURCE_OTHER
            self.writer.write(stamp, MessageType.SSL_VISION_2014, packet.SerializeToString())
        self._referee(sim, referee, t, stamp)
        self.writer.write(stamp, MessageType.SSL_VISION_2014, self._detection(sim, t))
        self.frames += 1

    def _referee(self, sim: Simulation, referee: Referee, t: float, stamp: int) -> None:
        state = referee.game_state("blue")
        command = command_for(state, "blue")
        ball = (float(sim.ball_pos[0]), float(sim.ball_pos[1]))
        # a restart repeated at once (the referee placed the ball elsewhere) is a new command
        jumped = self._last_ball is not None and (
            np.hypot(ball[0] - self._last_ball[0], ball[1] - self._last_ball[1]) > 0.3
        )
        self._last_ball = ball
        if command != self._command or (state.is_standard_situation and jumped):
            self._command, self._counter, self._command_time = command, self._counter + 1, t
        elif self.frames % 6 != 0:
            return
        keepers = {k: (NO_KEEPER_ID if v is None else v) for k, v in referee.keepers.items()}
        msg = referee_message(
            t,
            command,
            self._counter,
            self._command_time,
            blue_keeper=keepers["blue"],
            yellow_keeper=keepers["yellow"],
            blue_on_positive_half=False,
        )
        self.writer.write(stamp, MessageType.SSL_REFBOX_2013, msg.SerializeToString())

    def _detection(self, sim: Simulation, t: float) -> bytes:
        packet = wrapper_pb2.SSL_WrapperPacket()
        packet.source = wrapper_pb2.SSL_SOURCE_OTHER
        det = packet.detection
        det.frame_number = self.frames
        det.t_capture = t
        det.t_sent = t
        det.camera_id = 0
        ball = sim.ball_pos3 * 1000.0
        ball[:2] += self._noise(2)
        b = det.balls.add()
        b.confidence = 1.0
        b.x, b.y, b.z = float(ball[0]), float(ball[1]), float(max(ball[2], 0.0))
        b.pixel_x, b.pixel_y = 0.0, 0.0
        for colour, robots in (("yellow", det.robots_yellow), ("blue", det.robots_blue)):
            pos = sim.robot_pos(colour) * 1000.0
            pos = pos + self._noise(pos.size).reshape(pos.shape)
            orientation = sim.robot_orientation(colour)
            for i in range(pos.shape[0]):
                r = robots.add()
                r.confidence = 1.0
                r.robot_id = i
                r.x, r.y = float(pos[i, 0]), float(pos[i, 1])
                r.orientation = float(orientation[i])
                r.pixel_x, r.pixel_y = 0.0, 0.0
        return packet.SerializeToString()

    def _noise(self, n: int) -> np.ndarray[Any, np.dtype[np.float64]]:
        if self.vision_noise == 0.0 or self.rng is None:
            return np.zeros(n)
        return self.rng.normal(0.0, self.vision_noise * 1000.0, n)


def record_log(
    env: Any,
    policy: Policy | None,
    path: str | Path,
    *,
    seed: int | None = None,
    max_steps: int = 200,
    start_time: float = DEFAULT_START_TIME,
    vision_noise: float = 0.0,
    rng: np.random.Generator | None = None,
) -> RecordedLog:
    """Play one episode of a parallel env and write it as a league log (module docstring).

    Args:
        env: an :class:`~ssl_env.env.SslParallelEnv` (any render mode).
        policy: ``(agent, observation, info) -> action``; ``None`` plays ``heuristic_action``.
        path: ``.log`` or ``.log.gz`` output.
        seed: reset seed.
        max_steps: decision steps at most.
        start_time: timestamp of the episode start [s, Unix].
        vision_noise / rng: optional Gaussian noise on the recorded positions [m].
    """
    if not hasattr(env, "frame_listeners"):
        raise ValueError("record_log needs an ssl_env parallel env (with frame_listeners)")
    steps = 0
    with LogWriter(path) as writer:
        recorder = LogRecorder(writer, None, start_time, vision_noise, rng)
        env.frame_listeners.append(recorder)
        try:
            steps = play_episode(env, policy, seed=seed, max_steps=max_steps)
        finally:
            env.frame_listeners.remove(recorder)
        records = writer.records
    return RecordedLog(Path(path), recorder.frames, records, steps)


__all__ = ["DEFAULT_START_TIME", "LogRecorder", "RecordedLog", "record_log"]

"""Generated league logs: a plausible game without a simulator, for tests and benchmarks.

Robots drive towards random targets (bang-free: a first-order approach at up to 2 m/s); the ball
sits at a holder's dribbler for 0.5–2 s and is then passed to a random robot of either team,
rolling straight at 3–5 m/s with a constant 0.5 m/s² deceleration until it is within 0.15 m of
the receiver (who holds it next) or stops (the nearest robot takes it). The referee runs a
kick-off (PREPARE_KICKOFF_BLUE, NORMAL_START) and then, every 30 s, STOP for 2 s and a direct
free kick for alternating teams. All randomness from the ``seed``.

:class:`Faults` injects the bad input of issue 17 §4 at known places, so that tests can check
that each is counted: malformed packets, unknown record types, frames out of order, duplicate
robots, robots without orientation, a ball missing for seconds, no geometry, a cut last record.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from heuristics.geometry import Field
from ssl_env.league.geometry import geometry_from_field
from ssl_env.league.log import LogWriter, MessageType
from ssl_env.league.proto import ssl_gc_referee_message_pb2 as ref_pb2
from ssl_env.league.proto import ssl_vision_wrapper_pb2 as wrapper_pb2
from ssl_env.league.recorder import DEFAULT_START_TIME
from ssl_env.league.referee import referee_message

_R = ref_pb2.Referee
FPS = 60.0


@dataclass(frozen=True)
class Faults:
    """Bad input to inject (counts; 0 = none).

    Attributes:
        malformed_packets: vision records with garbage bytes.
        unknown_types: records of message type 99.
        out_of_order_frames: detection frames repeated with an older capture time.
        duplicate_robots: frames where blue robot 1 is reported twice.
        robots_without_orientation: frames where every robot lacks its orientation.
        ball_missing_seconds: seconds without a ball detection, starting at 3 s.
        no_geometry: never send a geometry packet.
        truncated_end: cut the last record in half.
    """

    malformed_packets: int = 0
    unknown_types: int = 0
    out_of_order_frames: int = 0
    duplicate_robots: int = 0
    robots_without_orientation: int = 0
    ball_missing_seconds: float = 0.0
    no_geometry: bool = False
    truncated_end: bool = False


def write_synthetic_log(
    path: str | Path,
    seconds: float,
    seed: int = 0,
    n_per_team: int = 11,
    field: Field | None = None,
    faults: Faults | None = None,
) -> int:
    """Write a generated game of ``seconds`` at 60 Hz to ``path``; returns the detection frames.

    Args:
        path: ``.log`` or ``.log.gz``.
        seconds: game length [s].
        seed: seed of the generator.
        n_per_team: robots per team (ids 0 … n − 1; id 0 is the keeper).
        field: the field (default Division A).
        faults: bad input to inject (default none).
    """
    if seconds <= 0:
        raise ValueError(f"seconds must be > 0, got {seconds!r}")
    if not 1 <= n_per_team <= 16:
        raise ValueError(f"n_per_team must be in 1 … 16, got {n_per_team!r}")
    fld = Field.div_a() if field is None else field
    flt = Faults() if faults is None else faults
    rng = np.random.default_rng(seed)
    n = n_per_team
    hl, hw = fld.length / 2 - 0.3, fld.width / 2 - 0.3
    # blue (team 0) defends -x, yellow (team 1) +x
    pos = np.zeros((2, n, 2))
    for team, sign in ((0, -1.0), (1, 1.0)):
        pos[team, :, 0] = sign * rng.uniform(0.3, hl, n)
        pos[team, :, 1] = rng.uniform(-hw, hw, n)
        pos[team, 0] = (sign * (fld.length / 2 - 0.3), 0.0)
    target = pos.copy()
    heading = np.zeros((2, n))
    ball = np.zeros(2)
    ball_vel = np.zeros(2)
    holder: tuple[int, int] | None = (0, 1)
    pos[0, 1] = (-0.2, 0.0)
    hold_until = 1.0
    receiver: tuple[int, int] | None = None
    frames = round(seconds * FPS)
    counter = 0
    command = _R.PREPARE_KICKOFF_BLUE
    command_time = DEFAULT_START_TIME
    free_team = 0
    fault_frames = _fault_frames(frames, flt, rng)
    with LogWriter(path) as writer:
        for f in range(frames):
            t_rel = f / FPS
            t = DEFAULT_START_TIME + t_rel
            stamp = round(t * 1e9)
            # referee script
            new_command = command
            if f == 30:
                new_command = _R.NORMAL_START
            elif f > 0 and f % 1800 == 0:
                new_command = _R.STOP
            elif f > 120 and f % 1800 == 120:
                new_command = _R.DIRECT_FREE_BLUE if free_team == 0 else _R.DIRECT_FREE_YELLOW
                free_team = 1 - free_team
            if new_command != command or f == 0:
                command, counter, command_time = new_command, counter + 1, t
            if f % 6 == 0 or command_time == t:
                msg = referee_message(
                    t, command, counter, command_time, blue_keeper=0, yellow_keeper=0
                )
                writer.write(stamp, MessageType.SSL_REFBOX_2013, msg.SerializeToString())
            if f % 60 == 0 and not flt.no_geometry:
                geo = wrapper_pb2.SSL_WrapperPacket()
                geo.geometry.CopyFrom(geometry_from_field(fld))
                writer.write(stamp, MessageType.SSL_VISION_2014, geo.SerializeToString())
            # robots: first-order approach to random targets, new targets now and then
            change = rng.random((2, n)) < 1.0 / (3.0 * FPS)
            target[change] = np.column_stack(
                (rng.uniform(-hl, hl, int(change.sum())), rng.uniform(-hw, hw, int(change.sum())))
            )
            step = target - pos
            dist = np.linalg.norm(step, axis=2, keepdims=True)
            speed = np.minimum(2.0, 1.5 * dist)
            pos += np.where(dist > 1e-9, step / np.maximum(dist, 1e-9) * speed / FPS, 0.0)
            heading += 0.02 * rng.standard_normal((2, n))
            # ball: held, passed, received
            if holder is not None:
                team, i = holder
                h = heading[team, i]
                ball = pos[team, i] + 0.09 * np.array([math.cos(h), math.sin(h)])
                if t_rel >= hold_until:
                    receiver = (int(rng.integers(2)), int(rng.integers(n)))
                    if receiver == holder:
                        receiver = (team, (i + 1) % n)
                    d = pos[receiver] - ball
                    ball_vel = d / max(float(np.linalg.norm(d)), 1e-9) * rng.uniform(3.0, 5.0)
                    holder = None
            else:
                speed_b = float(np.linalg.norm(ball_vel))
                new_speed = max(speed_b - 0.5 / FPS, 0.0)
                ball_vel = ball_vel * (new_speed / speed_b if speed_b > 0 else 0.0)
                ball = np.clip(ball + ball_vel / FPS, [-hl, -hw], [hl, hw])
                if receiver is not None and np.linalg.norm(pos[receiver] - ball) < 0.15:
                    holder, receiver = receiver, None
                elif new_speed == 0.0:
                    d = np.linalg.norm(pos - ball, axis=2)
                    nearest = np.unravel_index(int(np.argmin(d)), d.shape)
                    holder, receiver = (int(nearest[0]), int(nearest[1])), None
                if holder is not None:
                    hold_until = t_rel + rng.uniform(0.5, 2.0)
            heading_out = (heading + math.pi) % (2 * math.pi) - math.pi
            ball_seen = not (
                flt.ball_missing_seconds > 0 and 3.0 <= t_rel < 3.0 + flt.ball_missing_seconds
            )
            packet = _detection(f, t, pos, heading_out, ball if ball_seen else None)
            kinds = fault_frames.get(f, ())
            if "duplicate" in kinds:
                extra = packet.detection.robots_blue.add()
                extra.CopyFrom(packet.detection.robots_blue[1])
                extra.confidence = 0.5
            if "no_orientation" in kinds:
                for r in (*packet.detection.robots_blue, *packet.detection.robots_yellow):
                    r.ClearField("orientation")
            writer.write(stamp, MessageType.SSL_VISION_2014, packet.SerializeToString())
            if "out_of_order" in kinds:
                old = _detection(f, t - 0.5 / FPS, pos, heading_out, ball)
                writer.write(stamp, MessageType.SSL_VISION_2014, old.SerializeToString())
            if "malformed" in kinds:
                writer.write(stamp, MessageType.SSL_VISION_2014, b"\x0a\x05\x08\x01\xff\xff")
            if "unknown" in kinds:
                writer.write(stamp, 99, b"\x01\x02\x03")
        if flt.truncated_end:
            writer.write(round(DEFAULT_START_TIME * 1e9), MessageType.SSL_VISION_2014, bytes(64))
    if flt.truncated_end:
        p = Path(path)
        if p.name.endswith(".gz"):
            raise ValueError("truncated_end needs a plain .log (cutting a gzip stream differs)")
        with p.open("r+b") as fh:
            fh.truncate(p.stat().st_size - 40)
    return frames


def _fault_frames(frames: int, faults: Faults, rng: np.random.Generator) -> dict[int, list[str]]:
    """Distinct frames (after the first second) for each counted fault."""
    out: dict[int, list[str]] = {}
    for kind, count in (
        ("malformed", faults.malformed_packets),
        ("unknown", faults.unknown_types),
        ("out_of_order", faults.out_of_order_frames),
        ("duplicate", faults.duplicate_robots),
        ("no_orientation", faults.robots_without_orientation),
    ):
        if count > max(frames - 60, 0):
            raise ValueError(f"{kind}: {count} faults do not fit in {frames} frames")
        for f in rng.choice(np.arange(60, frames), size=count, replace=False):
            out.setdefault(int(f), []).append(kind)
    return out


def _detection(
    frame: int,
    t: float,
    pos: np.ndarray,
    heading: np.ndarray,
    ball: np.ndarray | None,
) -> wrapper_pb2.SSL_WrapperPacket:
    packet = wrapper_pb2.SSL_WrapperPacket()
    det = packet.detection
    det.frame_number, det.t_capture, det.t_sent, det.camera_id = frame, t, t, 0
    if ball is not None:
        b = det.balls.add()
        b.confidence, b.x, b.y, b.pixel_x, b.pixel_y = 0.9, ball[0] * 1e3, ball[1] * 1e3, 0.0, 0.0
    for team, robots in ((0, det.robots_blue), (1, det.robots_yellow)):
        for i in range(pos.shape[1]):
            r = robots.add()
            r.confidence, r.robot_id = 0.9, i
            r.x, r.y = pos[team, i, 0] * 1e3, pos[team, i, 1] * 1e3
            r.orientation = heading[team, i]
            r.pixel_x, r.pixel_y = 0.0, 0.0
    return packet


__all__ = ["FPS", "Faults", "write_synthetic_log"]

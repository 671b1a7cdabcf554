"""Pass tracking: kick detection, matching to plans, success and failure reasons, statistics."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.geometry import BALL_RADIUS, Field
from heuristics.passes import KickType, Pass, ReceiveMode
from heuristics.tracking import (
    PassOutcome,
    PassStatistics,
    PassTracker,
    TrackedPass,
    TrackingConfig,
)
from heuristics.world import WorldState

DT = 1 / 60
FIELD = Field.div_a()
PARAMS = BallParams()
FRONT = 0.0715


def straight_pass(target: tuple[float, float], speed: float, receiver: int = 1) -> Pass:
    src = np.array([0.0, 0.0])
    tgt = np.array(target)
    u = (tgt - src) / np.linalg.norm(tgt - src)
    traj = FlatBallTrajectory.from_kick(src, u * speed, PARAMS)
    duration = float(traj.time_by_dist(np.linalg.norm(tgt - src)))
    return Pass(
        source=(0.0, 0.0),
        target=target,
        kick=KickType.STRAIGHT,
        duration=duration,
        kick_speed=speed,
        receiving_speed=float(traj.abs_vel_by_dist(np.linalg.norm(tgt - src))),
        shooter=0,
        receiver=receiver,
        receive_mode=ReceiveMode.RECEIVE,
        preparation_time=0.0,
        kick_vel=(float(u[0] * speed), float(u[1] * speed), 0.0),
    )


def chip_pass(target: tuple[float, float], speed: float, receiver: int = 1) -> Pass:
    tgt = np.array(target)
    u = tgt / np.linalg.norm(tgt)
    vel3 = np.array([u[0] * speed / np.sqrt(2), u[1] * speed / np.sqrt(2), speed / np.sqrt(2)])
    traj = ChipBallTrajectory.from_kick(np.zeros(2), vel3, PARAMS)
    d = float(np.linalg.norm(tgt))
    return Pass(
        source=(0.0, 0.0),
        target=target,
        kick=KickType.CHIP,
        duration=float(traj.time_by_dist(d)),
        kick_speed=speed,
        receiving_speed=float(traj.abs_vel_by_dist(d)),
        shooter=0,
        receiver=receiver,
        receive_mode=ReceiveMode.RECEIVE,
        preparation_time=0.0,
        kick_vel=(float(vel3[0]), float(vel3[1]), float(vel3[2])),
    )


class Scene:
    """Frames of a crafted episode: shooter 0 at the origin, receivers 1 and 2, one opponent."""

    def __init__(self, receivers: list[tuple[float, float]], opponent: tuple[float, float]):
        self.our = np.array([[-FRONT - BALL_RADIUS, 0.0], *receivers])
        self.ori = np.zeros(len(self.our))
        self.their = np.array([opponent])
        self.frames: list[WorldState] = []

    def face(self, robot: int, point: tuple[float, float]) -> None:
        d = np.array(point) - self.our[robot]
        self.ori[robot] = np.arctan2(d[1], d[0])

    def frame(self, t: float, ball: np.ndarray, vel: np.ndarray, z: float = 0.0) -> WorldState:
        return WorldState(
            field=FIELD,
            ball_pos=ball,
            ball_vel=vel,
            our_pos=self.our.copy(),
            our_vel=None,
            their_pos=self.their.copy(),
            their_vel=None,
            our_orientation=self.ori.copy(),
            our_keeper=None,
            their_keeper=None,
            ball_z=z,
            time=t,
        )


def run_episode(
    scene: Scene,
    plans: Callable[[float], Pass | None],
    ball: Callable[[float], tuple[np.ndarray, np.ndarray, float]],
    t_end: float,
    tracker: PassTracker | None = None,
) -> list[TrackedPass]:
    tracker = tracker or PassTracker(FIELD)
    out: list[TrackedPass] = []
    for k in range(int(t_end / DT)):
        t = k * DT
        pos, vel, z = ball(t)
        out += tracker.update(scene.frame(t, pos, vel, z), plans(t))
    return out


def kicked_ball(
    p: Pass, t_kick: float, stop_at: tuple[float, float] | None = None
) -> Callable[[float], tuple[np.ndarray, np.ndarray, float]]:
    """Ball at rest at the origin until ``t_kick``, then on the plan's model trajectory; it stops
    (is captured) once it comes within 1 cm of ``stop_at``."""
    src = np.array(p.source)
    if p.kick is KickType.CHIP:
        chip = ChipBallTrajectory.from_kick(src, np.array(p.kick_vel), PARAMS)
    else:
        flat = FlatBallTrajectory.from_kick(src, np.array(p.kick_vel[:2]), PARAMS)
    captured: list[np.ndarray] = []

    def ball(t: float) -> tuple[np.ndarray, np.ndarray, float]:
        if t < t_kick:
            return src.copy(), np.zeros(2), 0.0
        if captured:
            return captured[0].copy(), np.zeros(2), 0.0
        tau = np.array(t - t_kick)
        if p.kick is KickType.CHIP:
            pos3, vel3 = chip.pos_at(tau), chip.vel_at(tau)
            pos, vel, z = pos3[:2], vel3[:2], float(pos3[2])
        else:
            pos, vel, z = flat.pos_at(tau), flat.vel_at(tau), 0.0
        at_wall = abs(pos[0]) > FIELD.half_length + 0.2 or abs(pos[1]) > FIELD.half_width + 0.2
        near = stop_at is not None and np.linalg.norm(pos - np.array(stop_at)) < 0.03
        if at_wall or (near and z < 0.05):
            captured.append(pos)
            return pos.copy(), np.zeros(2), 0.0
        return pos, vel, z

    return ball


def receiver_behind(target: tuple[float, float]) -> tuple[float, float]:
    """Receiver centre so that its dribbler is at ``target`` facing the origin."""
    t = np.array(target)
    u = t / np.linalg.norm(t)
    c = t + u * (FRONT + BALL_RADIUS)
    return (float(c[0]), float(c[1]))


def test_straight_pass_is_matched_and_succeeds() -> None:
    p = straight_pass((3.0, 0.0), 4.0)
    other = straight_pass((3.0, 1.0), 4.0, receiver=2)
    scene = Scene([receiver_behind(p.target), receiver_behind(other.target)], (0.0, -3.0))
    scene.face(1, (0.0, 0.0))
    scene.face(2, (0.0, 0.0))
    # The plan alternates between the two receivers before the kick; the kick goes to +x.
    plans = lambda t: (p if int(t / DT) % 2 else other) if t < 0.5 else None  # noqa: E731
    stats = PassStatistics()
    tracker = PassTracker(FIELD, statistics=stats)
    done = run_episode(scene, plans, kicked_ball(p, 0.5, stop_at=p.target), 2.5, tracker)
    assert len(done) == 1
    assert done[0].pass_ == p
    assert done[0].outcome is PassOutcome.SUCCESS, done[0]
    assert done[0].kick_time == pytest.approx(0.5, abs=2 * DT)
    assert stats.n_passes == 1 and stats.n_successful == 1
    assert stats.zone_total.sum() == 1


def test_chip_and_straight_to_the_same_target_are_told_apart() -> None:
    target = (3.0, 0.0)
    straight = straight_pass(target, 4.1)
    chip = chip_pass(target, 4.15)
    scene = Scene([receiver_behind(target)], (0.0, -3.0))
    scene.face(1, (0.0, 0.0))
    for played, alt in ((chip, straight), (straight, chip)):
        plans = lambda t, a=played, b=alt: (a if int(t / DT) % 2 else b) if t < 0.5 else None  # noqa: E731
        done = run_episode(scene, plans, kicked_ball(played, 0.5, stop_at=target), 6.0)
        assert len(done) == 1
        assert done[0].pass_.kick is played.kick


def test_last_moment_target_switch_is_followed() -> None:
    """The plan switches from receiver 2 to receiver 1 in the last frames before the kick."""
    p1 = straight_pass((3.0, 0.5), 4.0, receiver=1)
    p2 = straight_pass((3.0, -0.6), 4.0, receiver=2)
    scene = Scene([receiver_behind(p1.target), receiver_behind(p2.target)], (0.0, -3.0))
    scene.face(1, (0.0, 0.0))
    scene.face(2, (0.0, 0.0))
    plans = lambda t: (p2 if t < 0.45 else p1) if t < 0.5 else None  # noqa: E731
    done = run_episode(scene, plans, kicked_ball(p1, 0.5, stop_at=p1.target), 2.5)
    assert len(done) == 1 and done[0].pass_ == p1
    assert done[0].success


def test_redirect_ends_the_first_pass_at_the_redirecting_receiver() -> None:
    p = straight_pass((3.0, 0.0), 4.0)
    p = Pass(**{**p.__dict__, "receive_mode": ReceiveMode.REDIRECT})
    scene = Scene([receiver_behind(p.target)], (0.0, -3.0))
    scene.face(1, (0.0, 0.0))
    flat = FlatBallTrajectory.from_kick(np.zeros(2), np.array(p.kick_vel[:2]), PARAMS)
    t_arrive = 0.5 + p.duration

    def ball(t: float) -> tuple[np.ndarray, np.ndarray, float]:
        if t < 0.5:
            return np.zeros(2), np.zeros(2), 0.0
        if t < t_arrive:
            return flat.pos_at(np.array(t - 0.5)), flat.vel_at(np.array(t - 0.5)), 0.0
        # one-touch redirect towards +y at 4 m/s from the target
        tau = t - t_arrive
        return np.array([3.0, 4.0 * tau]), np.array([0.0, 4.0]), 0.0

    plans = lambda t: p if t < 0.5 else None  # noqa: E731
    done = run_episode(scene, plans, ball, t_arrive + 0.3)
    assert len(done) == 1
    assert done[0].outcome is PassOutcome.SUCCESS


def test_interception_is_a_failure() -> None:
    p = straight_pass((3.0, 0.0), 4.0)
    scene = Scene([receiver_behind(p.target)], (1.5, 0.05))  # opponent on the line
    scene.face(1, (0.0, 0.0))
    plans = lambda t: p if t < 0.5 else None  # noqa: E731
    done = run_episode(scene, plans, kicked_ball(p, 0.5, stop_at=(1.41, 0.0)), 2.5)
    assert len(done) == 1 and done[0].outcome is PassOutcome.INTERCEPTED


def test_wrong_receiver_and_out_and_too_late() -> None:
    p = straight_pass((3.0, 0.0), 4.0)
    # another own robot stands on the line at x = 2
    scene = Scene([receiver_behind(p.target), (2.0 + FRONT + BALL_RADIUS, 0.0)], (0.0, -3.0))
    scene.face(1, (0.0, 0.0))
    scene.face(2, (0.0, 0.0))
    plans = lambda t: p if t < 0.5 else None  # noqa: E731
    done = run_episode(scene, plans, kicked_ball(p, 0.5, stop_at=(2.0, 0.0)), 2.5)
    assert done[0].outcome is PassOutcome.WRONG_RECEIVER

    # nobody receives: the ball rolls out over the side line
    q = straight_pass((3.0, 3.0), 5.0)
    scene = Scene([(-3.0, 3.0)], (0.0, -3.0))
    plans = lambda t: q if t < 0.5 else None  # noqa: E731
    scene.face(0, (1.0, 1.0))
    done = run_episode(scene, plans, kicked_ball(q, 0.5), 4.0)
    assert done[0].outcome is PassOutcome.OUT

    # the planned duration is much shorter than reality: too late
    slow = straight_pass((3.0, 0.0), 4.0)
    slow = Pass(**{**slow.__dict__, "duration": slow.duration - 0.5})
    scene = Scene([receiver_behind(slow.target)], (0.0, -3.0))
    scene.face(1, (0.0, 0.0))
    plans = lambda t: slow if t < 0.5 else None  # noqa: E731
    done = run_episode(scene, plans, kicked_ball(slow, 0.5, stop_at=slow.target), 2.5)
    assert done[0].outcome is PassOutcome.TOO_LATE


def test_kick_without_plan_is_not_counted() -> None:
    p = straight_pass((3.0, 0.0), 4.0)
    scene = Scene([receiver_behind(p.target)], (0.0, -3.0))
    stats = PassStatistics()
    done = run_episode(
        scene,
        lambda t: None,
        kicked_ball(p, 0.5, stop_at=p.target),
        2.5,
        PassTracker(FIELD, statistics=stats),
    )
    assert done == [] and stats.n_passes == 0


def test_plans_with_wrong_orientation_are_not_buffered() -> None:
    p = straight_pass((3.0, 0.0), 4.0)
    scene = Scene([receiver_behind(p.target)], (0.0, -3.0))
    scene.ori[0] = np.pi / 2  # the shooter faces +y, the plan kicks along +x
    done = run_episode(scene, lambda t: p, kicked_ball(p, 0.5, stop_at=p.target), 2.5)
    assert done == []


def test_statistics_json_round_trip_and_errors(tmp_path: object) -> None:
    stats = PassStatistics()
    p = straight_pass((3.0, 0.0), 4.0)
    for i in range(5):
        stats.record(
            TrackedPass(
                pass_=p,
                kick_time=0.0,
                end_time=1.0,
                kicker=0,
                outcome=PassOutcome.SUCCESS if i % 2 else PassOutcome.INTERCEPTED,
                origin_zone=8,
                target_zone=7,
                line_reached_on_time=True,
                fit_score=1.0,
                end_robot=None,
            )
        )
    again = PassStatistics.from_json(stats.to_json())
    assert again.to_dict() == stats.to_dict()
    assert again.success_ratio == pytest.approx(0.4)
    succ, fail = again.zone_counts(np.array([8, -1]), np.array([7, 7]))
    assert succ.tolist() == [2, 0] and fail.tolist() == [3, 0]
    from pathlib import Path

    path = Path(str(tmp_path)) / "stats.json"
    stats.save(path)
    assert PassStatistics.load(path).n_passes == 5
    stats.reset()
    assert stats.n_passes == 0 and stats.zone_total.sum() == 0
    with pytest.raises(ValueError, match="JSON"):
        PassStatistics.from_json("{nope")
    with pytest.raises(ValueError, match="format_version"):
        PassStatistics.from_dict({"n_passes": 1})
    bad = again.to_dict()
    bad["zone_total"] = [[0]]
    with pytest.raises(ValueError, match="zone_total"):
        PassStatistics.from_dict(bad)
    with pytest.raises(ValueError, match="max_passes_to_remember"):
        TrackingConfig(max_passes_to_remember=0)


def test_tracking_is_deterministic() -> None:
    p = straight_pass((3.0, 0.0), 4.0)
    scene = Scene([receiver_behind(p.target)], (0.0, -3.0))
    scene.face(1, (0.0, 0.0))
    plans = lambda t: p if t < 0.5 else None  # noqa: E731
    a = run_episode(scene, plans, kicked_ball(p, 0.5, stop_at=p.target), 2.5)
    b = run_episode(scene, plans, kicked_ball(p, 0.5, stop_at=p.target), 2.5)
    assert [x.to_dict() for x in a] == [x.to_dict() for x in b]


def test_statistics_drive_the_dynamic_interception_rater() -> None:
    """PassStatistics satisfies the rater's statistics view (spec §9.4 offsets and zone bonus)."""
    from heuristics.rating.dynamic import DynamicInterceptionConfig, stats_adjustments

    cfg = DynamicInterceptionConfig()
    p = straight_pass((3.0, 0.0), 4.0)

    def tracked(ok: bool, zo: int = 8, zt: int = 7) -> TrackedPass:
        outcome = PassOutcome.SUCCESS if ok else PassOutcome.INTERCEPTED
        return TrackedPass(p, 0.0, 1.0, 0, outcome, zo, zt, False, 1.0, None)

    for ratio, expected in ((0.2, -0.30), (0.5, -0.12), (0.7, 0.0), (0.8, 0.06), (1.0, 0.18)):
        stats = PassStatistics()
        n_ok = round(20 * ratio)
        for i in range(20):
            stats.record(tracked(i < n_ok))
        offset, table = stats_adjustments(stats, cfg)
        assert offset == pytest.approx(expected, abs=1e-12)
        assert table is not None
        # zone pair (MIDFIELD -> CLOSE_MIDFIELD_CENTER): clip(0.03 (succ - fail), ±0.15)
        assert table[8, 7] == pytest.approx(float(np.clip(0.03 * (2 * n_ok - 20), -0.15, 0.15)))
        assert table[0, 0] == 0.0
    # no offset before more than ten passes
    few = PassStatistics()
    for _ in range(10):
        few.record(tracked(False))
    assert stats_adjustments(few, cfg)[0] == 0.0

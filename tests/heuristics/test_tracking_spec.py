"""Crafted-world tests of the pass-tracking rules of spec §11 and §12.1 (issue 13 §3).

Each test pins one rule and says which in a comment; each was checked to fail when that rule is
broken in ``heuristics/tracking.py`` (the break tried is named in the test's docstring).

The worlds are built by hand: a shooter at the origin with its dribbler at the ball, receivers
facing the ball, the ball at rest until the kick and then on the flat model trajectory of the
kick (optionally stopped at a given distance: captured by a robot). Frames come at 60 Hz.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pytest

from heuristics.ball import BallParams, FlatBallTrajectory
from heuristics.geometry import BALL_RADIUS, CENTER_TO_DRIBBLER, Field
from heuristics.passes import KickType, Pass, ReceiveMode
from heuristics.tracking import (
    PassOutcome,
    PassStatistics,
    PassTracker,
    TrackedPass,
    TrackingConfig,
)
from heuristics.world import WorldState
from heuristics.zones import NO_ZONE, OffensiveZone

DT = 1 / 60
FIELD = Field.div_a()
PARAMS = BallParams()
CONFIG = TrackingConfig()
ORIGIN = (0.0, 0.0)
T_KICK = 0.5
"""Kick time of every crafted pass [s]; the ball rests at the source before it."""

Motion = Callable[[float], tuple[tuple[float, float], tuple[float, float]]]
"""Robot motion: time [s] -> (centre (x, y) [m], velocity (vx, vy) [m/s])."""


def flat_pass(
    target: tuple[float, float],
    speed: float,
    receiver: int,
    *,
    duration: float | None = None,
) -> Pass:
    """A straight pass from the origin by robot 0 at ``speed`` [m/s]; ``duration`` defaults to
    the ball model's travel time to the target (override it to craft a wrong plan)."""
    tgt = np.array(target)
    dist = float(np.linalg.norm(tgt))
    u = tgt / dist
    traj = FlatBallTrajectory.from_kick(np.zeros(2), u * speed, PARAMS)
    return Pass(
        source=ORIGIN,
        target=target,
        kick=KickType.STRAIGHT,
        duration=float(traj.time_by_dist(dist)) if duration is None else duration,
        kick_speed=speed,
        receiving_speed=float(traj.abs_vel_by_dist(dist)),
        shooter=0,
        receiver=receiver,
        receive_mode=ReceiveMode.RECEIVE,
        preparation_time=0.0,
        kick_vel=(float(u[0] * speed), float(u[1] * speed), 0.0),
    )


def facing_origin(dribbler: tuple[float, float]) -> tuple[float, float]:
    """Centre of a robot facing the origin whose dribbler is at ``dribbler``."""
    d = np.array(dribbler)
    c = d + d / np.linalg.norm(d) * CENTER_TO_DRIBBLER
    return (float(c[0]), float(c[1]))


@dataclass
class Scene:
    """Our robots (row 0 the shooter at the origin, the others receivers facing the origin)
    and the opponents; ``motions`` moves single robots of ours over time."""

    receivers: list[tuple[float, float]]
    opponents: list[tuple[float, float]] = field(default_factory=lambda: [(-3.0, -3.0)])
    shooter_orientation: float = 0.0
    motions: dict[int, Motion] = field(default_factory=dict)

    def frame(self, t: float, ball: np.ndarray, vel: np.ndarray) -> WorldState:
        ori = self.shooter_orientation
        behind = -(CENTER_TO_DRIBBLER + BALL_RADIUS)
        our = np.array([[behind * np.cos(ori), behind * np.sin(ori)], *self.receivers])
        our_vel = np.zeros_like(our)
        for i, motion in self.motions.items():
            pos, v = motion(t)
            our[i], our_vel[i] = pos, v
        orientation = np.arctan2(-our[:, 1], -our[:, 0])  # everybody faces the ball at the origin
        orientation[0] = ori
        return WorldState(
            field=FIELD,
            ball_pos=ball,
            ball_vel=vel,
            our_pos=our,
            our_vel=our_vel,
            their_pos=np.array(self.opponents, dtype=np.float64).reshape(-1, 2),
            their_vel=np.zeros((len(self.opponents), 2)),
            our_orientation=orientation,
            our_keeper=None,
            their_keeper=None,
            time=t,
        )


def kicked_ball(
    kick_vel: tuple[float, float], stop_after: float | None = None
) -> Callable[[float], tuple[np.ndarray, np.ndarray]]:
    """Ball at rest at the origin until ``T_KICK``, then on the flat model trajectory of
    ``kick_vel`` [m/s]; once it has travelled ``stop_after`` [m] it stays there at rest
    (captured)."""
    traj = FlatBallTrajectory.from_kick(np.zeros(2), np.array(kick_vel), PARAMS)
    u = np.array(kick_vel) / np.hypot(*kick_vel)

    def ball(t: float) -> tuple[np.ndarray, np.ndarray]:
        if t < T_KICK:
            return np.zeros(2), np.zeros(2)
        tau = np.array(t - T_KICK)
        pos, vel = traj.pos_at(tau), traj.vel_at(tau)
        if stop_after is not None and float(np.linalg.norm(pos)) >= stop_after:
            return u * stop_after, np.zeros(2)
        return pos, vel

    return ball


def along(direction_deg: float, speed: float) -> tuple[float, float]:
    """A 2-D velocity [m/s] of ``speed`` towards ``direction_deg`` [deg]."""
    a = np.deg2rad(direction_deg)
    return (float(speed * np.cos(a)), float(speed * np.sin(a)))


@dataclass
class Frame:
    time: float
    ongoing: Pass | None
    finished: list[TrackedPass]

    @property
    def age(self) -> float:
        """Time since the kick [s] (the detected kick time is the last frame before the ball
        moved, i.e. ``T_KICK - DT``)."""
        return self.time - (T_KICK - DT)


def run(
    scene: Scene,
    plans: Callable[[float], Pass | None],
    ball: Callable[[float], tuple[np.ndarray, np.ndarray]],
    t_end: float,
    tracker: PassTracker | None = None,
) -> list[Frame]:
    """Feed the frames ``0, DT, ... < t_end`` to ``tracker``; the frames after the kick."""
    tracker = tracker or PassTracker(FIELD)
    out: list[Frame] = []
    for k in range(round(t_end / DT)):
        t = k * DT
        pos, vel = ball(t)
        done = tracker.update(scene.frame(t, pos, vel), plans(t))
        if t >= T_KICK:
            out.append(Frame(t, tracker.ongoing, done))
    return out


def finished(frames: list[Frame]) -> list[TrackedPass]:
    return [p for f in frames for p in f.finished]


def before_kick(*cycle: Pass) -> Callable[[float], Pass | None]:
    """Plans cycling through ``cycle`` frame by frame until the kick, none after it."""

    def plans(t: float) -> Pass | None:
        return cycle[round(t / DT) % len(cycle)] if t < T_KICK else None

    return plans


def test_the_kick_time_is_the_last_frame_before_the_ball_moved() -> None:
    """Harness check: the ages used below are counted from this kick time."""
    p = flat_pass((3.0, 0.0), 4.0, receiver=1)
    tracker = PassTracker(FIELD)
    scene = Scene([facing_origin(p.target)])
    run(scene, before_kick(p), kicked_ball(p.kick_vel[:2]), T_KICK + 2 * DT, tracker)
    assert tracker.last_kick is not None
    assert tracker.last_kick.time == pytest.approx(T_KICK - DT, abs=1e-9)


# ---------------------------------------------------------------------------------------------
# spec §11 steps 5 and 6: the early match (kick younger than minKickFitAge = 0.2 s)
# ---------------------------------------------------------------------------------------------
def test_early_candidate_is_the_plan_closest_to_the_average_of_the_aligned_targets() -> None:
    """Rule (step 5 + step 6 "else" branch): while the kick is younger than 0.2 s the candidate
    is the plan whose target is closest to the mean target of the plans within 45° of the kick
    direction, not the best-fitting plan; from 0.2 s on the best fit wins.

    Four plans: A (3, 0.5), B (3, -0.5), C (3, 0) and D at 38° (3 m). The ball follows B
    (-9.5°). A, B, C are within 45° of it, D is 47.5° off. Mean of A, B, C = (3, 0): C. Were D
    averaged in, the mean would be (2.84, 0.46): A. The best fit is B. So the early candidate
    tells all three rules apart (C keeps being accepted: angle score 0.79 + 0.2 hysteresis).
    Breaks tried: averaging all considered plans (A early), taking the best fit early (B early).
    """
    a = flat_pass((3.0, 0.5), 3.0, receiver=1)
    b = flat_pass((3.0, -0.5), 3.0, receiver=2)
    c = flat_pass((3.0, 0.0), 3.0, receiver=3)
    d_target = (3 * float(np.cos(np.deg2rad(38))), 3 * float(np.sin(np.deg2rad(38))))
    d = flat_pass(d_target, 3.0, receiver=4)
    # the shooter faces 10°, so that all four plans pass the 30° orientation test of step 1
    scene = Scene([facing_origin(p.target) for p in (a, b, c, d)], shooter_orientation=0.175)
    ball = kicked_ball(b.kick_vel[:2], stop_after=float(np.hypot(*b.target)))
    frames = run(scene, before_kick(a, b, c, d), ball, T_KICK + 1.5)

    early = [f for f in frames if f.age <= CONFIG.min_kick_fit_age + 1e-9]
    assert len(early) == 12
    assert all(f.ongoing == c for f in early)
    late = [f for f in frames if f.age >= 0.35 and f.ongoing is not None]
    assert late and all(f.ongoing == b for f in late)
    done = finished(frames)
    assert len(done) == 1 and done[0].pass_ == b and done[0].outcome is PassOutcome.SUCCESS


def test_the_current_pass_bonus_does_not_pull_the_early_average(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Rule (step 5): the average target takes the plans within 45° of the kick; the current
    ongoing pass's +0.2 hysteresis (step 4) is no alignment. The fit scores are scripted: in
    the first kick frame only D is aligned (so D becomes the ongoing pass), in the next ones
    A, B, C are and D is not (raw fit 0, 0.2 with its bonus). The mean of A, B, C is C's
    target; were D's bonus counted as alignment the mean would be (2.84, 0.46), i.e. A.
    Break tried: the aligned test on the fit with the bonus (A in the second frame)."""
    a = flat_pass((3.0, 0.5), 3.0, receiver=1)
    b = flat_pass((3.0, -0.5), 3.0, receiver=2)
    c = flat_pass((3.0, 0.0), 3.0, receiver=3)
    d_target = (3 * float(np.cos(np.deg2rad(38))), 3 * float(np.sin(np.deg2rad(38))))
    d = flat_pass(d_target, 3.0, receiver=4)
    scene = Scene([facing_origin(p.target) for p in (a, b, c, d)], shooter_orientation=0.175)
    ball = kicked_ball(b.kick_vel[:2], stop_after=float(np.hypot(*b.target)))
    calls: list[int] = []

    def scripted(self: PassTracker, considered: list[Pass], world: WorldState) -> np.ndarray:
        calls.append(1)
        aligned = {d} if len(calls) == 1 else {a, b, c}
        return np.array([0.6 if p in aligned else 0.0 for p in considered])

    monkeypatch.setattr(PassTracker, "_fit_scores", scripted)
    frames = run(scene, before_kick(a, b, c, d), ball, T_KICK + 2 * DT)
    kicked = [f for f in frames if f.ongoing is not None]
    assert [f.ongoing for f in kicked[:2]] == [d, c]


@pytest.mark.parametrize(
    ("off_deg", "accepted_frames"),
    [
        # angle score 1 - 27/45 = 0.4: accepted unconditionally in the frames younger than
        # 0.06 s (ages 1, 2, 3 frames), then as the current pass 0.4 + 0.2 (hysteresis) = 0.6
        # beats 0.5 + 0.2·relative(age, 0.06, 0.2) up to age 0.13 s (7 frames); 8 frames is
        # 0.133 s (threshold 0.605): dropped, and without the hysteresis 0.4 never returns.
        (27.0, 7),
        # angle score 0.6 (+0.2 = 0.8) stays above the ramp's end 0.7 and the trustworthy 0.5
        (18.0, 18),
    ],
)
def test_early_acceptance_threshold_rises_from_the_first_frames_to_trustworthy(
    off_deg: float, accepted_frames: int
) -> None:
    """Rule (step 6): a kick younger than 0.2 s accepts its candidate iff the age is below
    0.06 s (0.3 · minKickFitAge) or the fit exceeds 0.5 + 0.2·relative(age, 0.06, 0.2).

    One plan along +x; the ball is kicked ``off_deg`` off it, slowly (1 m/s), so that the angle
    score (not the position score) limits the fit. Breaks tried: no unconditional acceptance
    below 0.06 s (27°: nothing is ever accepted), no 0.2 ramp (27°: accepted up to 0.2 s and
    beyond).
    """
    p = flat_pass((0.6, 0.0), 1.0, receiver=1)
    scene = Scene([(-3.0, 3.0)])  # the receiver is far away: nothing ends the pass early
    frames = run(scene, before_kick(p), kicked_ball(along(off_deg, 1.0)), T_KICK + 0.3)
    seen = [round(f.age / DT) for f in frames if f.ongoing is not None]
    assert seen == list(range(1, accepted_frames + 1))
    assert all(f.ongoing in (None, p) for f in frames)


# ---------------------------------------------------------------------------------------------
# spec §11 step 7: the pass-line flag and the missing-zone case
# ---------------------------------------------------------------------------------------------
def arriving_on_the_line(
    start: tuple[float, float], end: tuple[float, float], t0: float, t1: float
) -> Motion:
    """A robot moving at constant velocity from ``start`` (until ``t0``) to ``end`` (at
    ``t1``), at rest before and after."""
    s, e = np.array(start), np.array(end)
    v = (e - s) / (t1 - t0)

    def motion(t: float) -> tuple[tuple[float, float], tuple[float, float]]:
        if t <= t0:
            return (start, (0.0, 0.0))
        if t >= t1:
            return (end, (0.0, 0.0))
        p = s + v * (t - t0)
        return ((float(p[0]), float(p[1])), (float(v[0]), float(v[1])))

    return motion


def line_flag(scene: Scene, p: Pass, stop_after: float | None = None) -> TrackedPass:
    stats = PassStatistics()
    tracker = PassTracker(FIELD, statistics=stats)
    ball = kicked_ball(p.kick_vel[:2], stop_after=stop_after)
    done = finished(run(scene, before_kick(p), ball, T_KICK + 3.0, tracker))
    assert len(done) == 1 and done[0].pass_ == p
    assert stats.n_passes == 1
    assert stats.n_line_reached_on_time == int(done[0].line_reached_on_time)
    return done[0]


def test_line_reached_when_the_receiver_waits_still_on_the_line() -> None:
    """Rule (step 7): the flag is set when the receiver's kicker is within botR of the ball's
    travel half-line, the receiver is slower than 0.3 m/s and the ball still needs > 0.1 s.
    The receiver stands at the target from the start. Break tried: the flag never set."""
    p = flat_pass((3.0, 0.0), 4.0, receiver=1)
    tracked = line_flag(Scene([facing_origin(p.target)]), p, stop_after=3.0)
    assert tracked.outcome is PassOutcome.SUCCESS
    assert tracked.line_reached_on_time


def test_line_not_reached_by_a_receiver_arriving_after_the_last_tenth_of_a_second() -> None:
    """Rule (step 7, "ball still needs > 0.1 s"): a receiver sliding onto the line from the
    side that stops there 0.05 s before the ball arrives still receives it (success) but did not
    reach the line on time; the same receiver stopping 0.35 s before the ball did.
    Break tried: the 0.1 s condition dropped (the late receiver gets the flag)."""
    p = flat_pass((3.0, 0.0), 4.0, receiver=1)
    arrival = T_KICK - DT + p.duration  # the ball reaches the target then
    side = facing_origin((3.0, 0.6))
    home = facing_origin(p.target)
    for before, expected in ((0.05, False), (0.35, True)):
        # 1 m/s sideways, so the speed rule never lets it count while moving
        t1 = arrival - before
        motion = arriving_on_the_line(side, home, t1 - 0.6, t1)
        scene = Scene([side], motions={1: motion})
        tracked = line_flag(scene, p, stop_after=3.0)
        assert tracked.outcome is PassOutcome.SUCCESS
        assert tracked.line_reached_on_time is expected, before


def test_line_not_reached_by_a_fast_receiver_on_the_line() -> None:
    """Rule (step 7, receiver speed < 0.3 m/s): a receiver standing on the line but reported
    moving at 0.4 m/s (along the line, away from the ball) never gets the flag; at 0.25 m/s it
    does. Break tried: the speed condition dropped."""
    p = flat_pass((3.0, 0.0), 4.0, receiver=1)
    home = facing_origin(p.target)
    for speed, expected in ((0.4, False), (0.25, True)):
        # (a crafted report: the position stays put, only the velocity counts here)
        def motion(t: float, s: float = speed) -> tuple[tuple[float, float], tuple[float, float]]:
            return (home, (s, 0.0))

        scene = Scene([home], motions={1: motion})
        tracked = line_flag(scene, p, stop_after=3.0)
        assert tracked.line_reached_on_time is expected, speed


def test_line_not_reached_beside_the_line_or_behind_the_ball() -> None:
    """Rule (step 7, "within botR of the ball's travel half-line"): a still receiver whose
    kicker is 0.1 m (> botR 0.09 m) beside the line, or on the line behind the kick point,
    never gets the flag; 0.08 m beside it does. Breaks tried: lateral limit 0.2 m (0.1 m
    beside gets it), the half-line made a full line (behind gets it)."""
    p = flat_pass((3.0, 0.0), 4.0, receiver=1)
    for dribbler, expected in (((3.0, 0.1), False), ((3.0, 0.08), True), ((-1.0, 0.0), False)):
        # (a ball that passes the receiver is stopped at 5 m, before the wall)
        tracked = line_flag(Scene([facing_origin(dribbler)]), p, stop_after=5.0)
        assert tracked.line_reached_on_time is expected, dribbler


def test_pass_with_a_target_in_no_zone_is_tracked_and_counted_globally_only() -> None:
    """Missing zone with no previous ongoing pass (step 7). The spec keeps the previous ongoing
    pass, which here is none, so the original would never track a pass whose target lies in
    their penalty area (no zone). We track it (paper §3.2: the system "observes all passes
    played during a game"): it counts in the global totals, which drive the success-ratio
    offset, and in no zone cell. Break tried: the spec's literal rule (nothing is tracked)."""
    target = (5.0, 0.0)  # inside their penalty area: no zone
    p = flat_pass(target, 5.0, receiver=1)
    stats = PassStatistics()
    tracker = PassTracker(FIELD, statistics=stats)
    scene = Scene([facing_origin(target)])
    ball = kicked_ball(p.kick_vel[:2], stop_after=5.0)
    done = finished(run(scene, before_kick(p), ball, T_KICK + 3.0, tracker))
    assert len(done) == 1 and done[0].pass_ == p and done[0].outcome is PassOutcome.SUCCESS
    assert done[0].origin_zone == OffensiveZone.MIDFIELD and done[0].target_zone == NO_ZONE
    assert (stats.n_passes, stats.n_successful) == (1, 1)
    assert stats.zone_total.sum() == 0 and stats.zone_successful.sum() == 0


def test_a_better_fitting_plan_without_zone_keeps_the_previous_ongoing_pass() -> None:
    """Rule (step 7): when the candidate is a new pass but its source or target has no zone,
    the previous ongoing pass is kept.

    Plans A (3, 0), C (2.5, 0.5) and Z towards -7°; the ball follows Z. Early the mean target
    of the three picks A; later Z fits best by more than A's 0.2 hysteresis. With Z's target
    at 5 m (in their penalty area: no zone) A stays the ongoing pass to the end (the ball
    reaches Z's receiver: a wrong receiver for A); the same Z with its target at 4 m (a zone)
    takes over, which shows that the zone alone kept A.
    Break tried: a zone-less candidate replaces the ongoing pass.
    """
    a = flat_pass((3.0, 0.0), 3.0, receiver=1)
    c = flat_pass((2.5, 0.5), 3.0, receiver=2)
    u = np.array([np.cos(np.deg2rad(-7)), np.sin(np.deg2rad(-7))])
    zones = PassTracker(FIELD).zones
    for dist, has_zone in ((5.0, False), (4.0, True)):
        z_target = (float(u[0] * dist), float(u[1] * dist))
        assert bool(zones.zone_of(np.array(z_target)) != NO_ZONE) is has_zone
        z = flat_pass(z_target, 3.0, receiver=3)
        scene = Scene([facing_origin(p.target) for p in (a, c, z)])
        stats = PassStatistics()
        tracker = PassTracker(FIELD, statistics=stats)
        ball = kicked_ball(z.kick_vel[:2], stop_after=dist)
        frames = run(scene, before_kick(a, c, z), ball, T_KICK + 4.0, tracker)
        early = [f.ongoing for f in frames if f.age <= CONFIG.min_kick_fit_age + 1e-9]
        assert len(early) == 12 and all(o == a for o in early)
        done = finished(frames)
        assert len(done) == 1
        if has_zone:
            assert frames[-1].age > 2.0 and done[0].pass_ == z
            assert done[0].outcome is PassOutcome.SUCCESS
            continue
        assert all(f.ongoing == a for f in frames if f.ongoing is not None)
        assert done[0].pass_ == a and done[0].end_time - done[0].kick_time > 2.0
        assert done[0].outcome is PassOutcome.WRONG_RECEIVER and done[0].end_robot == ("ours", 3)
        assert done[0].target_zone == OffensiveZone.PEN_AREA_ATTACKER_CENTER
        cell = (OffensiveZone.MIDFIELD, OffensiveZone.PEN_AREA_ATTACKER_CENTER)
        assert stats.zone_total[cell] == 1 and stats.zone_total.sum() == 1


# ---------------------------------------------------------------------------------------------
# spec §12.1: passes blocked right at the kick are not counted
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("stop", "counted"), [(0.45, False), (0.55, True)])
def test_blocked_pass_filter_at_500_mm_from_the_source(stop: float, counted: bool) -> None:
    """Rule (§12.1 store, filterBlockedPassesMinDist 500 mm): a pass that ends with the ball
    closer than 0.5 m to the pass source is reported but not stored in the statistics.
    An opponent on the line stops the ball ``stop`` m from the source.
    Breaks tried: the filter dropped (0.45 counted), the distance 0.6 m (0.55 not counted)."""
    p = flat_pass((3.0, 0.0), 4.0, receiver=1)
    opponent = (stop + 0.12, 0.0)  # within contact distance of the stopped ball
    scene = Scene([facing_origin(p.target)], opponents=[opponent])
    stats = PassStatistics()
    tracker = PassTracker(FIELD, statistics=stats)
    ball = kicked_ball(p.kick_vel[:2], stop_after=stop)
    done = finished(run(scene, before_kick(p), ball, T_KICK + 1.0, tracker))
    assert len(done) == 1 and done[0].pass_ == p
    assert done[0].outcome is PassOutcome.INTERCEPTED and done[0].end_robot == ("theirs", 0)
    assert stats.n_passes == int(counted)
    assert stats.outcomes == ({"intercepted": 1} if counted else {})
    assert stats.zone_total.sum() == int(counted)


# ---------------------------------------------------------------------------------------------
# failure reasons: one crafted pass per reason, every other rule satisfied
# ---------------------------------------------------------------------------------------------
def single_pass(
    p: Pass, scene: Scene, stop_after: float | None, t_end: float
) -> tuple[TrackedPass, PassStatistics, Frame]:
    """Run one pass; return the tracked pass, the statistics and the frame it ended in."""
    stats = PassStatistics()
    tracker = PassTracker(FIELD, statistics=stats)
    ball = kicked_ball(p.kick_vel[:2], stop_after=stop_after)
    frames = run(scene, before_kick(p), ball, t_end, tracker)
    ends = [f for f in frames if f.finished]
    assert len(ends) == 1 and len(ends[0].finished) == 1
    tracked = ends[0].finished[0]
    assert tracked.pass_ == p and tracked.kicker == 0
    assert stats.n_passes == 1 and stats.outcomes == {tracked.outcome.value: 1}
    return tracked, stats, ends[0]


def timing_error(tracked: TrackedPass) -> float:
    """end − (kick + planned duration) [s]: the success test's time term."""
    return tracked.end_time - (tracked.kick_time + tracked.pass_.duration)


def test_missed_target_receiver_takes_the_ball_far_from_the_target_in_time() -> None:
    """MISSED_TARGET: the planned receiver takes the ball on time, but with its dribbler 0.6 m
    short of the target (its centre 0.53 m >= 0.5 m from it). Break tried: the target-distance
    test dropped (it becomes SUCCESS)."""
    p = flat_pass((3.0, 0.0), 4.0, receiver=1)
    scene = Scene([facing_origin((2.4, 0.0))])
    tracked, stats, _ = single_pass(p, scene, stop_after=2.4, t_end=T_KICK + 2.0)
    assert tracked.outcome is PassOutcome.MISSED_TARGET
    assert tracked.end_robot == ("ours", 1)
    assert abs(timing_error(tracked)) < CONFIG.success_time_tolerance  # time rule satisfied
    assert stats.n_successful == 0


def test_too_early_receiver_at_the_target_gets_the_ball_before_the_planned_time() -> None:
    """TOO_EARLY: the planned receiver takes the ball at the target, but the plan's duration
    is 0.5 s longer than the ball needs. Break tried: the early side of the time test dropped
    (it becomes SUCCESS)."""
    true_p = flat_pass((3.0, 0.0), 4.0, receiver=1)
    p = flat_pass((3.0, 0.0), 4.0, receiver=1, duration=true_p.duration + 0.5)
    scene = Scene([facing_origin(p.target)])
    tracked, stats, end = single_pass(p, scene, stop_after=3.0, t_end=T_KICK + 2.0)
    assert tracked.outcome is PassOutcome.TOO_EARLY
    assert tracked.end_robot == ("ours", 1)
    receiver = np.array(facing_origin(p.target))
    assert np.linalg.norm(receiver - np.array(p.target)) < CONFIG.success_target_distance
    assert timing_error(tracked) <= -CONFIG.success_time_tolerance
    assert end.age < p.duration + CONFIG.timeout_after_duration
    assert stats.n_successful == 0


def test_stopped_ball_rests_with_nobody_at_it() -> None:
    """STOPPED: a slow pass (1.2 m/s) to (1.2, 0) whose receiver never comes; the ball rolls a
    little past the target and comes to rest (< 0.05 m/s) in the field before the timeout
    (duration + 1.5 s). Break tried: the STOPPED branch dropped (it becomes TIMEOUT)."""
    p = flat_pass((1.2, 0.0), 1.2, receiver=1)
    scene = Scene([(-3.0, 3.0)])
    tracked, _, end = single_pass(p, scene, stop_after=None, t_end=T_KICK + 4.0)
    assert tracked.outcome is PassOutcome.STOPPED
    assert tracked.end_robot is None
    assert end.age < p.duration + CONFIG.timeout_after_duration
    # the ball is at rest in the field, past the blocked-pass distance
    rest = FlatBallTrajectory.from_kick(np.zeros(2), np.array(p.kick_vel[:2]), PARAMS)
    assert float(rest.dist_at_rest) == pytest.approx(1.364, abs=1e-3)
    assert end.age > float(rest.time_at_rest) - 0.3


def test_timeout_ball_still_rolls_long_after_the_planned_time() -> None:
    """TIMEOUT: a pass to (0.5, 0) at 2 m/s (planned 0.32 s) whose receiver never comes: the
    ball rolls on past the target, still faster than 0.05 m/s in the field, and the pass ends
    1.5 s after its planned duration. Break tried: the timeout 3 s (nothing ends in the run)."""
    p = flat_pass((0.5, 0.0), 2.0, receiver=1)
    scene = Scene([(-3.0, 3.0)])
    tracked, _, end = single_pass(p, scene, stop_after=None, t_end=T_KICK + 2.5)
    assert tracked.outcome is PassOutcome.TIMEOUT
    assert tracked.end_robot is None
    assert p.duration + CONFIG.timeout_after_duration < end.age
    assert end.age < p.duration + CONFIG.timeout_after_duration + 1.5 * DT
    traj = FlatBallTrajectory.from_kick(np.zeros(2), np.array(p.kick_vel[:2]), PARAMS)
    tau = np.array(end.time - T_KICK)
    assert float(np.hypot(*traj.vel_at(tau))) > 10 * CONFIG.stopped_speed  # still rolling
    assert bool(FIELD.is_inside(traj.pos_at(tau)))


# ---------------------------------------------------------------------------------------------
# buffer de-duplication (deliberate deviation from the release, module docstring)
# ---------------------------------------------------------------------------------------------
def test_a_steady_plan_does_not_push_an_earlier_alternative_out_of_the_buffer() -> None:
    """Rule: identical plans are stored once in the pass buffer (the newest timestamp), so a
    plan repeated for 12 frames before the kick leaves room for the alternative planned just
    before it. The ball goes to the alternative. Without de-duplication the ten slots hold
    copies of the steady plan only, and the tracker follows it (0.54 angle score + 0.2
    hysteresis stays accepted): a wrong receiver instead of a success.
    Break tried: buffering every frame's plan (the release's rule)."""
    steady = flat_pass((3.0, 0.5), 4.0, receiver=1)
    alternative = flat_pass((3.0, -0.6), 4.0, receiver=2)
    scene = Scene([facing_origin(steady.target), facing_origin(alternative.target)])
    switch = T_KICK - 12 * DT

    def plans(t: float) -> Pass | None:
        if t >= T_KICK:
            return None
        return alternative if t < switch - 1e-9 else steady

    tracker = PassTracker(FIELD)
    ball = kicked_ball(alternative.kick_vel[:2], stop_after=float(np.hypot(*alternative.target)))
    frames = run(scene, plans, ball, T_KICK, tracker)
    assert frames == []
    # white box: one entry per distinct plan, the steady one with its newest timestamp
    assert [(round(t / DT), p) for t, p in tracker._buffer] == [
        (round(switch / DT) - 1, alternative),
        (round((T_KICK - DT) / DT), steady),
    ]
    frames = run(scene, plans, ball, T_KICK + 2.0, PassTracker(FIELD))
    done = finished(frames)
    assert len(done) == 1 and done[0].pass_ == alternative
    assert done[0].outcome is PassOutcome.SUCCESS


def test_the_buffer_keeps_at_most_ten_distinct_plans_of_the_last_half_second() -> None:
    """Rule (step 1): ≤ 10 entries, none older than 0.5 s; de-duplication does not merge
    distinct plans. Break tried: de-duplicating by target only (equal targets merged)."""
    plans = [flat_pass((3.0, 0.1 * i), 4.0 + 0.01 * i, receiver=1) for i in range(12)]
    twin = flat_pass((3.0, 0.0), 4.5, receiver=1)  # same target as plans[0], other speed
    tracker = PassTracker(FIELD)
    scene = Scene([(-3.0, 3.0)])
    for k, p in enumerate([twin, *plans]):
        tracker.update(scene.frame(k * DT, np.zeros(2), np.zeros(2)), p)
    assert [p for _, p in tracker._buffer] == plans[-10:]
    tracker = PassTracker(FIELD)
    tracker.update(scene.frame(0.0, np.zeros(2), np.zeros(2)), twin)
    tracker.update(scene.frame(DT, np.zeros(2), np.zeros(2)), plans[0])
    assert [p for _, p in tracker._buffer] == [twin, plans[0]]
    tracker.update(scene.frame(0.5 + DT / 2, np.zeros(2), np.zeros(2)), None)
    assert [p for _, p in tracker._buffer] == [plans[0]]  # twin is 0.508 s old, plans[0] 0.492

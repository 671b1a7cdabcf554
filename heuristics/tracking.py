"""Ongoing-pass tracking and pass statistics (paper §3.2, spec §11–§12).

TIGERs learn from their own passes during a game: they remember the passes they recently
*planned*, detect kicks from the observed ball alone, decide which planned pass was actually
played, judge whether it succeeded, and keep success statistics (globally and per zone pair)
that feed the dynamic interception rater (spec §9.4).

Pieces:

* :class:`PassTracker` — call :meth:`PassTracker.update` once per observed frame with the world
  (in our attacking frame) and the pass we currently intend to play (or ``None``). It returns the
  passes that finished in that frame as :class:`TrackedPass` records and, when given a
  :class:`PassStatistics`, stores them there.
* :class:`PassStatistics` — totals and the 10 × 10 zone-pair matrices (spec §12.3 zones), kept
  by its owner across episodes, resettable, serialisable to JSON.

Kick detection uses only the observed ball state (position, velocity) and robot positions: a
kick is a jump of the ball velocity (speed up by ``kick_speed_jump`` or a turn by more than
``kick_direction_jump`` at speed) while the ball is near one of our robots.

Matching follows spec §11 with one addition for chips (whose first frames are unstable in
direction): besides the kick-direction angle, every buffered plan is compared with the observed
ball positions through the ball model's prediction of *that* plan (flight and touchdowns for a
chip, slide-then-roll for a straight kick); the fit score is the smaller of the angle score and
the position score, so a straight and a chip plan to the same target are told apart by speed.

The matching runs every frame after a kick, so it is incremental: the candidate plans of a kick
and their ball models are set up once (:class:`_PositionFit`), each frame scores only the new
ball sample against them (a numba kernel, :mod:`heuristics._tracking_kernels`), and the scores
equal those of rebuilding every plan's trajectory and re-scoring all samples each frame (the
former formulation, kept in ``tests/heuristics/_tracking_reference.py``) bit for bit.

Deliberate deviations from the Sumatra release, each covered by a test:

* ``kick_start_time`` is the detected kick time, not the frame at which the match was accepted
  (the release uses the acceptance frame, which biases the success time window by up to 0.2 s).
* Identical consecutive plans are stored once in the buffer (the release stores one copy per
  frame, so a steady plan fills all ten slots and pushes out the alternatives that the
  last-moment target switches need).
* A matched pass whose source or target has no zone is tracked when there is no ongoing pass
  to keep (spec §11 step 7 keeps the previous one, i.e. none, so by the spec it is never tracked):
  the paper's tracker "observes all passes played", so it counts in the global totals (which
  drive the success-ratio offset) and in no zone cell. With an ongoing pass, a zone-less
  candidate keeps that pass, as the spec says.

Approximations of the spec, not pinned by a test:

* In the early match (spec §11 step 5) a plan takes part in the average target when its fit
  score is > 0, i.e. within 45° of the kick direction *and* with a position score > 0 (plans
  whose predicted positions already miss the ball by more than the tolerance do not pull the
  average); the current ongoing pass's 0.2 hysteresis bonus does not count here (it would
  let a misaligned current pass always pull the average). This can change the candidate only
  while the kick is younger than 0.2 s.
* The pass-line flag's "ball still needs > 0.1 s" is remaining distance / current ball speed,
  not the ball trajectory's time by distance: for a decelerating ball it is a little shorter
  (0.100 s against 0.106 s for 0.3 m at 3 m/s sliding, default ball), so the flag can come a
  frame later.

``tests/heuristics/test_tracking_spec.py`` pins the spec §11–§12.1 rules one crafted world each.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from heuristics._core import flat as _flat
from heuristics._tracking_kernels import (
    COL_CHIP,
    COL_DIR,
    COL_FLAT,
    COL_HOP_COUNT,
    COL_HOPS,
    COL_INIT,
    COL_ROLL,
    HOP_COLUMNS,
    N_PARAMS,
    PARAM_DIRECTION,
    position_fit_kernel,
)
from heuristics._types import FloatArray
from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.geometry import ROBOT_RADIUS, Field, relative
from heuristics.pass_records import (
    KickEvent,
    PassOutcome,
    PassStatistics,
    TrackedPass,
    TrackingConfig,
)
from heuristics.pass_types import Pass, ReceiveMode
from heuristics.world import WorldState
from heuristics.zones import NO_ZONE, ZoneGrid


# ----------------------------------------------------------------------------------------------
# tracker
# ----------------------------------------------------------------------------------------------
@dataclass
class _Ongoing:
    pass_: Pass
    kick: KickEvent
    fit: float
    origin_zone: int
    target_zone: int
    line_reached: bool = False


def _nearest(
    points: FloatArray | list[tuple[float, float]], x: float, y: float, exclude: int | None = None
) -> tuple[int, float]:
    """``(i, d)``: the row of ``points`` (k, 2) nearest to (x, y) and its distance [m]
    (``(-1, inf)`` if none; row ``exclude`` skipped). The same values as ``np.argmin`` /
    ``min`` of ``np.linalg.norm(points - (x, y), axis=1)``: its sum of two squares and sqrt
    in floats, the first of equal distances."""
    best, best_d = -1, math.inf
    rows = points.tolist() if isinstance(points, np.ndarray) else points
    for i, (px, py) in enumerate(rows):
        if i == exclude:
            continue
        dx, dy = px - x, py - y
        d = math.sqrt(dx * dx + dy * dy)
        if d < best_d:
            best, best_d = i, d
    return best, best_d


def _first_argmax(values: list[float]) -> int:
    """``int(np.argmax(values))`` of a non-empty list of floats (first of equal maxima)."""
    best = 0
    for i in range(1, len(values)):
        if values[i] > values[best]:
            best = i
    return best


def _abs_angle(angle: float) -> float:
    """``abs(float(normalize_angle(angle)))`` of one angle [rad], the same bits: that
    function's ``np.round`` (decimals 0) is ``np.rint`` behind a Python-level dispatch that
    cost more than the rest of a frame's angle tests (checked against it in the tests)."""
    return abs(float(angle - np.rint(angle / (2 * np.pi) - 1e-6) * 2 * np.pi))


class _PositionFit:
    """Per-kick cache of the fit scores (spec §11 matching with our position addition).

    For the candidate plans of one kick it keeps the plans' ball models and kick directions as
    one table (``model``, built once per kick from batched :class:`FlatBallTrajectory` /
    :class:`ChipBallTrajectory`; layout in :mod:`heuristics._tracking_kernels`) and the matrix
    ``ratio`` (P, n) of prediction error over tolerance for every observed sample since the
    kick. A frame adds one column; the older columns never change, since a sample's age, the
    plan's model and the tolerance do not. :func:`position_fit_kernel` then takes the row means
    exactly as ``np.mean`` does and combines them with the angle score, so the scores are
    bit-identical to rebuilding every plan's trajectory and re-scoring every sample each frame
    (the former formulation, ``tests/heuristics/_tracking_reference.py``).
    """

    def __init__(self, passes: list[Pass], kick: KickEvent, params: BallParams) -> None:
        self.passes = list(passes)
        self.kick = kick
        self.kick_pos = np.array(kick.pos)
        n = len(passes)
        is_chip = np.array([p.kick_vel[2] > 0 for p in passes], dtype=bool)
        source = np.array([p.source for p in passes], dtype=np.float64).reshape(n, 2)
        kick_vel = np.array([p.kick_vel for p in passes], dtype=np.float64).reshape(n, 3)
        rows = np.flatnonzero(is_chip)
        n_hops = 0
        ch: ChipBallTrajectory | None = None
        if rows.size:
            ch = ChipBallTrajectory.from_kick(source[rows], kick_vel[rows], params)
            n_hops = ch._n_hops
        model = np.zeros((n, COL_HOPS + HOP_COLUMNS * n_hops))
        model[:, COL_CHIP] = is_chip
        model[:, COL_DIR] = [np.arctan2(p.kick_vel[1], p.kick_vel[0]) for p in passes]
        hops = model[:, COL_HOPS:].reshape(n, n_hops, HOP_COLUMNS)
        hops[:, :, 0] = np.inf
        if ch is not None:
            model[rows, COL_HOP_COUNT] = ch._hop_count
            model[rows, COL_ROLL : COL_ROLL + 7] = np.column_stack(
                [ch._roll_pos, ch._roll_dir, ch._roll_speed, ch._roll_t0, ch._roll_dur]
            )
            model[rows, COL_INIT : COL_INIT + 2] = ch._init_pos[:, :2]
            hops[rows] = np.concatenate(
                [
                    ch._hop_t_land[..., None],
                    ch._hop_t_launch[..., None],
                    ch._hop_t_fly[..., None],
                    ch._hop_pos,
                    ch._hop_vel_xy,
                ],
                axis=-1,
            )
        rows = np.flatnonzero(~is_chip)
        if rows.size:
            f = FlatBallTrajectory.from_kick(source[rows], kick_vel[rows, :2], params)
            model[rows, COL_FLAT : COL_FLAT + 12] = f.state_columns(
                (
                    *(_flat.P0X, _flat.P0Y, _flat.V0X, _flat.V0Y, _flat.ASX, _flat.ASY),
                    *(_flat.T_SW, _flat.T_REST, _flat.VSX, _flat.VSY, _flat.ARX, _flat.ARY),
                )
            )
        self.model: FloatArray = model
        self.acc_roll = params.acc_roll
        self.ratio: FloatArray = np.empty((n, 64))
        self.n_samples = 0
        self.params: FloatArray | None = None  # the kernel's scalars, set on the first extend

    def matches(self, passes: list[Pass], kick: KickEvent) -> bool:
        """Whether this cache is for exactly these plans (same objects, same order) and kick."""
        return (
            kick is self.kick
            and len(passes) == len(self.passes)
            and all(a is b for a, b in zip(passes, self.passes, strict=True))
        )

    def scores(
        self, samples: list[tuple[float, float, float]], direction: float, config: TrackingConfig
    ) -> FloatArray:
        """(P,) fit scores: ``min(angle score, position score)`` (spec §11 step 4 and our
        position addition) given all ``samples`` since the kick ((time, x, y) each; the ones
        not seen yet are scored now) and the observed kick ``direction`` [rad]."""
        new = samples[self.n_samples :]
        end = self.n_samples + len(new)
        if end > self.ratio.shape[1]:
            grown = np.empty((self.ratio.shape[0], max(2 * self.ratio.shape[1], end)))
            grown[:, : self.n_samples] = self.ratio[:, : self.n_samples]
            self.ratio = grown
        if self.params is None:
            self.params = np.array(
                [
                    self.kick.time,
                    self.kick_pos[0],
                    self.kick_pos[1],
                    config.position_tolerance,
                    config.position_tolerance_per_metre,
                    self.acc_roll,
                    0.0,
                    config.max_kick_angle_change,
                ]
            )
            assert self.params.shape == (N_PARAMS,)
        self.params[PARAM_DIRECTION] = direction
        out = np.empty(self.model.shape[0])
        position_fit_kernel(
            self.model,
            np.array(new, dtype=np.float64).reshape(-1, 3),
            self.params,
            self.ratio,
            self.n_samples,
            out,
        )
        self.n_samples = end
        return out


class PassTracker:
    """Tracks our passes from observed frames (spec §11); see the module docstring.

    Args:
        field: the field (for zones and the out check).
        config: tracker parameters.
        ball_params: the ball model used to predict each plan's trajectory.
        statistics: where finished passes are counted (optional).
    """

    def __init__(
        self,
        field: Field,
        config: TrackingConfig | None = None,
        ball_params: BallParams | None = None,
        statistics: PassStatistics | None = None,
    ) -> None:
        self.field = field
        self.config = config or TrackingConfig()
        self.ball_params = ball_params or BallParams()
        self.statistics = statistics
        self.zones = ZoneGrid(field)
        self.reset()

    def reset(self) -> None:
        """Forget the buffer, the ongoing pass and the last frame (not the statistics)."""
        self._buffer: list[tuple[float, Pass]] = []
        self._kick_buffer: list[Pass] = []
        self._kick: KickEvent | None = None
        self._samples: list[tuple[float, float, float]] = []
        self._position_fit: _PositionFit | None = None
        # (kick buffer, current plan, n_ours) -> (considered plans, which of them is current)
        self._considered: tuple[list[Pass], Pass | None, int, list[Pass], list[bool]] | None = None
        self._kickers: tuple[WorldState, list[tuple[float, float]]] | None = None
        self._ongoing: _Ongoing | None = None
        self._prev_ball: tuple[float, float, float, float, float] | None = None

    @property
    def ongoing(self) -> Pass | None:
        """The pass currently believed to be in progress."""
        return self._ongoing.pass_ if self._ongoing else None

    @property
    def last_kick(self) -> KickEvent | None:
        """The last detected kick (cleared when its pass ends)."""
        return self._kick

    # ------------------------------------------------------------------ frame update
    def update(self, world: WorldState, planned: Pass | None = None) -> list[TrackedPass]:
        """Process one observed frame; return the passes that ended in it.

        Args:
            world: the observed world in our attacking frame (``world.time`` increasing).
            planned: the pass we intend to play this frame (``None`` if none).
        """
        finished: list[TrackedPass] = []
        now = world.time
        self._fill_buffer(world, planned, now)
        kick = self._detect_kick(world)
        if self._ongoing is not None:
            ended = self._check_end(world, new_kick=kick)
            if ended is not None:
                finished.append(ended)
        if kick is not None:
            self._start_kick(kick)
        if self._kick is not None:
            self._samples.append((now, float(world.ball_pos[0]), float(world.ball_pos[1])))
            self._match(world)
            if self._ongoing is not None:
                self._update_line_reached(world)
        self._prev_ball = (
            now,
            float(world.ball_pos[0]),
            float(world.ball_pos[1]),
            float(world.ball_vel[0]),
            float(world.ball_vel[1]),
        )
        if self.statistics is not None:
            for tracked in finished:
                if self._counts(tracked, world):
                    self.statistics.record(tracked)
        return finished

    def _counts(self, tracked: TrackedPass, world: WorldState) -> bool:
        # spec §12.1 store(): a pass whose source is still next to the ball was probably blocked
        # right at the kick and tells nothing about the plan.
        src = np.array(tracked.pass_.source)
        return bool(
            np.linalg.norm(src - world.ball_pos) >= self.config.filter_blocked_passes_min_dist
        )

    def _fill_buffer(self, world: WorldState, planned: Pass | None, now: float) -> None:
        c = self.config
        self._buffer = [(t, p) for t, p in self._buffer if now - t <= c.pass_buffer_horizon]
        if planned is None or not 0 <= planned.shooter < world.n_ours:
            return
        assert world.our_orientation is not None
        direction = np.arctan2(planned.kick_vel[1], planned.kick_vel[0])
        error = _abs_angle(direction - world.our_orientation[planned.shooter])
        if error >= c.max_shooter_orientation_error:
            return
        # (``is`` first: a plan usually stays the same object from frame to frame, and the
        # dataclass comparison of two passes costs more than the rest of this method)
        self._buffer = [(t, p) for t, p in self._buffer if p is not planned and p != planned]
        self._buffer.append((now, planned))
        self._buffer = self._buffer[-c.max_passes_to_remember :]

    def _detect_kick(self, world: WorldState) -> KickEvent | None:
        # Every frame: plain floats (``tolist``) into the same numpy functions as on the
        # arrays (np.hypot, np.arctan2 on Python floats give the same bits), no small arrays.
        c = self.config
        if self._prev_ball is None or world.n_ours == 0:
            return None
        vx, vy = world.ball_vel.tolist()
        speed = float(np.hypot(vx, vy))
        if speed < c.min_kick_velocity:
            return None
        t_prev, px, py, pvx, pvy = self._prev_ball
        prev_speed = float(np.hypot(pvx, pvy))
        jumped = speed - prev_speed >= c.kick_speed_jump
        if not jumped and prev_speed > 1e-6:
            turn = _abs_angle(float(np.arctan2(vy, vx)) - float(np.arctan2(pvy, pvx)))
            jumped = turn >= c.kick_direction_jump
        if not jumped:
            return None
        # the ball was at the kicker one frame ago: look at the previous ball position
        k, d_k = _nearest(world.our_pos, px, py)
        if d_k > c.kick_robot_distance:
            return None
        if world.n_theirs:
            _, d_theirs = _nearest(world.their_pos, px, py)
            if d_theirs < d_k:
                return None  # an opponent touched the ball, not our kick
        return KickEvent(time=float(t_prev), kicker=k, pos=(float(px), float(py)), vel=(vx, vy))

    def _start_kick(self, kick: KickEvent) -> None:
        self._kick = kick
        self._samples = [(kick.time, kick.pos[0], kick.pos[1])]
        # the plans made before the kick are the candidates; later plans are irrelevant to it
        self._kick_buffer = [p for _, p in self._buffer]
        self._position_fit = None
        self._ongoing = None

    def _fit_scores(self, passes: list[Pass], world: WorldState) -> FloatArray:
        """Spec §11 step 4 angle score, combined with the position score of the plan's model.

        Incremental: the plans' models and the scores of earlier samples are cached per kick
        (:class:`_PositionFit`), so a frame scores only its new sample (one kernel call).
        """
        assert self._kick is not None
        c = self.config
        fit_cache = self._position_fit
        if fit_cache is None or not fit_cache.matches(passes, self._kick):
            fit_cache = self._position_fit = _PositionFit(passes, self._kick, self.ball_params)
        bx, by = world.ball_pos.tolist()
        kx, ky = self._kick.pos
        tx, ty = bx - kx, by - ky
        if np.hypot(tx, ty) > 0.05:
            direction = float(np.arctan2(ty, tx))
        else:
            direction = float(np.arctan2(self._kick.vel[1], self._kick.vel[0]))
        return fit_cache.scores(self._samples, direction, c)

    def _match(self, world: WorldState) -> None:
        assert self._kick is not None
        c = self.config
        current = self._ongoing.pass_ if self._ongoing else None
        cached = self._considered
        if (
            cached is not None
            and cached[0] is self._kick_buffer
            and cached[1] is current
            and cached[2] == world.n_ours
        ):
            # same candidates as last frame (the usual case during a pass): the same list
            # object, which also lets _fit_scores reuse its per-kick cache
            considered, is_current = cached[3], cached[4]
        else:
            considered = list(self._kick_buffer)
            if current is not None and current not in considered:
                considered.append(current)
            considered = [p for p in considered if 0 <= p.receiver < world.n_ours]
            is_current = [p == current for p in considered]
            self._considered = (self._kick_buffer, current, world.n_ours, considered, is_current)
        if not considered:
            return
        raw_fit = self._fit_scores(considered, world).tolist()
        # (per frame, on a handful of plans: Python floats, the same values as np.where /
        # np.minimum / np.argmax on the arrays; ties go to the first, as argmax)
        if current is not None:
            hyst = c.keep_current_pass_hyst
            fit = [
                min(f + hyst if cur else f, 1.0) for f, cur in zip(raw_fit, is_current, strict=True)
            ]
        else:
            fit = [min(f, 1.0) for f in raw_fit]
        age = world.time - self._kick.time
        if age > c.min_kick_fit_age:
            best = _first_argmax(fit)
            accept = fit[best] > c.min_fit_score
        else:
            # within the maximum angle change: the fit without the current pass's bonus
            aligned = [p for p, f in zip(considered, raw_fit, strict=True) if f > 0.0]
            avg = np.mean([p.target for p in aligned], axis=0) if aligned else np.zeros(2)
            dists = np.array(
                [np.hypot(p.target[0] - avg[0], p.target[1] - avg[1]) for p in considered]
            )
            # among the plans closest to the average target (e.g. a straight and a chip pass to
            # the same point) the better fit wins, not the first one in the buffer
            closest = dists <= dists.min() + 0.01
            best = int(np.argmax(np.where(closest, fit, -np.inf)))
            early = c.min_kick_fit_age * 0.3
            accept = age < early or fit[best] > c.min_fit_score + 0.2 * float(
                relative(age, early, c.min_kick_fit_age)
            )
        if not accept:
            self._ongoing = None
            return
        chosen = considered[best]
        if self._ongoing is not None and self._ongoing.pass_ == chosen:
            self._ongoing.fit = float(fit[best])
            return
        zo, zt = (int(z) for z in self.zones.zone_of(np.array([chosen.source, chosen.target])))
        if zo == NO_ZONE or zt == NO_ZONE:
            # spec §11 step 7: without zones keep the previous ongoing pass
            if self._ongoing is None:
                self._ongoing = _Ongoing(chosen, self._kick, float(fit[best]), zo, zt)
            return
        self._ongoing = _Ongoing(chosen, self._kick, float(fit[best]), zo, zt)

    def _update_line_reached(self, world: WorldState) -> None:
        assert self._ongoing is not None
        c = self.config
        og = self._ongoing
        if og.line_reached:
            return
        r = og.pass_.receiver
        kicker = np.array(self._our_kickers(world)[r])
        ball = world.ball_pos
        v = world.ball_vel
        speed = float(np.hypot(v[0], v[1]))
        if speed < 1e-6:
            return
        u = v / speed
        along = float(np.dot(kicker - ball, u))
        rel = kicker - ball
        lateral = abs(float(u[0] * rel[1] - u[1] * rel[0]))
        robot_speed = float(np.hypot(*world.our_vel[r]))
        remaining = float(np.hypot(*(np.array(og.pass_.target) - ball)))
        time_left = remaining / max(speed, 1e-6)
        if (
            along >= 0
            and lateral < ROBOT_RADIUS
            and robot_speed < c.max_vel_to_receive
            and time_left > c.time_receiver_has_to_arrive_before
        ):
            og.line_reached = True

    def _our_kickers(self, world: WorldState) -> list[tuple[float, float]]:
        """``world.kicker_pos(ours=True)`` as n (x, y) float pairs, once per frame: the same
        operations element by element (numpy's cos / sin of the orientations, then
        ``pos + offset * (cos, sin)``), without the (n, 2) stack."""
        if self._kickers is None or self._kickers[0] is not world:
            ori = world.our_orientation
            assert ori is not None
            offset = world.our_limits.center_to_dribbler
            kickers = [
                (px + offset * c, py + offset * s)
                for (px, py), c, s in zip(
                    world.our_pos.tolist(), np.cos(ori).tolist(), np.sin(ori).tolist(), strict=True
                )
            ]
            self._kickers = (world, kickers)
        return self._kickers[1]

    # ------------------------------------------------------------------ end of a pass
    def _contact(self, world: WorldState, exclude_shooter: int | None) -> tuple[str, int] | None:
        c = self.config
        if world.ball_z > c.max_contact_height:
            return None
        bx, by = world.ball_pos.tolist()
        i_ours, d_ours = _nearest(self._our_kickers(world), bx, by, exclude=exclude_shooter)
        best: tuple[str, int] | None = None
        best_d = math.inf
        if d_ours < c.contact_distance_ours:
            best, best_d = ("ours", i_ours), d_ours
        if world.n_theirs:
            i, d_theirs = _nearest(world.their_pos, bx, by)
            if d_theirs < c.contact_distance_theirs and (
                d_theirs - (c.contact_distance_theirs - c.contact_distance_ours) < best_d
            ):
                best = ("theirs", i)
        return best

    def _ball_inside(self, world: WorldState) -> bool:
        """``field.is_inside(world.ball_pos)`` (inclusive) in floats."""
        r = self.field.rect
        x, y = world.ball_pos.tolist()
        return bool(r.x_min <= x <= r.x_max and r.y_min <= y <= r.y_max)

    def _ball_disturbed(self, world: WorldState) -> bool:
        """Whether the observed ball changed its motion since the last frame (a touch): slowed
        down by more than ``touch_speed_drop``, turned by more than ``touch_direction_change``,
        or is nearly at rest. A ball that merely rolls past a robot is not disturbed."""
        c = self.config
        if self._prev_ball is None:
            return True
        v, pv = world.ball_vel, np.array(self._prev_ball[3:])
        speed, prev_speed = float(np.hypot(*v)), float(np.hypot(*pv))
        if speed < c.touch_min_speed or prev_speed < 1e-6:
            return True
        if speed < (1.0 - c.touch_speed_drop) * prev_speed:
            return True
        turn = _abs_angle(np.arctan2(v[1], v[0]) - np.arctan2(pv[1], pv[0]))
        return turn > c.touch_direction_change

    def _check_end(self, world: WorldState, new_kick: KickEvent | None) -> TrackedPass | None:
        assert self._ongoing is not None
        c = self.config
        og = self._ongoing
        p = og.pass_
        now = world.time
        age = now - og.kick.time
        shooter_free = age < c.shooter_release_time
        contact = self._contact(world, exclude_shooter=og.kick.kicker if shooter_free else None)
        # Only the intended receiver's dribbler ends a pass by proximity alone; any other robot
        # has to actually touch the ball (its motion changes), since a pass often rolls past an
        # opponent or a teammate within a few centimetres.
        bystander = contact is not None and contact != ("ours", p.receiver) and new_kick is None
        if bystander and not self._ball_disturbed(world):
            contact = None
        if new_kick is not None and contact is None:
            contact = ("ours", new_kick.kicker)
        outcome: PassOutcome | None = None
        if contact is not None:
            team, idx = contact
            if team == "theirs":
                outcome = PassOutcome.INTERCEPTED
            elif idx == og.kick.kicker and idx != p.receiver:
                outcome = None if shooter_free else PassOutcome.WRONG_RECEIVER
            elif idx != p.receiver:
                outcome = PassOutcome.WRONG_RECEIVER
            else:
                outcome = self._judge_reception(world, p, og.kick.time)
        elif not self._ball_inside(world):
            outcome = PassOutcome.OUT
        elif world.ball_speed < c.stopped_speed and age > c.min_kick_fit_age:
            outcome = PassOutcome.STOPPED
        elif age > p.duration + c.timeout_after_duration:
            outcome = PassOutcome.TIMEOUT
        if outcome is None:
            return None
        self._ongoing = None
        self._kick = None
        self._kick_buffer = []
        return TrackedPass(
            pass_=p,
            kick_time=og.kick.time,
            end_time=now,
            kicker=og.kick.kicker,
            outcome=outcome,
            origin_zone=og.origin_zone,
            target_zone=og.target_zone,
            line_reached_on_time=og.line_reached,
            fit_score=og.fit,
            end_robot=contact,
        )

    def _judge_reception(self, world: WorldState, p: Pass, kick_time: float) -> PassOutcome:
        """Spec §11 success test for a ball at the planned receiver."""
        c = self.config
        r = p.receiver
        if float(np.hypot(*(world.our_pos[r] - np.array(p.target)))) >= c.success_target_distance:
            return PassOutcome.MISSED_TARGET
        late = world.time - (kick_time + p.duration)
        if late >= c.success_time_tolerance:
            return PassOutcome.TOO_LATE
        if late <= -c.success_time_tolerance:
            return PassOutcome.TOO_EARLY
        return PassOutcome.SUCCESS


def is_redirect(p: Pass) -> bool:
    """Whether the pass is to be redirected by its receiver."""
    return p.receive_mode is ReceiveMode.REDIRECT


def summarise(tracked: Iterable[TrackedPass]) -> dict[str, int]:
    """Counts of outcomes, for reports."""
    counts: dict[str, int] = {}
    for t in tracked:
        counts[t.outcome.value] = counts.get(t.outcome.value, 0) + 1
    return counts


__all__ = [
    "KickEvent",
    "PassOutcome",
    "PassStatistics",
    "PassTracker",
    "TrackedPass",
    "TrackingConfig",
    "summarise",
]

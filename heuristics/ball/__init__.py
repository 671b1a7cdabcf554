"""Calibrated ball model (spec §2, §3): flat two-phase ball, chipped ball with hops, inverses.

SI units throughout (m, s, m/s, m/s², rad, rad/s); the spec's mm figures are converted here.

Batch convention (docs/internals.md, "ball.py — batch convention"). Both trajectory classes
accept a *batch* of initial states: ``pos`` of shape ``(*B, 2)`` (chip ``from_state``: ``(*B, 3)``)
and ``vel`` of shape ``(*B, 2)`` (chip: ``(*B, 3)``); the inputs broadcast against each other and
``B = ()`` is the single-trajectory case. Every query broadcasts its argument (``t``, ``d``, ``v``)
against ``B`` with numpy rules:

* ``pos_at(t)``, ``vel_at(t)``, ``acc_at(t)``: ``broadcast(t.shape, B) + (2,)`` (chip: ``+ (3,)``);
* ``spin_at(t)``: ``broadcast(t.shape, B) + (2,)``; ``abs_vel_at(t)``, ``dist_at(t)``,
  ``is_interceptable_at(t)``, ``is_rolling_at(t)``: ``broadcast(t.shape, B)``;
* ``time_by_dist(d)``, ``abs_vel_by_dist(d)``: ``broadcast(d.shape, B)``; ``time_by_vel(v)``:
  ``broadcast(v.shape, B)``;
* properties ``time_at_rest (*B,)``, ``final_pos (*B, 2)`` (chip ``(*B, 3)``), chip
  ``touchdown_locations (*B, n_hops, 2)`` (NaN padding);
* segments (``travel_segments``, ``rolling_segment``, ``interceptable_segments(height)``) are a
  :class:`TrajectorySegments`: ``times (*B, k, 2)`` = (t_start, t_end), ``points (*B, k, 2, 2)``
  = (start xy, end xy), ``count (*B,)``; valid entries first, NaN padding.

To evaluate ``n`` trajectories at ``m`` times each, build the batch with ``B = (n, 1)`` and pass
``t`` of shape ``(m,)`` (same times for all) or ``(n, m)``. Scalar results are 0-d arrays.
Times may be ±inf (t < 0 gives the initial state with zero acceleration, t = inf the rest
state); NaN and negative distances or speeds raise ``ValueError``.

The flat model is evaluated without any Python loop. The chip model precomputes, per trajectory, a
padded hop table of shape ``(*B, n_hops)`` with a loop over the hop index only (a handful of
hops); queries then gather from that table.

Also here: single-ball factories :func:`trajectory_from_kick`, :func:`trajectory_from_state`
(spec §3.5) and the consultant inverses (spec §2.4, §3.4), vectorised over their array
arguments: ``flat_kick_speed_for_dist``, ``flat_time_for_kick``, ``flat_vel_for_kick``,
``flat_vel_for_kick_by_time``, ``chip_kick_vel``, ``chip_kick_speed_for_touchdown``,
``chip_kick_speed_for_peak_height``, ``chip_time_for_kick``, ``chip_vel_for_kick``,
``chip_vel_for_kick_by_time``, ``chip_min_distance_over``, ``chip_max_distance_over``.

Conventions kept from the reference model (spec Decision 2): the flat-ball switch from sliding to
rolling is derived from the inertia distribution (not from the unused ``kSwitch`` 0.64), chip
``abs_vel`` means the horizontal (xy) speed, and the acceleration reported after the ball came to
rest is the rolling deceleration vector (the direction of the last motion).

Numerical conventions of our own (not quirks, just cleaner numerics than the reference):

* the inverses use the cancellation-free form ``t = 2d / (v + sqrt(v² + 2ad))`` and omit the
  reference's ``+1e-6 s`` nudge of rolling-phase times and its snap of rolling times below 1 ms
  to 0, so that ``time_by_dist(dist_at(t)) == t`` up to rounding (the spec's reference times in
  the rolling phase are therefore 1 µs larger than ours; the tests account for it explicitly);
* a distance counts as reachable up to 1 nm beyond the rest distance (``_DIST_TOL``) so that the
  rest point itself is not reported unreachable because of rounding.
"""

from __future__ import annotations

from heuristics.ball._common import DEFAULT_CHIP_ANGLE, BallParams, TrajectorySegments
from heuristics.ball.chip import ChipBallTrajectory
from heuristics.ball.flat import FlatBallTrajectory
from heuristics.ball.inverses import (
    chip_kick_speed_for_peak_height,
    chip_kick_speed_for_touchdown,
    chip_kick_vel,
    chip_max_distance_over,
    chip_min_distance_over,
    chip_time_for_kick,
    chip_vel_for_kick,
    chip_vel_for_kick_by_time,
    flat_kick_speed_for_dist,
    flat_time_for_kick,
    flat_vel_for_kick,
    flat_vel_for_kick_by_time,
    trajectory_from_kick,
    trajectory_from_state,
)

__all__ = [
    "DEFAULT_CHIP_ANGLE",
    "BallParams",
    "ChipBallTrajectory",
    "FlatBallTrajectory",
    "TrajectorySegments",
    "chip_kick_speed_for_peak_height",
    "chip_kick_speed_for_touchdown",
    "chip_kick_vel",
    "chip_max_distance_over",
    "chip_min_distance_over",
    "chip_time_for_kick",
    "chip_vel_for_kick",
    "chip_vel_for_kick_by_time",
    "flat_kick_speed_for_dist",
    "flat_time_for_kick",
    "flat_vel_for_kick",
    "flat_vel_for_kick_by_time",
    "trajectory_from_kick",
    "trajectory_from_state",
]

# pickles and reprs keep naming the public module, as before the split into submodules
for _cls in (BallParams, TrajectorySegments, ChipBallTrajectory, FlatBallTrajectory):
    _cls.__module__ = __name__
del _cls

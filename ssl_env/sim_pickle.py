"""Pickling support of the simulation: the pymunk joints' accumulated impulses (their
solver warm start), which pymunk itself neither exposes nor pickles."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import pymunk
from pymunk._chipmunk_cffi import ffi as _ffi

# The accumulated impulse of a pivot / gear joint (its solver warm start) lives in the C struct
# only: pymunk exposes its length (Constraint.impulse) but neither reads nor pickles the value.
# It is read and written as doubles at fixed offsets into the struct (Munk2D's cpPivotJoint:
# header, anchorA, anchorB, r1, r2, k, jAcc; cpGearJoint: header, phase, ratio, ratio_inv,
# iSum, bias, jAcc). _joint_layout_ok checks these offsets against the public accessors of a
# probe, so a pymunk with another layout restores no impulses instead of corrupting memory.
_PIVOT_IMPULSE = (25, 26)
_GEAR_IMPULSE = (18,)
_JOINT_LAYOUT: list[bool] = []
"""Memo of :func:`_joint_layout_ok` (empty until the first check)."""


def _impulse_slots(joint: pymunk.Constraint) -> tuple[Any, tuple[int, ...]]:
    doubles = _ffi.cast("double *", joint._constraint)
    return doubles, (_PIVOT_IMPULSE if isinstance(joint, pymunk.PivotJoint) else _GEAR_IMPULSE)


def _joint_layout_ok() -> bool:
    """Whether the struct offsets above match this pymunk: a probe pivot and gear joint, after
    a few steps, must show their anchors / phase and ratio, max force and impulse there."""
    if not _JOINT_LAYOUT:
        space = pymunk.Space()
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        body = pymunk.Body(1.0, 1.0)
        pivot = pymunk.PivotJoint(control, body, (1.25, -0.5), (0.375, 2.0))
        gear = pymunk.GearJoint(control, body, 0.625, 1.5)
        for joint in (pivot, gear):
            joint.max_force, joint.max_bias = 75.0, 0.0
        space.add(control, body, pivot, gear)
        control.velocity, control.angular_velocity = (1.0, -2.0), 3.0
        for _ in range(3):
            space.step(1.0 / 480.0)
        p, p_at = _impulse_slots(pivot)
        g, g_at = _impulse_slots(gear)
        _JOINT_LAYOUT.append(
            [p[i] for i in range(13, 17)] == [1.25, -0.5, 0.375, 2.0]
            and [g[13], g[14]] == [0.625, 1.5]
            and p[6] == g[6] == 75.0
            and pivot.impulse > 0.0
            and math.sqrt(p[p_at[0]] ** 2 + p[p_at[1]] ** 2) == pivot.impulse
            and gear.impulse > 0.0
            and abs(g[g_at[0]]) == gear.impulse
        )
    return _JOINT_LAYOUT[0]


def joint_impulses(space: pymunk.Space) -> list[tuple[float, ...]] | None:
    """The accumulated impulses of the space's joints in order (``None`` if unreadable)."""
    if not _joint_layout_ok():
        return None
    out = []
    for joint in space.constraints:
        doubles, at = _impulse_slots(joint)
        out.append(tuple(float(doubles[i]) for i in at))
    return out


def set_joint_impulses(space: pymunk.Space, impulses: list[tuple[float, ...]] | None) -> None:
    joints = space.constraints
    if impulses is None or not _joint_layout_ok() or len(impulses) != len(joints):
        return
    for joint, values in zip(joints, impulses, strict=True):
        doubles, at = _impulse_slots(joint)
        for i, value in zip(at, values, strict=True):
            doubles[i] = value


def joint_impulses_of(pivot: pymunk.PivotJoint, gear: pymunk.GearJoint) -> list[float]:
    """One robot's pivot (x, y) and gear accumulated impulses [N s] (zeros if unreadable)."""
    if not _joint_layout_ok():
        return [0.0, 0.0, 0.0]
    out = []
    for joint in (pivot, gear):
        doubles, at = _impulse_slots(joint)
        out += [float(doubles[i]) for i in at]
    return out


def set_joint_impulses_of(
    pivot: pymunk.PivotJoint, gear: pymunk.GearJoint, impulses: Sequence[float]
) -> None:
    """Set one robot's pivot (x, y) and gear accumulated impulses ``impulses`` (3,) [N s]."""
    if not _joint_layout_ok():
        return
    for joint, values in ((pivot, impulses[:2]), (gear, impulses[2:])):
        doubles, at = _impulse_slots(joint)
        for i, value in zip(at, values, strict=True):
            doubles[i] = float(value)


__all__ = ["joint_impulses", "joint_impulses_of", "set_joint_impulses", "set_joint_impulses_of"]

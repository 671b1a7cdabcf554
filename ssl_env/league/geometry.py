"""The vision geometry packet ↔ :class:`~heuristics.geometry.Field` and
:class:`~heuristics.ball.BallParams`.

Field: ``SSL_GeometryFieldSize`` gives millimetres (÷ 1000). The optional penalty-area, centre
circle, line and goal-height fields fall back to the values of the division whose length is
closest (Division A 12 m, Division B 9 m) when a packet leaves them out.

Ball models: ``SSL_BallModelStraightTwoPhase`` gives ``acc_slide`` and ``acc_roll`` [m/s²,
negative] directly and ``k_switch``, the fraction of the initial speed at which a flat kick
(without spin) starts to roll. In the project's model that fraction is ``1 / (1 + I)`` with the
inertia distribution ``I`` (:attr:`BallParams.switch_speed_ratio`), so
``inertia_distribution = 1 / k_switch − 1`` (``k_switch`` 2/3 ↔ I 0.5; the league's usual 0.64
↔ I 0.5625). ``SSL_BallModelChipFixedLoss`` maps one to one onto the three chip dampings.
``ball_radius`` [mm], when present, sets ``BallParams.radius``.
"""

from __future__ import annotations

import dataclasses

from heuristics.ball import BallParams
from heuristics.geometry import Field
from ssl_env.league.proto import ssl_vision_geometry_pb2 as geo_pb2

_MM = 1e-3


def inertia_from_k_switch(k_switch: float) -> float:
    """The inertia distribution ``I = 1 / k_switch − 1`` for ``k_switch`` in (0, 1)."""
    if not 0.0 < k_switch < 1.0:
        raise ValueError(f"k_switch must be in (0, 1), got {k_switch!r}")
    return 1.0 / k_switch - 1.0


def field_from_geometry(size: geo_pb2.SSL_GeometryFieldSize) -> Field:
    """The :class:`Field` [m] of an ``SSL_GeometryFieldSize`` [mm]; ``ValueError`` (from
    :class:`Field`) for impossible dimensions."""
    length = size.field_length * _MM
    base = Field.div_a() if abs(length - 12.0) <= abs(length - 9.0) else Field.div_b()

    def opt(name: str, default: float) -> float:
        return getattr(size, name) * _MM if size.HasField(name) else default

    return Field(
        length=length,
        width=size.field_width * _MM,
        goal_width=size.goal_width * _MM,
        goal_depth=size.goal_depth * _MM,
        penalty_area_depth=opt("penalty_area_depth", base.penalty_area_depth),
        penalty_area_width=opt("penalty_area_width", base.penalty_area_width),
        boundary_width=size.boundary_width * _MM,
        center_circle_radius=opt("center_circle_radius", base.center_circle_radius),
        goal_height=opt("goal_height", base.goal_height),
        line_thickness=opt("line_thickness", base.line_thickness),
        name="geometry",
    )


def ball_params_from_geometry(
    geometry: geo_pb2.SSL_GeometryData, base: BallParams | None = None
) -> BallParams:
    """``base`` (default :class:`BallParams`) with what the geometry's ball models and
    ``ball_radius`` say; ``ValueError`` naming the field for values the model cannot take."""
    params = BallParams() if base is None else base
    changes: dict[str, float] = {}
    if geometry.field.HasField("ball_radius"):
        changes["radius"] = geometry.field.ball_radius * _MM
    if geometry.HasField("models"):
        models = geometry.models
        if models.HasField("straight_two_phase"):
            flat = models.straight_two_phase
            changes["acc_slide"] = flat.acc_slide
            changes["acc_roll"] = flat.acc_roll
            changes["inertia_distribution"] = inertia_from_k_switch(flat.k_switch)
        if models.HasField("chip_fixed_loss"):
            chip = models.chip_fixed_loss
            changes["chip_damping_xy_first_hop"] = chip.damping_xy_first_hop
            changes["chip_damping_xy_other_hops"] = chip.damping_xy_other_hops
            changes["chip_damping_z"] = chip.damping_z
    return dataclasses.replace(params, **changes) if changes else params


def geometry_from_field(
    field: Field, ball: BallParams | None = None, camera_id: int = 0
) -> geo_pb2.SSL_GeometryData:
    """The geometry packet of ``field`` (and the ball models of ``ball``) as a simulator would
    send it: field size in mm, the outer lines, the ball models, one camera calibration."""

    def mm(metres: float) -> int:
        return round(metres * 1000.0)

    data = geo_pb2.SSL_GeometryData()
    size = data.field
    size.field_length = mm(field.length)
    size.field_width = mm(field.width)
    size.goal_width = mm(field.goal_width)
    size.goal_depth = mm(field.goal_depth)
    size.boundary_width = mm(field.boundary_width)
    size.penalty_area_depth = mm(field.penalty_area_depth)
    size.penalty_area_width = mm(field.penalty_area_width)
    size.center_circle_radius = mm(field.center_circle_radius)
    size.line_thickness = mm(field.line_thickness)
    size.goal_height = mm(field.goal_height)
    hl, hw = field.length * 500.0, field.width * 500.0
    lines = (
        ("TopTouchLine", geo_pb2.TopTouchLine, (-hl, hw), (hl, hw)),
        ("BottomTouchLine", geo_pb2.BottomTouchLine, (-hl, -hw), (hl, -hw)),
        ("LeftGoalLine", geo_pb2.LeftGoalLine, (-hl, -hw), (-hl, hw)),
        ("RightGoalLine", geo_pb2.RightGoalLine, (hl, -hw), (hl, hw)),
        ("HalfwayLine", geo_pb2.HalfwayLine, (0.0, -hw), (0.0, hw)),
        ("CenterLine", geo_pb2.CenterLine, (-hl, 0.0), (hl, 0.0)),
    )
    for name, kind, p1, p2 in lines:
        seg = size.field_lines.add()
        seg.name, seg.type, seg.thickness = name, kind, field.line_thickness * 1000.0
        seg.p1.x, seg.p1.y = p1
        seg.p2.x, seg.p2.y = p2
    arc = size.field_arcs.add()
    arc.name, arc.type = "CenterCircle", geo_pb2.CenterCircle
    arc.center.x, arc.center.y = 0.0, 0.0
    arc.radius = field.center_circle_radius * 1000.0
    arc.a1, arc.a2, arc.thickness = 0.0, 6.283185307179586, field.line_thickness * 1000.0
    calib = data.calib.add()
    calib.camera_id = camera_id
    calib.focal_length = 1000.0
    calib.principal_point_x, calib.principal_point_y = 640.0, 512.0
    calib.distortion = 0.0
    calib.q0, calib.q1, calib.q2, calib.q3 = 1.0, 0.0, 0.0, 0.0
    calib.tx, calib.ty, calib.tz = 0.0, 0.0, 4000.0
    if ball is not None:
        size.ball_radius = ball.radius * 1000.0
        flat = data.models.straight_two_phase
        flat.acc_slide, flat.acc_roll = ball.acc_slide, ball.acc_roll
        flat.k_switch = ball.switch_speed_ratio
        chip = data.models.chip_fixed_loss
        chip.damping_xy_first_hop = ball.chip_damping_xy_first_hop
        chip.damping_xy_other_hops = ball.chip_damping_xy_other_hops
        chip.damping_z = ball.chip_damping_z
    return data


__all__ = [
    "ball_params_from_geometry",
    "field_from_geometry",
    "geometry_from_field",
    "inertia_from_k_switch",
]

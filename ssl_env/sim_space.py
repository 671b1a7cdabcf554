"""The pymunk space of the simulation: field walls, goal walls, the ball and the robots (a
circle cut flat at the dribbler, driven through force-limited joints by a kinematic control
body each; see :mod:`ssl_env.physics`)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pymunk

from heuristics.geometry import Field
from ssl_env.sim_types import (
    _BALL_FILTERS,
    _CT_BALL,
    _CT_ROBOT,
    _GOAL_FILTER,
    _ROBOT_FILTER,
    _WALL_FILTER,
    _WALL_THICKNESS,
    SOLVER_ITERATIONS,
    FloatArray,
    PhysicsConfig,
)


class BuiltSpace(NamedTuple):
    """A new space and its bodies (robots by global index, blue first)."""

    space: pymunk.Space
    ball: pymunk.Body
    ball_shape: pymunk.Circle
    robots: list[pymunk.Body]
    controls: list[pymunk.Body]
    shape_robot: dict[pymunk.Shape, int]
    joints: list[tuple[pymunk.PivotJoint, pymunk.GearJoint]]
    """Each robot's pivot (velocity) and gear (rotation) joint to its control body."""


def build_space(
    field: Field, cfg: PhysicsConfig, front: FloatArray, max_brk: float, max_alpha: float
) -> BuiltSpace:
    """The space for robots with dribbler distances ``front`` (n,) [m]; the joints' force and
    torque limits follow the largest braking ``max_brk`` [m/s²] and angular acceleration
    ``max_alpha`` [rad/s²] of any robot. The env adds the ball-robot collision handlers."""
    space = pymunk.Space()
    space.iterations = SOLVER_ITERATIONS
    space.collision_slop = 0.0005
    # pymunk's default pushes overlaps apart by ~10 % per 1/60 s; resolve 30 % per step
    space.collision_bias = 0.7 ** (1.0 / cfg.substep_dt)
    space.sleep_time_threshold = float("inf")
    static = space.static_body
    walls = field.rect_with_boundary
    t = _WALL_THICKNESS
    x0, x1, y0, y1 = walls.x_min - t, walls.x_max + t, walls.y_min - t, walls.y_max + t
    shapes: list[pymunk.Shape] = []
    for a, b in (
        ((x0, y0), (x1, y0)),
        ((x1, y0), (x1, y1)),
        ((x1, y1), (x0, y1)),
        ((x0, y1), (x0, y0)),
    ):
        seg = pymunk.Segment(static, a, b, t)
        seg.elasticity = cfg.ball_wall_restitution
        seg.friction = 0.0
        seg.filter = _WALL_FILTER
        shapes.append(seg)
    gw, gd, hl, gt = (
        field.goal_width / 2,
        field.goal_depth,
        field.half_length,
        0.01,
    )
    for s in (1.0, -1.0):
        xg0, xg1 = s * hl, s * (hl + gd + gt)
        for a, b in (
            ((xg0, gw + gt), (xg1, gw + gt)),
            ((xg0, -gw - gt), (xg1, -gw - gt)),
            ((xg1, gw + gt), (xg1, -gw - gt)),
        ):
            seg = pymunk.Segment(static, a, b, gt)
            seg.elasticity = cfg.ball_goal_restitution
            seg.friction = 0.0
            seg.filter = _GOAL_FILTER
            shapes.append(seg)
    space.add(*shapes)

    r = cfg.ball.radius
    ball = pymunk.Body(cfg.ball_mass, float("inf"))
    ball_shape = pymunk.Circle(ball, r)
    ball_shape.elasticity = 1.0
    ball_shape.friction = 0.0
    ball_shape.collision_type = _CT_BALL
    ball_shape.filter = _BALL_FILTERS[0]
    space.add(ball, ball_shape)

    moment = pymunk.moment_for_circle(cfg.robot_mass, 0.0, cfg.robot_radius)
    force = cfg.robot_mass * max_brk * cfg.robot_max_force_factor
    torque = moment * max_alpha * cfg.robot_max_force_factor
    robots: list[pymunk.Body] = []
    controls: list[pymunk.Body] = []
    shape_robot: dict[pymunk.Shape, int] = {}
    joints: list[tuple[pymunk.PivotJoint, pymunk.GearJoint]] = []
    verts = {f: _robot_vertices(cfg.robot_radius, f) for f in set(front.tolist())}
    for g in range(len(front)):
        body = pymunk.Body(cfg.robot_mass, moment)
        shape = pymunk.Poly(body, verts[float(front[g])])
        shape.elasticity = cfg.ball_robot_restitution
        shape.friction = 0.2
        shape.collision_type = _CT_ROBOT
        shape.filter = _ROBOT_FILTER
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        pivot = pymunk.PivotJoint(control, body, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias = 0.0
        pivot.max_force = force
        gear = pymunk.GearJoint(control, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = torque
        space.add(body, shape, control, pivot, gear)
        robots.append(body)
        controls.append(control)
        shape_robot[shape] = g
        joints.append((pivot, gear))
    return BuiltSpace(space, ball, ball_shape, robots, controls, shape_robot, joints)


def _robot_vertices(radius: float, front: float, n_arc: int = 15) -> list[tuple[float, float]]:
    """Convex outline of a robot: a circle of ``radius`` cut flat at ``x = front``."""
    phi0 = math.acos(front / radius)
    return [
        (radius * math.cos(phi), radius * math.sin(phi))
        for phi in np.linspace(phi0, 2 * math.pi - phi0, n_arc)
    ]


__all__ = ["BuiltSpace", "build_space"]

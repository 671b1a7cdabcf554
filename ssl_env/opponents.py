"""Scripted opponent profiles (issue 4), mixed per scenario by role.

A profile maps the world (in the opponents' own attacking frame: they defend −x there) to one
robot's command. Profiles:

* ``interceptor``: goes for a rolling ball at its earliest reachable interception point
  (:func:`ssl_env.skills.intercept_ball`), presses a ball carrier from the goal side, fetches
  a loose ball.
* ``passive``: holds its home position (where it stood on the first frame); goes for the ball
  only when it comes within ``passive_challenge_radius``, so it rarely challenges a pass.
* ``marker``: man-to-man on the other team's receivers (not the passer or their keeper):
  stands ``marking_distance`` from its man towards the ball (in the passing lane) and
  intercepts a ball rolling towards its man; without a man it plays zone.
* ``zone``: stands on the line between the ball and its own goal at its zone's distance
  (``zone_distances``); intercepts a rolling ball passing close by.
* ``keeper``: on an arc in front of its goal between ball and goal centre; blocks the ball's
  path when it rolls towards the goal; clears a slow ball in its own penalty area.
* ``anticipating`` (issue 14): reads the observed ball carrier (position, orientation, the ball
  at its dribbler) and stands in the most likely pass lanes before the kick: the lanes to the
  receivers the carrier faces within ``anticipation_cone``, most aligned first (one defender per
  lane, nearest first; spare defenders cut the other lanes by alignment); after the kick it goes
  for the ball at its earliest reachable interception point. It sees only the observed world and
  moves within the same robot limits as every opponent (``opponent_speed`` scales them).

Whoever has the ball shoots at the goal when within 5 m, else chips it forward (the keeper
chips it to a side of the halfway line). At the team's own restart the nearest field player
takes it; during the other team's restart everybody keeps ``restart_distance`` from the ball.
A robot that has just kicked does not chase its own kick (double touch).

:class:`OpponentTeam` assigns a profile per robot (``roles``) and produces the whole team's
commands each frame; ``profile_override`` replaces every non-keeper role. The ``rng`` argument
is accepted for profiles with random choices; the built-in ones are deterministic.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS
from heuristics.passes import KickType
from heuristics.validation import check_numbers
from heuristics.world import GameState, WorldState
from ssl_env import skills
from ssl_env.physics import RobotCommand
from ssl_env.skills import SkillConfig

FloatArray = NDArray[np.float64]

PROFILES: tuple[str, ...] = ("interceptor", "passive", "marker", "zone", "keeper", "anticipating")
"""Names of the scripted profiles."""


@dataclass(frozen=True)
class OpponentConfig:
    """Opponent behaviour parameters (SI units).

    Attributes:
        rolling_speed: a ball faster than this counts as rolling [m/s].
        passive_challenge_radius: a passive robot goes for the ball only this close [m].
        marking_distance: marker's distance from its man towards the ball [m].
        zone_distances: distances from the own goal centre of the zone defenders [m].
        zone_lane_radius: a zone defender intercepts a rolling ball passing this close [m].
        keeper_radius: keeper's arc radius around the goal centre [m].
        press_distance: how close pressers stand off a ball carrier [m].
        restart_distance: distance kept from the ball during the other team's restarts [m].
        shot_speed: kick speed of a shot at the goal by a ball-carrying opponent [m/s].
        clear_speed: chip speed of a clearance (keeper, or far from the goal) [m/s].
        anticipation_cone: half-angle around the carrier's orientation within which a receiver
            counts as a likely target (``anticipating``) [rad].
        lane_passer_distance: an ``anticipating`` defender cuts a lane at least this far from
            the carrier (at most half the lane) [m].
        lane_receiver_distance: ... and at least this far before the receiver [m].
        skills: skill parameters.
    """

    rolling_speed: float = 0.3
    passive_challenge_radius: float = 0.4
    marking_distance: float = 0.4
    zone_distances: tuple[float, ...] = (2.5, 3.5, 4.5)
    zone_lane_radius: float = 0.6
    keeper_radius: float = 0.5
    press_distance: float = 0.25
    restart_distance: float = 0.6
    shot_speed: float = 6.0
    clear_speed: float = 4.5
    anticipation_cone: float = math.pi / 4
    lane_passer_distance: float = 0.6
    lane_receiver_distance: float = 0.4
    skills: SkillConfig = field(default_factory=SkillConfig)

    def __post_init__(self) -> None:
        check_numbers(
            self,
            ">= 0",
            (
                "rolling_speed",
                "passive_challenge_radius",
                "marking_distance",
                "zone_lane_radius",
                "keeper_radius",
                "press_distance",
                "restart_distance",
                "shot_speed",
                "clear_speed",
                "lane_passer_distance",
                "lane_receiver_distance",
            ),
        )
        if not self.zone_distances or min(self.zone_distances) <= 0:
            raise ValueError("OpponentConfig.zone_distances must be positive distances [m]")
        if not 0.0 < self.anticipation_cone <= math.pi:
            raise ValueError(
                f"OpponentConfig.anticipation_cone must be in (0, pi] [rad], "
                f"got {self.anticipation_cone!r}"
            )


@dataclass(frozen=True)
class TeamContext:
    """Per-frame data shared by the profiles of one team.

    Attributes:
        config: opponent parameters.
        marks: robot → index of the other team's robot it marks (markers only).
        zone_index: robot → its index among the zone defenders.
        home: (n, 2) home positions (where the robots stood on the first frame) [m].
        carrier: index of the other team's robot that has the ball at its dribbler, or None.
        ball_speed: ``world.ball_speed`` of the frame [m/s] (computed once for all profiles),
            or ``None`` to compute it from the world.
        lanes: ``anticipating`` robot → the (2,) point [m] where it cuts its pass lane this
            frame (:func:`lane_cuts` for the whole team; a robot missing has no lane left), or
            ``None`` (not computed: each robot computes its own as if it were the team's only
            anticipating defender).
    """

    config: OpponentConfig
    marks: Mapping[int, int]
    zone_index: Mapping[int, int]
    home: FloatArray
    carrier: int | None
    ball_speed: float | None = None
    lanes: Mapping[int, FloatArray] | None = None


class Profile(Protocol):
    """One robot's behaviour: ``(world, robot, ctx, rng) -> command`` (team frame)."""

    def __call__(
        self, world: WorldState, robot: int, ctx: TeamContext, rng: np.random.Generator
    ) -> RobotCommand: ...


# ------------------------------------------------------------------------------ helpers
def _angle(v: FloatArray) -> float:
    return math.atan2(float(v[1]), float(v[0]))


def _unit(v: FloatArray) -> FloatArray:
    n = float(np.hypot(v[0], v[1]))
    return v / n if n > 1e-9 else np.array([1.0, 0.0])


def _rolling(world: WorldState, ctx: TeamContext) -> bool:
    speed = world.ball_speed if ctx.ball_speed is None else ctx.ball_speed
    return speed > ctx.config.rolling_speed and world.ball_z < 0.15


def _ball_passes_near(world: WorldState, point: FloatArray, radius: float) -> bool:
    """The rolling ball is heading towards ``point`` and passes within ``radius`` of it."""
    heading = _unit(world.ball_vel)
    rel = point - world.ball_pos
    along = float(rel @ heading)
    if along <= 0:
        return False
    lateral = abs(float(rel[0] * heading[1] - rel[1] * heading[0]))
    return lateral < radius


def other_carrier(world: WorldState, tolerance: float = 0.05) -> int | None:
    """Index of the other team's robot whose dribbler touches the ball (``None`` if none)."""
    if world.n_theirs == 0 or world.ball_z > 0.05:
        return None
    # Called every frame, and nearly always no dribbler is near the ball: a scalar pass settles
    # that (|dx| and |dy| bound the distance from below) before the exact array test.
    ori = world.their_orientation
    assert ori is not None
    offset = world.their_limits.center_to_dribbler + BALL_RADIUS
    bx, by = world.ball_pos.tolist()
    near: list[tuple[int, float, float]] = []
    for j, ((px, py), c, s) in enumerate(
        zip(world.their_pos.tolist(), np.cos(ori).tolist(), np.sin(ori).tolist(), strict=True)
    ):
        # the same operations as kicker_pos(...) - ball_pos, element by element
        dx, dy = px + offset * c - bx, py + offset * s - by
        if abs(dx) < tolerance and abs(dy) < tolerance:
            near.append((j, dx, dy))
    if not near:
        return None
    if len(near) == 1:  # every other dribbler is at least ``tolerance`` away: j is the argmin
        j, dx, dy = near[0]
        return j if float(np.hypot(dx, dy)) < tolerance else None
    gap = world.kicker_pos(False, BALL_RADIUS) - world.ball_pos
    d = np.hypot(gap[:, 0], gap[:, 1])
    i = int(np.argmin(d))
    return i if d[i] < tolerance else None


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def likely_lanes(
    world: WorldState, carrier: int, config: OpponentConfig
) -> list[tuple[int, float]]:
    """The other team's receivers in the order a defender should cut their lanes.

    Returns ``(receiver, weight)`` pairs, most likely first: receivers within
    ``anticipation_cone`` of the carrier's observed orientation get weight
    ``(cos d - cos cone) / (1 - cos cone)`` in (0, 1] (d: angle between the carrier's heading and
    the direction to the receiver), the others weight 0 and come after them by ``cos d``. The
    carrier and the other team's keeper are no receivers.
    """
    ori = world.their_orientation
    assert ori is not None
    pos = world.their_pos
    heading = float(ori[carrier])
    cos_cone = math.cos(config.anticipation_cone)
    ranked: list[tuple[float, float, int]] = []
    for j in range(world.n_theirs):
        if j == carrier or j == world.their_keeper:
            continue
        rel = pos[j] - pos[carrier]
        c = math.cos(_wrap(_angle(rel) - heading))
        weight = (c - cos_cone) / (1.0 - cos_cone) if c >= cos_cone and cos_cone < 1.0 else 0.0
        ranked.append((-weight, -c, j))
    ranked.sort()
    return [(j, -w) for w, _, j in ranked]


def _cut_point(
    world: WorldState, robot: int, carrier: int, receiver: int, cfg: OpponentConfig
) -> FloatArray:
    """The point of the lane carrier → receiver nearest to ``robot``, kept
    ``lane_passer_distance`` from the carrier and ``lane_receiver_distance`` from the receiver
    (the lane's middle when it is too short for both)."""
    start, end = world.their_pos[carrier], world.their_pos[receiver]
    lane = end - start
    length = float(np.hypot(lane[0], lane[1]))
    if length < 1e-9:
        same: FloatArray = start.copy()
        return same
    u = lane / length
    lo = min(cfg.lane_passer_distance, length / 2)
    hi = max(length - cfg.lane_receiver_distance, lo)
    along = float((world.our_pos[robot] - start) @ u)
    result: FloatArray = start + u * min(max(along, lo), hi)
    return result


def lane_cuts(
    world: WorldState, carrier: int, robots: Sequence[int], config: OpponentConfig
) -> dict[int, FloatArray]:
    """Where each of ``robots`` cuts a pass lane of the carrier: the lanes of
    :func:`likely_lanes` in order, each to the nearest free robot (distance to its cut point;
    ties to the lower index). Robots beyond the number of receivers get no lane."""
    free = list(robots)
    out: dict[int, FloatArray] = {}
    for receiver, _ in likely_lanes(world, carrier, config):
        if not free:
            break
        points = [_cut_point(world, r, carrier, receiver, config) for r in free]
        d = [float(np.hypot(*(p - world.our_pos[r]))) for p, r in zip(points, free, strict=True)]
        k = int(np.argmin(d))
        out[free.pop(k)] = points[k]
    return out


def _with_ball(world: WorldState, robot: int, ctx: TeamContext, keeper: bool) -> RobotCommand:
    """A ball carrier shoots at the goal when close enough, else chips it forward."""
    cfg = ctx.config
    goal = world.field.their_goal_center
    pos = world.our_pos[robot]
    if keeper or float(np.hypot(*(goal - pos))) > 5.0:
        side = 1.0 if pos[1] >= 0 else -1.0
        target = np.array([0.0, side * world.field.half_width / 2]) if keeper else goal
        return skills.kick_to(world, robot, target, KickType.CHIP, cfg.clear_speed, cfg.skills)
    return skills.kick_to(world, robot, goal, KickType.STRAIGHT, cfg.shot_speed, cfg.skills)


# ------------------------------------------------------------------------------ profiles
def interceptor(
    world: WorldState, robot: int, ctx: TeamContext, rng: np.random.Generator
) -> RobotCommand:
    """Goes for a rolling ball at its earliest reachable interception point; presses a carrier
    (goal side, ``press_distance`` off the ball); fetches a loose ball at rest."""
    if ctx.carrier is not None and not _rolling(world, ctx):
        ball = world.ball_pos
        own_goal = world.field.our_goal_center
        spot = ball + _unit(own_goal - ball) * (
            ROBOT_RADIUS + BALL_RADIUS + ctx.config.press_distance
        )
        return skills.move_to(world, robot, spot, _angle(ball - spot), config=ctx.config.skills)
    return skills.intercept_ball(world, robot, config=ctx.config.skills)


def passive(
    world: WorldState, robot: int, ctx: TeamContext, rng: np.random.Generator
) -> RobotCommand:
    """Holds its home position facing the ball; goes for the ball only when it is within
    ``passive_challenge_radius`` (so it rarely challenges a rolling ball)."""
    pos = world.our_pos[robot]
    close = float(np.hypot(*(world.ball_pos - pos))) < ctx.config.passive_challenge_radius
    if close and ctx.carrier is None:
        return skills.intercept_ball(world, robot, config=ctx.config.skills)
    return skills.move_to(world, robot, ctx.home[robot], config=ctx.config.skills)


def marker(
    world: WorldState, robot: int, ctx: TeamContext, rng: np.random.Generator
) -> RobotCommand:
    """Man-to-man: stands ``marking_distance`` from its man towards the ball (in the passing
    lane); intercepts a ball rolling towards its man. Without a man it plays zone."""
    man = ctx.marks.get(robot)
    if man is None:
        return zone(world, robot, ctx, rng)
    man_pos = world.their_pos[man]
    if _rolling(world, ctx) and _ball_passes_near(world, man_pos, 1.0):
        return skills.intercept_ball(world, robot, config=ctx.config.skills)
    spot = man_pos + _unit(world.ball_pos - man_pos) * ctx.config.marking_distance
    return skills.move_to(
        world, robot, spot, _angle(world.ball_pos - spot), config=ctx.config.skills
    )


def zone(world: WorldState, robot: int, ctx: TeamContext, rng: np.random.Generator) -> RobotCommand:
    """Stands on the line from its own goal centre to the ball, at its zone's distance from the
    goal (never beyond the ball); intercepts a rolling ball passing close by."""
    cfg = ctx.config
    # (every frame: plain floats, the same operations as on the 2-vectors)
    goal_x = -world.field.half_length  # our goal centre (goal_x, 0)
    bx, by = world.ball_pos.tolist()
    k = ctx.zone_index.get(robot, 0)
    distances = cfg.zone_distances
    dist = distances[k % len(distances)]
    tx, ty = bx - goal_x, by - 0.0
    span = float(np.hypot(tx, ty))
    dist = min(dist, max(span - 0.5, 0.0))
    ux, uy = (tx / span, ty / span) if span > 1e-9 else (1.0, 0.0)
    sx, sy = goal_x + ux * dist, 0.0 + uy * dist
    lap = k // len(distances)
    if lap:
        scale = max(span, 1e-9)
        turns = lap if lap % 2 else -lap
        sx, sy = sx + -ty / scale * 0.4 * turns, sy + tx / scale * 0.4 * turns
    if _rolling(world, ctx) and _ball_passes_near(
        world, world.our_pos[robot], cfg.zone_lane_radius
    ):
        return skills.intercept_ball(world, robot, config=cfg.skills)
    angle = math.atan2(by - sy, bx - sx)
    return skills.move_to(world, robot, (sx, sy), angle, config=cfg.skills)


def keeper(
    world: WorldState, robot: int, ctx: TeamContext, rng: np.random.Generator
) -> RobotCommand:
    """Guards the goal: on an arc of ``keeper_radius`` around the goal centre towards the ball;
    on a ball rolling at the goal, on the ball's path near the goal line; clears a slow ball
    inside its own penalty area."""
    cfg = ctx.config
    f = world.field
    # (every frame: plain floats, the same operations as on the 2-vectors)
    goal_x = -f.half_length  # our goal centre (goal_x, 0)
    ball = world.ball_pos
    bx, by = ball.tolist()
    vx, vy = world.ball_vel.tolist()
    x_line = goal_x + ROBOT_RADIUS + 0.05
    rolling = _rolling(world, ctx)
    if rolling and vx < 0:
        t = (x_line - bx) / vx
        y = by + vy * t
        half_goal = f.goal_width / 2
        if t > 0 and abs(y) < half_goal + 0.3:
            heading = _unit(world.ball_vel)
            spot = (x_line, min(max(y, -half_goal), half_goal))
            return skills.move_to(
                world, robot, spot, _angle(-heading), dribble=True, config=cfg.skills
            )
    if not rolling and ctx.carrier is None and f.in_our_penalty_area(ball).item():
        return skills.intercept_ball(world, robot, config=cfg.skills)
    dx, dy = bx - goal_x, by - 0.0
    norm = float(np.hypot(dx, dy))
    ux, uy = (dx / norm, dy / norm) if norm > 1e-9 else (1.0, 0.0)
    sx, sy = goal_x + ux * cfg.keeper_radius, 0.0 + uy * cfg.keeper_radius
    sx = max(sx, x_line)
    return skills.move_to(world, robot, (sx, sy), math.atan2(by - sy, bx - sx), config=cfg.skills)


def anticipating(
    world: WorldState, robot: int, ctx: TeamContext, rng: np.random.Generator
) -> RobotCommand:
    """Before the kick, cuts the carrier's most likely pass lane (``ctx.lanes``, else
    :func:`lane_cuts` for this robot alone) facing the ball; without a lane left for it, presses
    the carrier like ``interceptor``. After the kick, and for a loose ball, goes for the ball at
    its earliest reachable interception point."""
    carrier = ctx.carrier
    if carrier is None or _rolling(world, ctx):
        return skills.intercept_ball(world, robot, config=ctx.config.skills)
    lanes = lane_cuts(world, carrier, (robot,), ctx.config) if ctx.lanes is None else ctx.lanes
    spot = lanes.get(robot)
    if spot is None:
        return interceptor(world, robot, ctx, rng)
    return skills.move_to(
        world, robot, spot, _angle(world.ball_pos - spot), config=ctx.config.skills
    )


PROFILE_FUNCTIONS: Mapping[str, Profile] = {
    "interceptor": interceptor,
    "passive": passive,
    "marker": marker,
    "zone": zone,
    "keeper": keeper,
    "anticipating": anticipating,
}
"""Profile name → behaviour."""


def _check_profile(name: str, what: str) -> str:
    if name not in PROFILE_FUNCTIONS:
        raise ValueError(f"unknown {what} {name!r}; accepted: {list(PROFILES)}")
    return name


class OpponentTeam:
    """Commands for a scripted team.

    Args:
        roles: one profile name per robot (row order); see :data:`PROFILES`.
        profile_override: if given, every robot that is not the keeper plays this profile.
        config: parameters.
        keeper: index of the keeper (``None``: none); forced to the ``keeper`` profile.

    Marks are kept from frame to frame (a marker changes its man only when the man gets the
    ball or leaves); home positions are the robots' positions on the first frame. A robot that
    has just kicked does not chase its own kick (which would be a double touch).
    """

    def __init__(
        self,
        roles: Sequence[str],
        profile_override: str | None = None,
        config: OpponentConfig | None = None,
        keeper: int | None = 0,
    ) -> None:
        names = [_check_profile(str(r), "profile") for r in roles]
        if profile_override is not None:
            _check_profile(profile_override, "profile_override")
            names = [profile_override for _ in names]
        if keeper is not None:
            if not 0 <= keeper < len(names):
                raise ValueError(f"keeper {keeper} out of range for {len(names)} robots")
            names[keeper] = "keeper"
        self._roles = tuple(names)
        self._marker_rows = [i for i, r in enumerate(names) if r == "marker"]
        self._zone_rows = [i for i, r in enumerate(names) if r in ("zone", "marker")]
        self._anticipating_rows = [i for i, r in enumerate(names) if r == "anticipating"]
        self.config = OpponentConfig() if config is None else config
        self.keeper = keeper
        self._home: FloatArray | None = None
        self._marks: dict[int, int] = {}
        self._last_handler: int | None = None
        self._recent: tuple[int, FloatArray, float] | None = None

    @property
    def roles(self) -> tuple[str, ...]:
        """The effective profile per robot."""
        return self._roles

    def reset(self) -> None:
        """Forget home positions and marks (a new episode)."""
        self._home = None
        self._marks = {}
        self._last_handler = None
        self._recent = None

    def _assign_marks(self, world: WorldState, carrier: int | None) -> dict[int, int]:
        markers = self._marker_rows
        if not markers:
            return {}
        excluded = set() if carrier is None else {carrier}
        if world.their_keeper is not None:
            excluded.add(world.their_keeper)
        if carrier is None and world.n_theirs:
            # the robot nearest the ball is the passer, not a receiver
            excluded.add(int(np.argmin(np.hypot(*(world.their_pos - world.ball_pos).T))))
        men = [j for j in range(world.n_theirs) if j not in excluded]
        marks = {m: j for m, j in self._marks.items() if m in markers and j in men}
        free_men = [j for j in men if j not in marks.values()]
        for m in markers:
            if m in marks or not free_men:
                continue
            d = [float(np.hypot(*(world.their_pos[j] - world.our_pos[m]))) for j in free_men]
            marks[m] = free_men.pop(int(np.argmin(d)))
        return marks

    def commands(self, world: WorldState, rng: np.random.Generator) -> list[RobotCommand]:
        """One command per robot, in the team's own attacking frame (``world`` is that frame)."""
        if world.n_ours != len(self._roles):
            raise ValueError(
                f"world has {world.n_ours} robots but the team has {len(self._roles)} roles"
            )
        if self._home is None:
            self._home = world.our_pos.copy()
        carrier = other_carrier(world)
        speed = world.ball_speed  # once per frame, for every profile
        self._marks = self._assign_marks(world, carrier)
        zones = self._zone_rows
        ctx = TeamContext(
            config=self.config,
            marks=dict(self._marks),
            zone_index={r: k for k, r in enumerate(i for i in zones if i not in self._marks)},
            home=self._home,
            carrier=carrier,
            ball_speed=speed,
            lanes=(
                lane_cuts(world, carrier, self._anticipating_rows, self.config)
                if carrier is not None and self._anticipating_rows
                else None
            ),
        )
        restart = world.game_state
        kicker = self._restart_kicker(world) if restart.is_our_restart else None
        recent = self._track_own_kick(world, kicker, speed)
        out: list[RobotCommand] = []
        for i, role in enumerate(self._roles):
            if world.ball_handler == i or i == kicker:
                cmd = _with_ball(world, i, ctx, keeper=role == "keeper")
            elif i == recent:
                # just kicked: do not run after the own kick (double touch)
                cmd = skills.move_to(world, i, world.our_pos[i], config=self.config.skills)
            else:
                cmd = PROFILE_FUNCTIONS[role](world, i, ctx, rng)
            if restart in (GameState.FREE_KICK_THEM, GameState.KICKOFF_THEM, GameState.STOP):
                cmd = self._keep_away(world, i, cmd)
            out.append(cmd)
        return out

    def _track_own_kick(self, world: WorldState, kicker: int | None, speed: float) -> int | None:
        """The robot of this team that has just kicked the ball (``None`` once the ball was
        stopped, deflected or taken, or after 3 s). Seen from the world alone: last frame one of
        ours had the ball (or was taking the restart), now the ball runs away from it.
        ``speed``: ``world.ball_speed``."""
        previous = self._last_handler
        if world.ball_handler is not None:
            self._recent = None
        elif previous is not None and speed > 1.0 and self._recent is None:
            away = world.ball_pos - world.our_pos[previous]
            if float(away @ world.ball_vel) > 0:
                self._recent = (previous, _unit(world.ball_vel), world.time)
        if self._recent is not None:
            _, heading, since = self._recent
            turned = float(_unit(world.ball_vel) @ heading) < math.cos(0.3)
            if speed < self.config.rolling_speed or turned or world.time - since > 3.0:
                self._recent = None
        near = (
            kicker is not None and float(np.hypot(*(world.our_pos[kicker] - world.ball_pos))) < 0.3
        )
        self._last_handler = (
            world.ball_handler if world.ball_handler is not None else (kicker if near else None)
        )
        return None if self._recent is None else self._recent[0]

    def _restart_kicker(self, world: WorldState) -> int | None:
        field_players = [i for i in range(world.n_ours) if i != self.keeper]
        if not field_players:
            return None
        d = [float(np.hypot(*(world.our_pos[i] - world.ball_pos))) for i in field_players]
        return field_players[int(np.argmin(d))]

    def _keep_away(self, world: WorldState, robot: int, cmd: RobotCommand) -> RobotCommand:
        """During the other team's restart: stay ``restart_distance`` from the ball, no ball
        handling (and in the own half at their kick-off)."""
        target = np.array(cmd.target_pos)
        ball = world.ball_pos
        need = self.config.restart_distance + ROBOT_RADIUS
        away = target - ball
        dist = float(np.hypot(*away))
        if dist < need:
            target = ball + _unit(away if dist > 1e-6 else world.our_pos[robot] - ball) * need
        if world.game_state is GameState.KICKOFF_THEM:
            target[0] = min(target[0], -ROBOT_RADIUS)
        legal = skills.legal_target(
            world.field,
            float(target[0]),
            float(target[1]),
            robot == self.keeper,
            self.config.skills.area_margin,
        )
        return RobotCommand(legal, cmd.target_orientation, max_speed=cmd.max_speed)


__all__ = [
    "PROFILES",
    "PROFILE_FUNCTIONS",
    "OpponentConfig",
    "OpponentTeam",
    "Profile",
    "TeamContext",
    "anticipating",
    "interceptor",
    "keeper",
    "lane_cuts",
    "likely_lanes",
    "marker",
    "other_carrier",
    "passive",
    "zone",
]

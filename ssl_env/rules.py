"""Referee: goals, ball out, penalty-area fouls, kick-off / free-kick states, double touch, ball
speed limit (issue 4). All positions in the field frame (blue attacks +x).

Per frame, after :meth:`ssl_env.physics.Simulation.step`, call
:meth:`Referee.update` with the simulation and the physics events; it returns the rule events
(``"goal"``, ``"out"``, ``"foul"``, ``"game_state"``) and keeps the referee stage:

* ``RUNNING``: normal play.
* ``KICKOFF`` / ``FREE_KICK`` of one team: only that team may touch the ball (a touch by the
  other team, after ``restart_grace``, is a ``keep_distance`` foul and the restart is
  repeated); the stage becomes ``RUNNING`` with the executing team's kick, or once it moved
  the ball ``release_distance``.
  The kicker touching the ball again before any other robot did is a *double touch* foul.
* ``STOP``: nobody plays (set by the user; left only by :meth:`Referee.start`).

Consequences: a goal → kick-off for the conceding team; ball out → free kick for the team that
did not touch it last, at the out position moved inside the field; a foul → free kick for the
other team at the ball. With ``RulesConfig.place_ball`` the referee puts the ball there itself.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics.geometry import ROBOT_RADIUS, Field
from heuristics.validation import check_numbers
from heuristics.world import GameState
from ssl_env.physics import Event, Simulation, TeamName, check_team, other_team

FloatArray = NDArray[np.float64]

TOUCH_EVENTS = frozenset({"touch", "kick", "capture", "pass_received", "interception"})
"""Physics event kinds that mean "this robot touched the ball"."""


class Stage(enum.Enum):
    """Referee stage in neutral terms (which team executes is :attr:`Referee.team`)."""

    RUNNING = "running"
    STOP = "stop"
    KICKOFF = "kickoff"
    FREE_KICK = "free_kick"


class Foul(enum.Enum):
    """Named fouls (``Event.details["foul"]`` holds the value)."""

    DOUBLE_TOUCH = "double_touch"
    BALL_SPEED = "ball_speed"
    ATTACKER_IN_DEFENSE_AREA = "attacker_in_defense_area"
    DEFENDER_IN_DEFENSE_AREA = "defender_in_defense_area"
    KEEP_DISTANCE = "keep_distance"


@dataclass(frozen=True)
class RulesConfig:
    """Rule parameters (SI units).

    Attributes:
        max_ball_speed: ball speed limit [m/s] (a faster ball after a kick is a foul).
        release_distance: a kick-off / free kick is taken once the ball moved this far [m].
        placement_margin: a restart position is kept this far inside the field lines and
            outside the penalty areas [m].
        area_tolerance: a robot is in a penalty area when its centre is inside the area grown
            by ``robot_radius - area_tolerance`` [m] (it reaches in by more than the tolerance).
        double_touch: enforce the double-touch rule.
        area_fouls: report (and punish) penalty-area entries.
        place_ball: move the ball to the restart position after goal / out / foul.
        restart_grace: after the referee calls a restart, the other team's touches are
            ignored this long [s] (time to get out of the way) before they are fouls.
        robot_radius: robot radius used for the penalty-area check [m].
        restart_timeout: a kick-off / free kick not taken this long [s] after it was called
            is released (play goes on, as the SSL referee's force start after no progress; a
            ball left inside a penalty area could otherwise never be played); ``inf``: never.
    """

    max_ball_speed: float = 6.5
    release_distance: float = 0.05
    placement_margin: float = 0.2
    area_tolerance: float = 0.02
    double_touch: bool = True
    area_fouls: bool = True
    place_ball: bool = True
    restart_grace: float = 1.0
    robot_radius: float = ROBOT_RADIUS
    restart_timeout: float = 10.0

    def __post_init__(self) -> None:
        check_numbers(self, "> 0", ("max_ball_speed", "release_distance", "robot_radius"))
        check_numbers(self, ">= 0", ("placement_margin", "area_tolerance", "restart_grace"))
        if not self.restart_timeout > 0:
            raise ValueError(
                f"RulesConfig.restart_timeout must be positive (inf: never), "
                f"got {self.restart_timeout!r}"
            )


class Referee:
    """Applies the rules to a :class:`~ssl_env.physics.Simulation` frame by frame.

    Args:
        field: the field geometry.
        config: rule parameters.
        blue_keeper / yellow_keeper: keeper index per team (``None`` = no keeper).

    Blue defends the −x goal and attacks +x (the simulation's field frame).
    """

    def __init__(
        self,
        field: Field,
        config: RulesConfig | None = None,
        blue_keeper: int | None = 0,
        yellow_keeper: int | None = 0,
    ) -> None:
        if not isinstance(field, Field):
            raise ValueError(f"field must be a Field, got {field!r}")
        cfg = RulesConfig() if config is None else config
        if not isinstance(cfg, RulesConfig):
            raise ValueError(f"config must be a RulesConfig, got {type(cfg).__name__}")
        self.field = field
        self.config = cfg
        self.keepers: dict[TeamName, int | None] = {"blue": blue_keeper, "yellow": yellow_keeper}
        self._stage = Stage.RUNNING
        self._team: TeamName | None = None
        self._prev_ball: FloatArray | None = None
        self._restart_pos: FloatArray | None = None
        self._double_touch: tuple[TeamName, int] | None = None
        self._double_touch_since = 0.0
        self._double_touch_pos = np.zeros(2)
        self._restart_time = -np.inf
        self._stage_since: float | None = None
        self._in_area: set[tuple[TeamName, int]] = set()
        self._events: list[Event] = []

    # ------------------------------------------------------------------ stage
    @property
    def stage(self) -> Stage:
        """The current stage."""
        return self._stage

    @property
    def team(self) -> TeamName | None:
        """The team that executes the current kick-off / free kick (``None`` otherwise)."""
        return self._team

    def game_state(self, team: str) -> GameState:
        """The stage as seen by ``team`` (``KICKOFF_US`` when ``team`` kicks off, ...)."""
        t = check_team(team)
        if self._stage is Stage.RUNNING:
            return GameState.RUNNING
        if self._stage is Stage.STOP:
            return GameState.STOP
        ours = self._team == t
        if self._stage is Stage.KICKOFF:
            return GameState.KICKOFF_US if ours else GameState.KICKOFF_THEM
        return GameState.FREE_KICK_US if ours else GameState.FREE_KICK_THEM

    def start(self, stage: Stage = Stage.RUNNING, team: str | None = None) -> None:
        """Set the stage (``team`` required for ``KICKOFF`` / ``FREE_KICK``, else ignored)."""
        if not isinstance(stage, Stage):
            raise ValueError(f"stage must be a Stage, got {stage!r}")
        if stage in (Stage.KICKOFF, Stage.FREE_KICK):
            if team is None:
                raise ValueError(f"{stage.value} needs the executing team ('blue' or 'yellow')")
            self._team = check_team(team)
        else:
            self._team = None
        self._stage = stage
        self._restart_pos = None
        self._restart_time = -np.inf
        self._stage_since = None
        self._double_touch = None
        self._prev_ball = None

    # ------------------------------------------------------------------ per frame
    def update(self, sim: Simulation, physics_events: Sequence[Event]) -> list[Event]:
        """Check the rules after one frame; returns the new rule events (time order)."""
        self._events = []
        ball3 = sim.ball_pos3
        if self._restart_pos is None and self._stage in (Stage.KICKOFF, Stage.FREE_KICK):
            self._restart_pos = ball3[:2].copy()
        if self._stage_since is None:
            self._stage_since = sim.time
        elif (
            self._stage in (Stage.KICKOFF, Stage.FREE_KICK)
            and sim.time - self._stage_since > self.config.restart_timeout
        ):
            self._set_stage(Stage.RUNNING, None, sim.time, ball3[:2])  # no progress: play on
        restart = False
        if self._stage is not Stage.STOP:
            restart = self._touches(sim, physics_events, ball3)
            if not restart:
                restart = self._ball_speed(sim, physics_events)
            if not restart:
                restart = self._goal_or_out(sim, ball3)
            if not restart and self.config.area_fouls:
                restart = self._areas(sim)
            if not restart:
                self._release_by_distance(sim, ball3)
        self._prev_ball = sim.ball_pos3 if restart else ball3
        return self._events

    def _emit(
        self,
        kind: str,
        team: TeamName | None,
        robot: int | None,
        time: float,
        pos: ArrayLike,
        **details: object,
    ) -> None:
        p = np.asarray(pos, dtype=np.float64)
        self._events.append(Event(kind, team, robot, time, (float(p[0]), float(p[1])), details))

    def _set_stage(self, stage: Stage, team: TeamName | None, time: float, pos: ArrayLike) -> None:
        self._stage = stage
        self._team = team
        self._stage_since = time
        self._emit("game_state", team, None, time, pos, stage=stage.value)

    def _award_free_kick(self, sim: Simulation, team: TeamName, pos: ArrayLike) -> None:
        """Free kick for ``team`` at ``pos`` moved to a legal restart position."""
        placement = restart_position(self.field, np.asarray(pos), self.config.placement_margin)
        self._restart(sim, Stage.FREE_KICK, team, placement)

    def _restart(
        self, sim: Simulation, stage: Stage, team: TeamName, placement: FloatArray
    ) -> None:
        if self.config.place_ball:
            placement = free_spot(
                self.field,
                placement,
                np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")]),
                self.config.robot_radius + sim.config.ball.radius + 0.02,
                self.config.placement_margin,
            )
            sim.place_ball(placement)
        self._set_stage(stage, team, sim.time, placement)
        self._restart_pos = placement.copy()
        self._restart_time = sim.time
        self._double_touch = None

    def _touches(self, sim: Simulation, events: Sequence[Event], ball3: FloatArray) -> bool:
        for ev in events:
            if ev.kind not in TOUCH_EVENTS or ev.team is None or ev.robot is None:
                continue
            who = (ev.team, ev.robot)
            if self._stage in (Stage.KICKOFF, Stage.FREE_KICK):
                if ev.team != self._team:
                    if ev.time < self._restart_time + self.config.restart_grace:
                        continue  # still clearing the way after the restart was called
                    # the defending team must keep away from a restart: the restart is repeated
                    self._emit(
                        "foul",
                        ev.team,
                        ev.robot,
                        ev.time,
                        ev.position,
                        foul=Foul.KEEP_DISTANCE.value,
                    )
                    team = self._team
                    assert team is not None
                    self._award_free_kick(sim, team, ev.position)
                    return True
                if ev.kind == "kick":
                    self._set_stage(Stage.RUNNING, None, ev.time, ev.position)
                    self._double_touch = who
                    self._double_touch_since = ev.time
                    self._double_touch_pos = np.array(ev.position)
                continue
            if self._double_touch is None:
                continue
            if who != self._double_touch:
                self._double_touch = None
            elif (
                self.config.double_touch
                and ev.time > self._double_touch_since + 1e-9
                and float(np.hypot(*(np.array(ev.position) - self._double_touch_pos)))
                >= self.config.release_distance
            ):
                # (SSL: a touch before the ball moved release_distance is not a second touch)
                self._emit(
                    "foul", ev.team, ev.robot, ev.time, ev.position, foul=Foul.DOUBLE_TOUCH.value
                )
                self._award_free_kick(sim, other_team(ev.team), ev.position)
                return True
        return False

    def _release_by_distance(self, sim: Simulation, ball3: FloatArray) -> None:
        """A restart is also taken once the executing team moved the ball far enough."""
        if self._stage not in (Stage.KICKOFF, Stage.FREE_KICK) or self._restart_pos is None:
            return
        moved = float(np.hypot(*(ball3[:2] - self._restart_pos)))
        touch = sim.last_touch
        if moved >= self.config.release_distance and touch is not None and touch[0] == self._team:
            self._set_stage(Stage.RUNNING, None, sim.time, ball3[:2])
            self._double_touch = touch
            self._double_touch_since = sim.time
            self._double_touch_pos = ball3[:2].copy()

    def _ball_speed(self, sim: Simulation, events: Sequence[Event]) -> bool:
        for ev in events:
            if ev.kind != "kick" or ev.team is None:
                continue
            speed = float(ev.details.get("speed", 0.0))
            if speed > self.config.max_ball_speed + 1e-9:
                self._emit(
                    "foul",
                    ev.team,
                    ev.robot,
                    ev.time,
                    ev.position,
                    foul=Foul.BALL_SPEED.value,
                    speed=speed,
                )
                self._award_free_kick(sim, other_team(ev.team), ev.position)
                return True
        return False

    def _goal_or_out(self, sim: Simulation, ball3: FloatArray) -> bool:
        prev = self._prev_ball
        if prev is None:
            return False
        f, r = self.field, sim.config.ball.radius
        line_now, line_prev = ball_out_line(f, ball3[:2], r), ball_out_line(f, prev[:2], r)
        if line_now is None or line_prev is not None:
            return False
        touch = sim.last_touch
        time = sim.time
        if line_now.startswith("goal_line"):
            # where the ball crossed the goal line (interpolated within the frame)
            x_line = np.sign(ball3[0]) * (f.half_length + r)
            span = ball3[0] - prev[0]
            frac = 1.0 if span == 0 else float(np.clip((x_line - prev[0]) / span, 0.0, 1.0))
            cross = prev + frac * (ball3 - prev)
            if abs(cross[1]) < f.goal_width / 2 and cross[2] < f.goal_height:
                scorer: TeamName = "blue" if ball3[0] > 0 else "yellow"
                own_goal = touch is not None and touch[0] != scorer
                robot = touch[1] if touch is not None and not own_goal else None
                self._emit("goal", scorer, robot, time, cross[:2], own_goal=own_goal)
                self._restart(sim, Stage.KICKOFF, other_team(scorer), np.zeros(2))
                return True
        last_team = touch[0] if touch is not None else None
        restart_team: TeamName = other_team(last_team) if last_team is not None else "blue"
        placement = restart_position(f, ball3[:2], self.config.placement_margin)
        self._emit(
            "out",
            last_team,
            touch[1] if touch is not None else None,
            time,
            ball3[:2],
            line=line_now,
            restart_team=restart_team,
            placement=(float(placement[0]), float(placement[1])),
        )
        self._restart(sim, Stage.FREE_KICK, restart_team, placement)
        return True

    def _areas(self, sim: Simulation) -> bool:
        f = self.field
        grow = self.config.robot_radius - self.config.area_tolerance
        front = f.half_length - f.penalty_area_depth - grow
        half_w = f.penalty_area_width / 2 + grow
        # one scalar pass over all robots (blue rows first, as the per-team order of the fouls):
        # cheaper than per-team numpy masks for a few robots
        length = f.half_length
        n_blue = sim.n_blue
        inside_now: set[tuple[TeamName, int]] = set()
        fouls: list[tuple[TeamName, int, Foul, FloatArray]] = []
        positions = sim.robot_positions()
        for g, (x, y) in enumerate(positions.tolist()):
            if abs(y) > half_w:
                continue
            at_plus = front <= x <= length
            at_minus = -length <= x <= -front
            if not (at_plus or at_minus):
                continue
            team: TeamName = "blue" if g < n_blue else "yellow"
            robot = g if g < n_blue else g - n_blue
            # blue defends the -x area, yellow the +x one
            in_theirs = at_plus if team == "blue" else at_minus
            if robot == self.keepers[team] and not in_theirs:
                continue
            inside_now.add((team, robot))
            if (team, robot) in self._in_area:
                continue  # reported when it entered
            kind = Foul.ATTACKER_IN_DEFENSE_AREA if in_theirs else Foul.DEFENDER_IN_DEFENSE_AREA
            fouls.append((team, robot, kind, positions[g]))
        self._in_area = inside_now
        if not fouls:
            return False
        for team_, robot, kind, where in fouls:
            self._emit("foul", team_, robot, sim.time, where, foul=kind.value)
        self._award_free_kick(sim, other_team(fouls[0][0]), sim.ball_pos)
        return True


def ball_out_line(field: Field, ball_pos: ArrayLike, radius: float = 0.0215) -> str | None:
    """Which line the ball (centre ``ball_pos`` (2,), ``radius`` [m]) is completely over:
    ``"goal_line_pos_x"``, ``"goal_line_neg_x"``, ``"touch_line_pos_y"``,
    ``"touch_line_neg_y"``, or ``None`` (inside or on a line)."""
    if isinstance(ball_pos, np.ndarray) and ball_pos.shape == (2,):
        x, y = float(ball_pos[0]), float(ball_pos[1])  # the per-frame case, without a copy
    else:
        x, y = (float(v) for v in np.asarray(ball_pos, dtype=np.float64).reshape(2))
    if x > field.half_length + radius:
        return "goal_line_pos_x"
    if x < -field.half_length - radius:
        return "goal_line_neg_x"
    if y > field.half_width + radius:
        return "touch_line_pos_y"
    if y < -field.half_width - radius:
        return "touch_line_neg_y"
    return None


def free_spot(
    field: Field, pos: ArrayLike, robots: ArrayLike, clearance: float, margin: float = 0.2
) -> FloatArray:
    """``pos`` (2,), or the nearest point on rings around it (every 5 cm up to 1 m, 16
    directions) that is ``clearance`` [m] away from every robot centre in ``robots`` (k, 2)
    and still a legal restart position (:func:`restart_position`). Placing the ball onto a
    robot would overlap them."""
    p = np.asarray(pos, dtype=np.float64).reshape(2)
    rob = np.asarray(robots, dtype=np.float64).reshape(-1, 2)
    if not len(rob) or np.min(np.hypot(*(rob - p).T)) >= clearance:
        return p
    angles = np.linspace(0.0, 2 * np.pi, 16, endpoint=False)
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    for radius in np.arange(0.05, 1.0001, 0.05):
        candidates = np.array([restart_position(field, c, margin) for c in p + radius * ring])
        gaps = np.min(np.linalg.norm(candidates[:, None, :] - rob[None], axis=-1), axis=1)
        ok = np.flatnonzero(gaps >= clearance)
        if len(ok):
            best = ok[np.argmin(np.linalg.norm(candidates[ok] - p, axis=-1))]
            result: FloatArray = candidates[best]
            return result
    return p


def restart_position(field: Field, pos: ArrayLike, margin: float = 0.2) -> FloatArray:
    """``pos`` (2,) moved inside the field lines by ``margin`` and out of both penalty areas
    (to the nearest point ``margin`` outside the area's field-side edges)."""
    p = np.asarray(pos, dtype=np.float64).reshape(2).copy()
    hx, hy = field.half_length - margin, field.half_width - margin
    p[0] = np.clip(p[0], -hx, hx)
    p[1] = np.clip(p[1], -hy, hy)
    for area in (field.our_penalty_area, field.their_penalty_area):
        grown = area.with_margin(margin)
        if bool(grown.contains(p)):
            to_front = abs(p[0] - grown.front_x)
            to_side = grown.width / 2 - abs(p[1])
            if to_front <= to_side:
                p[0] = grown.front_x
            else:
                p[1] = np.sign(p[1] if p[1] != 0 else 1.0) * grown.width / 2
                p[1] = float(np.clip(p[1], -hy, hy))
    return p

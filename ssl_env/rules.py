"""Referee: goals, ball out, penalty-area fouls, kick-off / free-kick states, double touch, ball
speed limit (issue 4). All positions in the field frame (blue attacks +x).

Per frame, after :meth:`ssl_env.physics.Simulation.step`, call
:meth:`Referee.update` with the simulation and the physics events; it returns the rule events
(``"goal"``, ``"out"``, ``"foul"``, ``"game_state"``) and keeps the referee stage:

* ``RUNNING``: normal play.
* ``KICKOFF`` / ``FREE_KICK`` of one team: only that team may touch the ball first; the stage
  becomes ``RUNNING`` once the ball moved ``release_distance`` after the kicker's touch. The
  kicker touching the ball again before any other robot did is a *double touch* foul.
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

from heuristics.geometry import Field
from heuristics.world import GameState
from ssl_env.physics import Event, Simulation, TeamName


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


@dataclass(frozen=True)
class RulesConfig:
    """Rule parameters (SI units).

    Attributes:
        max_ball_speed: ball speed limit [m/s] (a faster ball after a kick is a foul).
        release_distance: a kick-off / free kick is taken once the ball moved this far [m].
        placement_margin: a restart position is kept this far inside the field lines and
            outside the penalty areas [m].
        area_tolerance: a robot is in a penalty area when its centre is inside the area grown
            by ``robot_radius - area_tolerance`` [m] (i.e. it reaches in by more than that).
        double_touch: enforce the double-touch rule.
        area_fouls: report (and punish) penalty-area entries.
        place_ball: move the ball to the restart position after goal / out / foul.
    """

    max_ball_speed: float = 6.5
    release_distance: float = 0.05
    placement_margin: float = 0.2
    area_tolerance: float = 0.0
    double_touch: bool = True
    area_fouls: bool = True
    place_ball: bool = True


class Referee:
    """Applies the rules to a :class:`~ssl_env.physics.Simulation` frame by frame.

    Args:
        field: the field geometry.
        config: rule parameters.
        blue_keeper / yellow_keeper: keeper index per team (``None`` = no keeper).
    """

    def __init__(
        self,
        field: Field,
        config: RulesConfig | None = None,
        blue_keeper: int | None = 0,
        yellow_keeper: int | None = 0,
    ) -> None:
        raise NotImplementedError

    @property
    def stage(self) -> Stage:
        """The current stage."""
        raise NotImplementedError

    @property
    def team(self) -> TeamName | None:
        """The team that executes the current kick-off / free kick (``None`` otherwise)."""
        raise NotImplementedError

    def game_state(self, team: str) -> GameState:
        """The stage as seen by ``team`` (``KICKOFF_US`` when ``team`` kicks off, ...)."""
        raise NotImplementedError

    def start(self, stage: Stage = Stage.RUNNING, team: str | None = None) -> None:
        """Set the stage (``team`` required for ``KICKOFF`` / ``FREE_KICK``)."""
        raise NotImplementedError

    def update(self, sim: Simulation, physics_events: Sequence[Event]) -> list[Event]:
        """Check the rules after one frame; returns the new rule events."""
        raise NotImplementedError


def ball_out_line(field: Field, ball_pos: np.ndarray) -> str | None:
    """Which line the ball (centre ``ball_pos`` (2,)) is completely over: ``"goal_line_pos_x"``,
    ``"goal_line_neg_x"``, ``"touch_line_pos_y"``, ``"touch_line_neg_y"``, or ``None``."""
    raise NotImplementedError


def restart_position(field: Field, pos: np.ndarray, margin: float = 0.2) -> np.ndarray:
    """``pos`` (2,) moved inside the field lines by ``margin`` and out of both penalty areas."""
    raise NotImplementedError

"""The game controller's ``Referee`` message ↔ :class:`~heuristics.world.GameState`.

Mapping (our team is blue or yellow, a parameter; "ours" = the command names our colour):

| command | GameState |
|---|---|
| HALT, STOP, BALL_PLACEMENT_*, TIMEOUT_*, GOAL_* (deprecated) | STOP |
| PREPARE_KICKOFF_ours / theirs | KICKOFF_US / KICKOFF_THEM |
| PREPARE_PENALTY_* | STOP (the project has no penalty state) |
| NORMAL_START after PREPARE_KICKOFF_x | that kick-off state, until the ball moved (1) |
| NORMAL_START after PREPARE_PENALTY_x | FREE_KICK of that team, until the ball moved (1) |
| NORMAL_START otherwise, FORCE_START | RUNNING |
| DIRECT_FREE_ours / theirs (also INDIRECT_FREE_*) | FREE_KICK_US / _THEM, until moved (1) |

(1) "Until the ball moved": the league's rule that a restart is taken once the ball moved 0.05 m
from where it lay when the restart became active (the game controller sends no new command then).
Our keeper is ``TeamInfo.goalkeeper`` of our colour; the side comes from
``blue_team_on_positive_half`` (absent: unknown).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from heuristics.world import GameState
from ssl_env.league.proto import ssl_gc_referee_message_pb2 as ref_pb2

Command = ref_pb2.Referee.Command
_R = ref_pb2.Referee
_STOPPED = frozenset(
    {
        _R.HALT,
        _R.STOP,
        _R.BALL_PLACEMENT_YELLOW,
        _R.BALL_PLACEMENT_BLUE,
        _R.TIMEOUT_YELLOW,
        _R.TIMEOUT_BLUE,
        _R.GOAL_YELLOW,
        _R.GOAL_BLUE,
        _R.PREPARE_PENALTY_YELLOW,
        _R.PREPARE_PENALTY_BLUE,
    }
)
_KICKOFF = {_R.PREPARE_KICKOFF_YELLOW: "yellow", _R.PREPARE_KICKOFF_BLUE: "blue"}
_PENALTY = {_R.PREPARE_PENALTY_YELLOW: "yellow", _R.PREPARE_PENALTY_BLUE: "blue"}
_FREE = {
    _R.DIRECT_FREE_YELLOW: "yellow",
    _R.DIRECT_FREE_BLUE: "blue",
    _R.INDIRECT_FREE_YELLOW: "yellow",
    _R.INDIRECT_FREE_BLUE: "blue",
}

TEAMS = ("blue", "yellow")


def check_colour(team: str) -> str:
    """``team`` if it is ``"blue"`` or ``"yellow"``, else ``ValueError``."""
    if team not in TEAMS:
        raise ValueError(f"team must be 'blue' or 'yellow', got {team!r}")
    return team


class GameStateMapper:
    """Follows the referee messages and gives the :class:`GameState` of our team.

    Args:
        team: our colour, ``"blue"`` or ``"yellow"``.
        release_distance: a restart is taken once the ball moved this far [m] (league rule:
            0.05 m).

    Feed every referee message to :meth:`update` and ask :meth:`state` with the current ball
    position (field coordinates [m]) each frame.
    """

    def __init__(self, team: str, release_distance: float = 0.05) -> None:
        self.team = check_colour(team)
        self.release_distance = float(release_distance)
        self.received = False
        self.command: int | None = None
        self.command_counter: int | None = None
        self.blue_on_positive_half: bool | None = None
        self.keeper_ids: dict[str, int | None] = {"blue": None, "yellow": None}
        self._state = GameState.STOP
        self._restart_team: str | None = None
        self._waiting_for_ball = False
        self._restart_pos: NDArray[np.float64] | None = None

    def _ours(self, colour: str) -> bool:
        return colour == self.team

    def update(self, msg: ref_pb2.Referee) -> None:
        """Take one referee message (a new command when ``command_counter`` changed)."""
        self.received = True
        self.blue_on_positive_half = (
            bool(msg.blue_team_on_positive_half)
            if msg.HasField("blue_team_on_positive_half")
            else None
        )
        self.keeper_ids = {"blue": int(msg.blue.goalkeeper), "yellow": int(msg.yellow.goalkeeper)}
        if msg.command_counter == self.command_counter and msg.command == self.command:
            return
        previous = self.command
        self.command, self.command_counter = int(msg.command), int(msg.command_counter)
        self._waiting_for_ball = False
        self._restart_pos = None
        cmd = msg.command
        if cmd in _STOPPED:
            self._state = GameState.STOP
            self._restart_team = _PENALTY.get(cmd)
        elif cmd in _KICKOFF:
            self._restart_team = _KICKOFF[cmd]
            us = self._ours(self._restart_team)
            self._state = GameState.KICKOFF_US if us else GameState.KICKOFF_THEM
        elif cmd in _FREE:
            self._restart_team = _FREE[cmd]
            us = self._ours(self._restart_team)
            self._state = GameState.FREE_KICK_US if us else GameState.FREE_KICK_THEM
            self._waiting_for_ball = True
        elif cmd == _R.NORMAL_START and previous in _KICKOFF and self._restart_team:
            us = self._ours(self._restart_team)
            self._state = GameState.KICKOFF_US if us else GameState.KICKOFF_THEM
            self._waiting_for_ball = True
        elif cmd == _R.NORMAL_START and previous in _PENALTY and self._restart_team:
            us = self._ours(self._restart_team)
            self._state = GameState.FREE_KICK_US if us else GameState.FREE_KICK_THEM
            self._waiting_for_ball = True
        else:  # NORMAL_START without a preparation, FORCE_START
            self._state = GameState.RUNNING
            self._restart_team = None

    def state(self, ball_pos: NDArray[np.float64] | None) -> GameState:
        """Our :class:`GameState` now; ``ball_pos`` (2,) [m] field coordinates or ``None``."""
        if self._waiting_for_ball and ball_pos is not None:
            if self._restart_pos is None:
                self._restart_pos = np.array(ball_pos, dtype=np.float64)
            elif float(np.hypot(*(ball_pos - self._restart_pos))) >= self.release_distance:
                self._state = GameState.RUNNING
                self._waiting_for_ball = False
        return self._state

    def our_keeper_id(self) -> int | None:
        """Robot id of our keeper (``None`` before the first message)."""
        return self.keeper_ids[self.team]

    def their_keeper_id(self) -> int | None:
        """Robot id of the opponents' keeper."""
        return self.keeper_ids["yellow" if self.team == "blue" else "blue"]


def command_for(state: GameState, team: str) -> int:
    """The referee command that puts ``team`` (blue or yellow) in ``state`` at once: STOP,
    FORCE_START (RUNNING), PREPARE_KICKOFF_x or DIRECT_FREE_x of the executing colour."""
    colour = check_colour(team)
    other = "yellow" if colour == "blue" else "blue"
    table = {
        GameState.STOP: _R.STOP,
        GameState.RUNNING: _R.FORCE_START,
        GameState.KICKOFF_US: _KICK[colour],
        GameState.KICKOFF_THEM: _KICK[other],
        GameState.FREE_KICK_US: _DIRECT[colour],
        GameState.FREE_KICK_THEM: _DIRECT[other],
    }
    return int(table[state])


_KICK = {"blue": _R.PREPARE_KICKOFF_BLUE, "yellow": _R.PREPARE_KICKOFF_YELLOW}
_DIRECT = {"blue": _R.DIRECT_FREE_BLUE, "yellow": _R.DIRECT_FREE_YELLOW}


def referee_message(
    timestamp: float,
    command: int,
    command_counter: int,
    command_timestamp: float,
    *,
    blue_keeper: int = 0,
    yellow_keeper: int = 0,
    blue_on_positive_half: bool = False,
    stage: int = _R.NORMAL_FIRST_HALF,
    blue_score: int = 0,
    yellow_score: int = 0,
) -> ref_pb2.Referee:
    """A complete ``Referee`` message (times [s, Unix], converted to µs)."""
    msg = ref_pb2.Referee()
    msg.packet_timestamp = round(timestamp * 1e6)
    msg.stage = stage  # type: ignore[assignment]
    msg.command = command  # type: ignore[assignment]
    msg.command_counter = command_counter
    msg.command_timestamp = round(command_timestamp * 1e6)
    for info, name, keeper, score in (
        (msg.yellow, "yellow", yellow_keeper, yellow_score),
        (msg.blue, "blue", blue_keeper, blue_score),
    ):
        info.name = f"ssl-pass {name}"
        info.score = score
        info.red_cards = 0
        info.yellow_cards = 0
        info.timeouts = 4
        info.timeout_time = 300_000_000
        info.goalkeeper = keeper
    msg.blue_team_on_positive_half = blue_on_positive_half
    msg.source_identifier = "ssl-pass"
    return msg


__all__ = ["TEAMS", "GameStateMapper", "check_colour", "command_for", "referee_message"]

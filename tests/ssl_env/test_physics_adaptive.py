"""The adaptive solver (issue 12): frames in which no contact can occur solve with one pymunk
iteration; everything else with all of them. Compared against ``adaptive_solver=False``."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

from heuristics.geometry import Field
from heuristics.passes import KickType
from ssl_env.physics import TEAMS, KickCommand, PhysicsConfig, RobotCommand, Simulation
from ssl_env.sim_types import SOLVER_ITERATIONS

FIELD = Field.div_a()
FRONT = 0.0715
BALL_R = 0.0215
ROBOT_R = PhysicsConfig().robot_radius


def test_config_rejects_a_non_bool_adaptive_solver() -> None:
    with pytest.raises(ValueError, match="adaptive_solver must be a bool"):
        PhysicsConfig(adaptive_solver=1)  # type: ignore[arg-type]


def kick_case(case: str, adaptive: bool) -> tuple[np.ndarray, list[tuple[str, int | None]], int]:
    """A recorded kick from blue 0 at (-3, 0): ``case`` "pass" (6.5 m/s straight to a dribbling
    receiver 4 m away, a yellow robot running past the line), "wall" (6.5 m/s straight into
    the side wall, the ball bouncing back across a robot) or "chip" (5 m/s chip over a yellow
    robot, hopping to rest). Returns the ball positions (frames, 3), the events (kind, robot)
    and the number of quiet frames."""
    sim = Simulation(FIELD, 2, 2, PhysicsConfig(adaptive_solver=adaptive))
    heading = {"pass": 0.0, "wall": 1.2, "chip": 0.0}[case]
    kicker = np.array([-3.0, 0.0])
    direction = np.array([np.cos(heading), np.sin(heading)])
    ball = kicker + direction * (FRONT + BALL_R + 0.001)
    receiver = [1.0, 0.0] if case == "pass" else [2.0, 3.5]
    yellow = {
        "pass": [[-1.0, -1.5], [3.0, 2.0]],
        "wall": [[-1.0, -1.5], [0.6, 3.15]],  # the second on the way back from the wall
        "chip": [[-1.8, 0.0], [3.0, 2.0]],
    }[case]
    sim.reset(
        ball,
        [kicker, receiver],
        yellow,
        blue_orientation=[heading, np.pi],
        yellow_orientation=[0.0, 0.0],
    )
    kind = KickType.CHIP if case == "chip" else KickType.STRAIGHT
    speed = 5.0 if case == "chip" else 6.5
    sim.set_command("blue", 0, RobotCommand(tuple(kicker), heading, kick=KickCommand(kind, speed)))
    sim.set_command("blue", 1, RobotCommand(tuple(receiver), np.pi, dribble=True))
    if case == "pass":  # crosses the pass line behind the ball
        sim.set_command("yellow", 0, RobotCommand((-1.0, 1.5), 0.0))
    gen = np.random.default_rng(0)
    balls, events, quiet = [], [], 0
    for _ in range(240):
        events += [(e.kind, e.robot) for e in sim.step(gen)]
        quiet += sim._iterations != SOLVER_ITERATIONS
        balls.append(sim.ball_pos3)
    return np.array(balls), events, quiet


@pytest.mark.parametrize("case", ["pass", "wall", "chip"])
def test_adaptive_solver_keeps_recorded_kicks_within_5mm(case: str) -> None:
    fine, fine_events, fine_quiet = kick_case(case, adaptive=False)
    ball, events, quiet = kick_case(case, adaptive=True)
    assert fine_quiet == 0
    assert quiet > 60  # the adaptive run did solve many frames with one iteration
    assert events == fine_events
    assert events[0] == ("kick", 0)
    expected = {"pass": "pass_received", "wall": "touch", "chip": None}[case]
    if expected is not None:
        assert expected in [k for k, _ in events]
    assert float(np.max(np.linalg.norm(ball - fine, axis=1))) < 0.005


def test_quiet_frames_have_no_contacts() -> None:
    """Random commands (a third of the targets at the ball, kicks and dribbling): after every
    frame solved quietly no two robots' bounding circles overlap, the ball touches no robot
    (but its holder's dribbler, also one that captured a ball resting there at the frame's
    start) and no wall, and no touch happened."""
    gen = np.random.default_rng(7)
    quiet_frames = 0
    for field, n in ((Field.div_a(), 11), (Field.div_b(), 6)):
        sim = Simulation(field, n, n)
        walls = field.rect_with_boundary
        for k in range(1500):
            if k % 20 == 0:
                for team in TEAMS:
                    for i in range(n):
                        target = (
                            gen.uniform(-1, 1) * walls.x_max,
                            gen.uniform(-1, 1) * walls.y_max,
                        )
                        if gen.random() < 0.3:
                            target = tuple(sim.ball_pos + gen.normal(0, 0.3, 2))
                        kick = KickCommand(KickType(int(gen.integers(2))), gen.uniform(1, 6.5))
                        cmd = RobotCommand(
                            target,
                            gen.uniform(-4, 4),
                            dribble=bool(gen.random() < 0.5),
                            kick=kick if gen.random() < 0.5 else None,
                        )
                        sim.set_command(team, i, cmd)
            events = sim.step(gen)
            holder = sim.possession  # (a capture without contact comes before the solver)
            if sim._iterations == SOLVER_ITERATIONS:
                continue
            quiet_frames += 1
            assert not [e for e in events if e.kind in ("touch", "interception")]
            pos = np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")])
            gap = np.linalg.norm(pos[:, None] - pos[None], axis=-1) + np.eye(len(pos))
            assert gap.min() > 2 * ROBOT_R
            held = None if holder is None else (0 if holder[0] == "blue" else n) + holder[1]
            to_ball = np.linalg.norm(pos - sim.ball_pos, axis=1)
            if held is not None:
                to_ball[held] = np.inf
            assert to_ball.min() > ROBOT_R + BALL_R
            assert np.all(np.abs(pos) < (walls.x_max - ROBOT_R, walls.y_max - ROBOT_R))
    assert quiet_frames > 300


def test_adaptive_solver_copies_continue_bit_identically() -> None:
    """Mid-run (a pass in flight, quiet and contact frames ahead) a pickled and a deep-copied
    simulation continue exactly as the original, iterations included."""
    sim = Simulation(FIELD, 2, 2)
    sim.reset([-3.0 + FRONT + BALL_R + 0.001, 0.0], [[-3.0, 0.0], [1.0, 0.0]], [[-1, 1], [3, 2]])
    sim.set_command(
        "blue", 0, RobotCommand((-3.0, 0.0), 0.0, kick=KickCommand(KickType.STRAIGHT, 5.0))
    )
    sim.set_command("blue", 1, RobotCommand((1.0, 0.0), np.pi, dribble=True))
    gen = np.random.default_rng(3)
    for _ in range(20):
        sim.step(gen)
    copies = [pickle.loads(pickle.dumps(sim)), copy.deepcopy(sim)]
    gens = [copy.deepcopy(gen) for _ in copies]
    for _ in range(120):
        sim.step(gen)
        for other, g in zip(copies, gens, strict=True):
            other.step(g)
            assert other._iterations == sim._iterations
            assert np.array_equal(other.ball_pos3, sim.ball_pos3)
            assert np.array_equal(other.robot_pos("blue"), sim.robot_pos("blue"))


def drive(adaptive: bool) -> tuple[np.ndarray, int]:
    """Two blue robots drive at each other from 3 m apart and push (free while apart, in the
    solver once near), a yellow one crosses the field alone and turns. Returns every robot's
    position and orientation per frame (frames, 3, 3) and the frames with a robot detached."""
    sim = Simulation(FIELD, 2, 1, PhysicsConfig(adaptive_solver=adaptive))
    sim.reset([0.0, 3.0], [[-1.5, -1.0], [1.5, -1.0]], [[-4.0, 2.0]])
    sim.set_command("blue", 0, RobotCommand((1.0, -1.0), 0.0))
    sim.set_command("blue", 1, RobotCommand((-1.0, -1.0), np.pi))
    sim.set_command("yellow", 0, RobotCommand((4.0, 1.0), 2.5))
    gen = np.random.default_rng(0)
    states, detached = [], 0
    for _ in range(240):
        sim.step(gen)
        detached += bool(sim._detached.any())
        pos = np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")])
        ang = np.concatenate([sim.robot_orientation("blue"), sim.robot_orientation("yellow")])
        states.append(np.column_stack([pos, ang]))
    return np.array(states), detached


def test_free_robots_move_as_in_the_solver_to_rounding() -> None:
    fine, fine_detached = drive(adaptive=False)
    fast, detached = drive(adaptive=True)
    assert fine_detached == 0
    assert detached > 100
    # they did meet and push (centres closer than two radii plus 1 cm)
    assert np.min(np.linalg.norm(fine[:, 0, :2] - fine[:, 1, :2], axis=1)) < 2 * ROBOT_R + 0.01
    assert float(np.max(np.abs(fast[..., :2] - fine[..., :2]))) < 1e-6
    turn = (fast[..., 2] - fine[..., 2] + np.pi) % (2 * np.pi) - np.pi  # (+-pi are one heading)
    assert float(np.max(np.abs(turn))) < 1e-6

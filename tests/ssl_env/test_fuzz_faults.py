"""Regression tests of the faults the fuzzing round found (issue 15), env and physics side."""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import ssl_env
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS, Field
from heuristics.pipeline import PassPipeline
from heuristics.scenes import random_world
from heuristics.world import MIN_ROBOT_LIMIT, RobotLimits
from ssl_env.physics import Simulation
from ssl_env.scenarios import (
    MAX_OPPONENT_SPEED,
    MIN_OPPONENT_SPEED,
    OPPONENT_PROFILES,
    make_config,
    sample_start,
)

FIELD = Field.div_a()
NONE = np.zeros((0, 2))
FRONT = 0.0715
_SOAK = Path(__file__).resolve().parents[2] / "bench" / "soak.py"


@pytest.fixture(scope="module")
def soak() -> ModuleType:
    spec = importlib.util.spec_from_file_location("soak", _SOAK)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["soak"] = module
    spec.loader.exec_module(module)
    return module


def _overlap(sim: Simulation, soak: ModuleType) -> float:
    """Deepest overlap [m] of the ball with any robot (the soak's geometric check)."""
    pos = np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")])
    ori = np.concatenate([sim.robot_orientation("blue"), sim.robot_orientation("yellow")])
    return float(soak.robot_ball_overlap(pos, ori, sim.ball_pos3[:2], FRONT).max())


# ----------------------------------------------------------------------------- ghost ball
@pytest.mark.parametrize(
    ("ball_x", "vel_x", "z"),
    [
        (-0.03, 0.1, 0.5),  # drops onto the robot's top, near its centre
        (-0.5, 1.5, 0.3),  # a chip's descent that ends inside the robot
        (0.04, 0.0, 0.4),  # lands in front of the centre, inside the dribbler chord
        (-0.3, 1.0, 0.16),  # just above the robots, comes down at the robot's back
    ],
)
def test_a_ball_coming_down_onto_a_robot_lands_outside_it(
    soak: ModuleType, ball_x: float, vel_x: float, z: float
) -> None:
    sim = Simulation(FIELD, 1, 0)
    sim.reset([ball_x, 0.0], [[0.0, 0.0]], NONE, ball_vel=[vel_x, 0.0], ball_z=z, ball_spin=(0, 0))
    rng = np.random.default_rng(0)
    touches = 0
    worst = 0.0
    for _ in range(240):  # 4 s
        touches += sum(e.kind == "touch" for e in sim.step(rng))
        if sim.ball_pos3[2] <= sim.config.ball.max_interceptable_height:
            worst = max(worst, _overlap(sim, soak))
    assert touches >= 1  # it hit the robot instead of passing through it
    assert worst <= 1e-9
    assert np.hypot(*sim.ball_pos) > ROBOT_RADIUS  # it does not rest inside the robot


def test_a_low_ball_does_not_pass_through_a_robot_it_comes_down_beside() -> None:
    # A chip coming down at 0.12-0.14 m next to a robot used to keep its "ghost" flag and pass
    # through the robot below the robot height; now it touches the robot at once.
    sim = Simulation(FIELD, 1, 0)
    # from z = 0.16 m it comes below the robot height 45 ms later at x = -0.10 m, inside the
    # robot's reach (R + r = 0.1115 m)
    sim.reset([-0.17, 0.0], [[0.0, 0.0]], NONE, ball_vel=[1.5, 0.0], ball_z=0.16, ball_spin=(0, 0))
    rng = np.random.default_rng(0)
    touched = False
    for _ in range(60):
        touched |= any(e.kind == "touch" for e in sim.step(rng))
        assert sim.ball_pos[0] < -ROBOT_RADIUS  # bounced at the robot's back, not through it
    assert touched


def test_a_ball_squeezed_into_a_robot_is_pushed_out_at_the_frame_end(soak: ModuleType) -> None:
    sim = Simulation(FIELD, 1, 0)
    sim.reset([-0.08, 0.0], [[0.0, 0.0]], NONE)  # 3 cm deep in the robot's back
    assert _overlap(sim, soak) > 0.02
    sim.step(np.random.default_rng(0))
    assert _overlap(sim, soak) <= 0.01


def test_attack_4v3_seed_163_random_masked_actions_has_no_ball_inside_a_robot(
    soak: ModuleType,
) -> None:
    # the fuzzing's replayable case (a chip landing inside an opponent, then at rest there for
    # ~19 s): replayed with the soak's checks every physics frame
    tally = soak.replay("attack_4v3", 163)
    assert tally.total_frames > 0
    assert tally.violations["ball_in_robot"] == 0
    assert tally.violations["ball_stuck"] == 0
    assert tally.total_violations == 0, tally.first


def test_soak_is_deterministic_and_counts_frames(soak: ModuleType) -> None:
    a = soak.soak(600, seed=3, jobs=["pass_3v2", "keepaway_3v2"])
    b = soak.soak(600, seed=3, jobs=["pass_3v2", "keepaway_3v2"])
    assert a.as_dict() == b.as_dict()
    assert a.total_frames >= 600
    assert set(a.frames) == {"pass_3v2", "keepaway_3v2"}
    with pytest.raises(ValueError, match="unknown job"):
        soak.soak(10, jobs=["nope"])


def test_soak_checker_detects_a_ball_inside_a_robot(soak: ModuleType) -> None:
    env = ssl_env.parallel_env("pass_3v2")
    env.reset(seed=0)
    tally = soak.Tally()
    checker = soak.EpisodeChecker(env, "pass_3v2", 0, tally)
    sim = env._sim
    state = sim.get_state()
    # put the ball onto an opponent's centre, then check without stepping
    robot = state.yellow_pos[1]
    sim.set_state(dataclasses.replace(state, ball_pos3=np.array([*robot, 0.0])))
    checker.check_frame([])
    assert tally.violations["ball_in_robot"] == 1
    del sim.step


# ----------------------------------------------------------------------------- config values
def test_opponent_speed_is_bounded() -> None:
    make_config("pass_3v2", opponent_speed=MAX_OPPONENT_SPEED)
    make_config("pass_3v2", opponent_speed=MIN_OPPONENT_SPEED)
    for bad in (MAX_OPPONENT_SPEED * 1.01, 1000.0, MIN_OPPONENT_SPEED / 2):
        with pytest.raises(ValueError, match="opponent_speed"):
            make_config("pass_3v2", opponent_speed=bad)


@pytest.mark.parametrize(("n_blue", "n_yellow"), [(6, 3), (11, 5), (3, 6), (2, 1)])
@pytest.mark.parametrize("team", ["blue", "yellow"])
def test_kickoff_with_unequal_teams_puts_every_robot_on_its_own_spot(
    n_blue: int, n_yellow: int, team: str
) -> None:
    opponents = (("keeper",),) + (("zone",),) * (n_yellow - 1)
    cfg = make_config("game_11v11", n_blue=n_blue, n_yellow=n_yellow, opponents=opponents)
    for seed in range(10):
        start = sample_start(cfg, np.random.default_rng(seed), kickoff_team=team)
        pos = np.concatenate([start.blue_pos, start.yellow_pos])
        gaps = np.linalg.norm(pos[:, None] - pos[None], axis=2) + np.eye(len(pos))
        assert gaps.min() > 2 * ROBOT_RADIUS, (seed, gaps.min())
        # everybody in its own half (blue defends -x), the kicker behind the ball
        assert np.all(start.blue_pos[:, 0] <= 0.0)
        assert np.all(start.yellow_pos[:, 0] >= 0.0)
        kicker = start.blue_pos if team == "blue" else start.yellow_pos
        assert np.min(np.linalg.norm(kicker, axis=1)) < ROBOT_RADIUS + BALL_RADIUS + 0.1


def test_yellow_kickoff_in_a_6v3_game_after_our_goal() -> None:
    env = ssl_env.parallel_env(
        "game_6v6", n_yellow=3, opponents=(("keeper",), ("zone",), ("passive",))
    )
    env.reset(seed=4)
    env._kickoff("yellow")  # what a goal of ours triggers
    sim = env._sim
    assert sim is not None
    pos = np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")])
    gaps = np.linalg.norm(pos[:, None] - pos[None], axis=2) + np.eye(len(pos))
    assert gaps.min() > 2 * ROBOT_RADIUS


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"reward": {"goal": "x"}}, r"reward\['goal'\] must be a real number"),
        ({"reward": {"goal": "5"}}, r"reward\['goal'\]"),
        ({"reward": {"goal": True}}, r"reward\['goal'\]"),
        ({"kick_noise": "0.1"}, "kick_noise must be a number"),
        ({"kick_noise": 0.6}, "kick_noise"),
        ({"shoot_threshold": None}, "shoot_threshold must be a number"),
        ({"region": "abcd"}, r"region must be \(x_min, x_max, y_min, y_max\)"),
        ({"region": (0, 1, 2)}, "region must be"),
        ({"start_region": (0.0, "a", 0.0, 1.0)}, "start_region must be"),
        ({"opponent_speed": "1"}, "opponent_speed must be a positive number"),
        ({"n_yellow": 0, "opponents": ()}, "yellow_keeper=True needs an opponent"),
        ({"opponents": (("keeper",), ("keeper",))}, r"opponents\[1\] may not play 'keeper'"),
        ({"start_region": (0.3, 0.35, 0.0, 0.05)}, "start_region .* too small"),
        ({"start_region": (4.4, 4.5, 0.0, 0.5)}, "start_region .* too small"),
        (
            {"scenario": "keepaway_3v2", "start_region": (0.0, 0.5, 0.0, 0.5)},
            "start_region .* too small",
        ),
    ],
)
def test_bad_values_fail_at_construction_naming_the_argument(
    overrides: dict[str, object], message: str
) -> None:
    overrides = dict(overrides)
    scenario = str(overrides.pop("scenario", "pass_3v2"))
    with pytest.raises(ValueError, match=message):
        ssl_env.parallel_env(scenario, **overrides)


def test_numeric_reward_weights_still_accepted() -> None:
    cfg = make_config("pass_3v2", reward={"goal": 5, "conceded": -2.5})
    assert cfg.reward.goal == 5.0 and isinstance(cfg.reward.goal, float)


def test_n_yellow_zero_without_keeper_resets() -> None:
    env = ssl_env.parallel_env("pass_3v2", n_yellow=0, opponents=(), yellow_keeper=False)
    observations, _ = env.reset(seed=0)
    assert set(observations) == set(env.possible_agents)


def test_smallest_accepted_start_region_resets() -> None:
    env = ssl_env.parallel_env("pass_3v2", start_region=(0.3, 0.5, 0.0, 0.2))
    env.reset(seed=0)


def test_opponent_profile_keeper_is_rejected_by_make_config() -> None:
    field_players = [p for p in OPPONENT_PROFILES if p != "keeper"]
    for profile in field_players:
        make_config("pass_3v2", opponent_profile=profile)
    with pytest.raises(ValueError, match="opponent_profile must be one of"):
        make_config("pass_3v2", opponent_profile="keeper")


@pytest.mark.parametrize("seed", [-1, 1.5, "3", True])
def test_reset_seed_must_be_a_non_negative_integer(seed: object) -> None:
    env = ssl_env.parallel_env("pass_3v2")
    with pytest.raises(ValueError, match=r"reset\(seed=.*\): seed must be a non-negative"):
        env.reset(seed=seed)  # type: ignore[arg-type]


# ----------------------------------------------------------------------------- pipeline
def test_pipeline_world_with_bad_limits_is_a_named_error() -> None:
    world = random_world(np.random.default_rng(1))
    with pytest.raises(ValueError, match="our_limits must be a RobotLimits"):
        dataclasses.replace(world, our_limits="x")
    with pytest.raises(ValueError, match="their_limits must be a RobotLimits"):
        dataclasses.replace(world, their_limits=None)


@pytest.mark.parametrize(
    "key", ["v_max", "acc_max", "brk_max", "vel_max_w", "acc_max_w", "max_straight_kick"]
)
def test_absurd_robot_limits_are_rejected(key: str) -> None:
    with pytest.raises(ValueError, match=f"RobotLimits.{key} must be at least"):
        RobotLimits(**{key: 1e-6})
    with pytest.raises(ValueError, match=f"RobotLimits.{key} must be positive and finite"):
        RobotLimits(**{key: "3"})  # type: ignore[arg-type]


def test_pipeline_at_the_smallest_accepted_limits_runs() -> None:
    world = random_world(np.random.default_rng(1))
    slow = RobotLimits(
        **{k: MIN_ROBOT_LIMIT for k in ("v_max", "acc_max", "brk_max", "vel_max_w", "acc_max_w")}
    )
    out = PassPipeline().run(
        dataclasses.replace(world, our_limits=slow, their_limits=slow),
        rng=np.random.default_rng(0),
    )
    assert out.world.our_limits == slow


@pytest.mark.slow
def test_soak_script_finds_no_violation(tmp_path: Path) -> None:
    # ~1-3 min on 2 cores: 40,000 physics frames over every job, in two processes
    import json
    import subprocess

    out = tmp_path / "soak.json"
    proc = subprocess.run(
        [
            sys.executable,
            str(_SOAK),
            "--frames",
            "40000",
            "--processes",
            "2",
            "--seed",
            "7",
            "--json",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=1800,
        check=False,
    )
    data = json.loads(out.read_text())
    assert data["total_frames"] >= 40_000
    assert len(data["frames"]) == 7  # every scenario and the noisy one
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert sum(data["violations"].values()) == 0, data["first"]

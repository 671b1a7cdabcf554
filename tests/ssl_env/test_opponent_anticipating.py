"""The ``anticipating`` opponent profile and the ``strong`` opponent preset (issue 14 §2).

Crafted worlds: in the team frame (the profile's own: it defends -x, the carrier attacks -x)
for the command it gives, and in the simulator (field frame: blue attacks +x, yellow defends
+x) for where it actually gets to.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import ssl_env
from heuristics.geometry import BALL_RADIUS, CENTER_TO_DRIBBLER, Field
from heuristics.passes import KickType
from heuristics.world import WorldState
from ssl_env import skills
from ssl_env.opponents import (
    OpponentConfig,
    OpponentTeam,
    TeamContext,
    anticipating,
    lane_cuts,
    likely_lanes,
)
from ssl_env.physics import Event, KickCommand, RobotCommand, Simulation

FIELD = Field.div_a()
GEN = np.random.default_rng(0)
CFG = OpponentConfig()
CARRIER = np.array([1.0, 0.0])
RECEIVER_A = np.array([-1.0, 1.5])  # team frame: the attackers play towards -x
RECEIVER_B = np.array([-1.0, -1.5])


def _facing(target: np.ndarray) -> float:
    return math.atan2(*(target - CARRIER)[::-1])


def team_world(
    heading: float, defenders: list[list[float]], ball_vel: tuple[float, float] = (0.0, 0.0)
) -> WorldState:
    """Team frame: attacker 0 carries the ball at its dribbler facing ``heading``; attackers 1
    and 2 are the receivers A (left) and B (right); no keepers."""
    reach = CENTER_TO_DRIBBLER + BALL_RADIUS
    ball = CARRIER + reach * np.array([math.cos(heading), math.sin(heading)])
    return WorldState(
        field=FIELD,
        ball_pos=ball,
        ball_vel=np.array(ball_vel),
        our_pos=np.array(defenders),
        our_vel=np.zeros((len(defenders), 2)),
        their_pos=np.array([CARRIER, RECEIVER_A, RECEIVER_B]),
        their_vel=np.zeros((3, 2)),
        their_orientation=np.array([heading, 0.0, 0.0]),
        our_keeper=None,
        their_keeper=None,
    )


def ctx_for(world: WorldState, carrier: int | None) -> TeamContext:
    return TeamContext(
        config=CFG, marks={}, zone_index={}, home=world.our_pos.copy(), carrier=carrier
    )


def distance_to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    u = b - a
    t = float(np.clip((p - a) @ u / (u @ u), 0.0, 1.0))
    return float(np.hypot(*(p - (a + t * u))))


def test_lanes_are_ranked_by_the_carriers_orientation() -> None:
    world = team_world(_facing(RECEIVER_A), [[-2.5, 0.0]])
    lanes = likely_lanes(world, 0, CFG)
    assert [j for j, _ in lanes] == [1, 2]
    assert lanes[0][1] == pytest.approx(1.0)  # faced exactly: full weight
    assert lanes[1][1] == 0.0  # 74 degrees off: outside the 45-degree cone
    # halfway between A and a bit towards B: A still first, with a weight below 1
    half = _facing(RECEIVER_A) - 0.3
    lanes = likely_lanes(team_world(half, [[-2.5, 0.0]]), 0, CFG)
    assert lanes[0][0] == 1 and 0.0 < lanes[0][1] < 1.0
    turned = likely_lanes(team_world(_facing(RECEIVER_B), [[-2.5, 0.0]]), 0, CFG)
    assert [j for j, _ in turned] == [2, 1]


def test_it_cuts_the_lane_the_carrier_faces_and_changes_lane_when_it_turns() -> None:
    for target, other in ((RECEIVER_A, RECEIVER_B), (RECEIVER_B, RECEIVER_A)):
        world = team_world(_facing(target), [[-2.5, 0.0]])
        cmd = anticipating(world, 0, ctx_for(world, 0), GEN)
        spot = np.array(cmd.target_pos)
        assert distance_to_segment(spot, CARRIER, target) < 1e-9
        assert distance_to_segment(spot, CARRIER, other) > 0.3
        # it stays off the carrier and off the receiver (lane_*_distance)
        assert np.hypot(*(spot - CARRIER)) >= CFG.lane_passer_distance - 1e-9
        assert np.hypot(*(spot - target)) >= CFG.lane_receiver_distance - 1e-9


def test_two_defenders_cut_two_lanes_the_nearer_takes_the_likelier() -> None:
    world = team_world(_facing(RECEIVER_A), [[-2.0, -1.0], [-0.5, 1.0]])
    cuts = lane_cuts(world, 0, [0, 1], CFG)
    # robot 1 is nearer lane A (the faced one) and takes it; robot 0 cuts lane B
    assert distance_to_segment(cuts[1], CARRIER, RECEIVER_A) < 1e-9
    assert distance_to_segment(cuts[0], CARRIER, RECEIVER_B) < 1e-9
    team = OpponentTeam(["anticipating", "anticipating"], keeper=None)
    cmds = team.commands(world, GEN)
    for r in (0, 1):
        assert np.allclose(cmds[r].target_pos, cuts[r])
    # a third defender has no lane left: it presses the carrier like an interceptor
    world3 = team_world(_facing(RECEIVER_A), [[-2.0, -1.0], [-0.5, 1.0], [-3.0, 0.0]])
    assert sorted(lane_cuts(world3, 0, [0, 1, 2], CFG)) == [0, 1]
    cmd = OpponentTeam(["anticipating"] * 3, keeper=None).commands(world3, GEN)[2]
    assert np.hypot(*(np.array(cmd.target_pos) - world3.ball_pos)) < 0.6


def test_after_the_kick_it_heads_for_the_earliest_reachable_interception_point() -> None:
    heading = _facing(RECEIVER_A)
    kick = 3.0 * np.array([math.cos(heading), math.sin(heading)])
    world = team_world(heading, [[-1.5, 0.5]], ball_vel=(float(kick[0]), float(kick[1])))
    ctx = ctx_for(world, None)
    cmd = anticipating(world, 0, ctx, GEN)
    assert cmd == skills.intercept_ball(world, 0, config=CFG.skills)
    assert cmd.dribble


def test_bad_config_is_named() -> None:
    with pytest.raises(ValueError, match="anticipation_cone"):
        OpponentConfig(anticipation_cone=0.0)
    with pytest.raises(ValueError, match="lane_passer_distance"):
        OpponentConfig(lane_passer_distance=-1.0)


# ----------------------------------------------------------------------------- simulator
def _play(
    sim: Simulation, team: OpponentTeam, frames: int, hold: RobotCommand | None
) -> list[Event]:
    events: list[Event] = []
    for _ in range(frames):
        yellow = sim.world_state("yellow", our_keeper=None, their_keeper=None)
        sim.set_commands("yellow", team.commands(yellow, GEN), team_frame=True)
        if hold is not None:
            sim.set_command("blue", 0, hold)
        new = sim.step(GEN)
        events += new
    return events


def _carrier_sim(heading: float, yellow: list[float]) -> Simulation:
    """Field frame: blue 0 at the origin holds the ball facing ``heading``; receivers at
    (2, ±1.5); one yellow robot."""
    sim = Simulation(FIELD, 3, 1)
    reach = CENTER_TO_DRIBBLER + BALL_RADIUS
    ball = [reach * math.cos(heading), reach * math.sin(heading)]
    sim.reset(
        ball,
        [[0.0, 0.0], [2.0, 1.5], [2.0, -1.5]],
        [yellow],
        blue_orientation=[heading, 0.0, 0.0],
    )
    return sim


def test_in_the_simulator_it_gets_into_the_faced_lane_then_the_new_one() -> None:
    a, b = np.array([2.0, 1.5]), np.array([2.0, -1.5])
    origin = np.zeros(2)
    face_a = math.atan2(1.5, 2.0)
    sim = _carrier_sim(face_a, [3.5, -0.5])
    team = OpponentTeam(["anticipating"], keeper=None)
    _play(sim, team, 90, RobotCommand((0.0, 0.0), face_a, dribble=True))
    assert sim.possession == ("blue", 0)
    pos = sim.robot_pos("yellow")[0]
    assert distance_to_segment(pos, origin, a) < 0.1
    # the carrier turns to B (a fresh start with the defender where it stood)
    face_b = math.atan2(-1.5, 2.0)
    sim = _carrier_sim(face_b, [float(pos[0]), float(pos[1])])
    _play(sim, team, 120, RobotCommand((0.0, 0.0), face_b, dribble=True))
    pos = sim.robot_pos("yellow")[0]
    assert distance_to_segment(pos, origin, b) < 0.1
    assert distance_to_segment(pos, origin, a) > 0.3


def test_in_the_simulator_it_intercepts_a_pass() -> None:
    """Blue 0 passes from (-3, 0) to blue 1 at (3, 0); the anticipating robot starts 1.2 m off
    the lane, steps into it and takes the ball before blue 1 does."""
    sim = Simulation(FIELD, 2, 1)
    gap = CENTER_TO_DRIBBLER + BALL_RADIUS + 0.001
    sim.reset([-3.0 + gap, 0.0], [[-3.0, 0.0], [3.0, 0.0]], [[0.0, 1.2]])
    sim.set_command(
        "blue", 0, RobotCommand((-2.95, 0.0), 0.0, kick=KickCommand(KickType.STRAIGHT, 4.0))
    )
    events = _play(sim, OpponentTeam(["anticipating"], keeper=None), 180, None)
    first = next(e for e in events if e.kind == "interception")
    assert first.team == "yellow"
    assert not [e for e in events if e.kind == "pass_received" and e.time < first.time]


# ----------------------------------------------------------------------------- preset, env
def test_strong_preset_overrides_and_explicit_overrides_win() -> None:
    cfg = ssl_env.make_config("attack_4v3", opponent_preset="strong")
    assert cfg.opponents == (("keeper",), ("anticipating",), ("anticipating",))
    assert cfg.opponent_speed == 1.0
    faster = ssl_env.make_config("attack_4v3", opponent_preset="strong", opponent_speed=1.3)
    assert faster.opponent_speed == 1.3
    mixed = ssl_env.make_config("attack_4v3", opponent_preset="strong", opponent_profile="zone")
    assert mixed.opponents[1:] == (("zone",), ("zone",))
    keepaway = ssl_env.make_config("keepaway_3v2", opponent_preset="strong")
    assert keepaway.opponents == (("anticipating",), ("anticipating",))
    with pytest.raises(ValueError, match="opponent_preset must be one of"):
        ssl_env.make_config("attack_4v3", opponent_preset="weak")
    with pytest.raises(ValueError, match="'nope'"):
        ssl_env.parallel_env("attack_4v3", opponent_preset="nope")


def test_evaluate_accepts_the_preset() -> None:
    from train.evaluate import Args, env_overrides

    out = env_overrides("attack_4v3", opponent_preset="strong", dynamic_scoring=False)
    assert out == {"opponent_preset": "strong", "dynamic_scoring": False}
    Args(scenario="attack_4v3", opponent_preset="strong").validate()
    with pytest.raises(ValueError, match="--opponent-preset"):
        Args(scenario="attack_4v3", opponent_preset="weak").validate()


def test_strong_opponents_keep_the_robot_limits_and_are_deterministic() -> None:
    def run(seed: int, speed: float) -> tuple[list[bytes], float]:
        env = ssl_env.parallel_env(
            "attack_4v3", opponent_preset="strong", opponent_speed=speed, max_episode_time=6.0
        )
        raw = env.unwrapped if hasattr(env, "unwrapped") else env
        obs, infos = env.reset(seed=seed)
        trace = [obs["blue_0"]["observation"].tobytes()]
        fastest = 0.0
        while env.agents:
            obs, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
            trace.append(next(iter(obs.values()))["observation"].tobytes())
            vel = raw._sim.robot_vel("yellow")
            fastest = max(fastest, float(np.max(np.hypot(vel[:, 0], vel[:, 1]))))
        return trace, fastest

    first, fastest = run(11, 1.0)
    again, _ = run(11, 1.0)
    assert first == again
    limit = ssl_env.physics.PhysicsConfig().yellow_limits.v_max
    assert 0.5 < fastest <= limit + 1e-6
    _, fast = run(11, 1.5)
    assert fast <= 1.5 * limit + 1e-6


@pytest.mark.slow
def test_static_selector_completes_fewer_than_70_percent_against_strong() -> None:
    """The static phase selector on attack_4v3 against ``strong`` completes fewer than 70 % of
    its tracked passes on 800 episodes (env v2: 0.651 on 289 passes, re-planning at 20 Hz; 0.596
    with ``replan_hz=0``), and the Wilson 95 % upper bound stays below 0.75. 200 episodes (69
    passes) left the upper bound at 0.78: too few passes to bound it."""
    from train.stats import wilson_interval

    env = ssl_env.parallel_env(
        "attack_4v3", opponent_preset="strong", dynamic_scoring=False, persist_statistics=True
    )
    for k in range(800):
        _, infos = env.reset(seed=7000 + k)
        while env.agents:
            _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
    stats = env.pass_statistics
    w = wilson_interval(stats.n_successful, stats.n_passes)
    assert stats.n_passes >= 250
    assert stats.n_successful / stats.n_passes < 0.70, (stats.n_successful, stats.n_passes)
    assert w.ci_high < 0.75, (stats.n_successful, stats.n_passes)


def test_adaptation_bench_arms_and_paired_comparison(tmp_path: Path) -> None:
    """bench/adaptation.py: a preset arm and a profile arm get the right overrides; one short
    paired arm writes its JSON and picture and compares dynamic with static."""
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    import adaptation

    strong = adaptation.arm_overrides("attack_4v3", "strong", False, None)
    assert strong == {
        "opponent_preset": "strong",
        "dynamic_scoring": False,
        "persist_statistics": True,
    }
    passive = adaptation.arm_overrides("pass_3v2", "passive", True, 1.2)
    assert passive["opponents"] == (("keeper",), ("passive",))
    assert passive["opponent_speed"] == 1.2 and "dynamic_scoring" not in passive
    arm = adaptation.run_arm("pass_3v2", "passive", 5, 1, 2, tmp_path, save_every=1)
    assert (tmp_path / "adaptation_passive.json").is_file()
    assert (tmp_path / "adaptation_passive.png").is_file()
    on, off = arm["runs"]
    assert on["dynamic_scoring"] and not off["dynamic_scoring"]
    assert on["episodes"] == off["episodes"] >= 1
    assert sum(off["passes_per_episode"]) == off["n_passes"] == len(off["ratio_series"])
    assert arm["comparison"]["episodes"] == on["episodes"]
    with pytest.raises(ValueError, match="dynamic"):
        adaptation.run_arm("pass_3v2", "passive", 5, 1, 1, tmp_path, dynamic=())

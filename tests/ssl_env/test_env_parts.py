"""Scenarios, action decoding, observation layout, rewards and the heuristic decision rule."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics.geometry import Field
from heuristics.world import GameState, WorldState
from ssl_env.actions import (
    INTERCEPTION_COLUMN,
    IntentKind,
    SlotTable,
    carrier_slots,
    decode_action,
    receiver_slots,
    validate_action,
)
from ssl_env.behaviours import direct_shot, heuristic_action
from ssl_env.observations import ObservationLayout, PassFeatures, TeamView, build_observations
from ssl_env.rewards import StepTally, reward_from_tally
from ssl_env.scenarios import (
    SCENARIOS,
    RewardWeights,
    ScenarioConfig,
    make_config,
    sample_start,
)

# ----------------------------------------------------------------------------- scenarios


def test_all_issue_scenarios_exist() -> None:
    expected = {"pass_3v2", "keepaway_3v2", "attack_4v3", "freekick_4v4", "game_6v6", "game_11v11"}
    assert expected <= set(SCENARIOS)
    assert SCENARIOS["pass_3v2"].field == "div_b"
    assert SCENARIOS["attack_4v3"].field == "div_a"
    assert SCENARIOS["game_11v11"].n_blue == 11 and SCENARIOS["game_11v11"].field == "div_a"
    assert SCENARIOS["freekick_4v4"].start == "free_kick"
    assert SCENARIOS["keepaway_3v2"].reward.time_held > 0


def test_scenarios_mapping_is_read_only() -> None:
    with pytest.raises(TypeError):
        SCENARIOS["x"] = SCENARIOS["pass_3v2"]  # type: ignore[index]


def test_unknown_scenario_names_accepted_ones() -> None:
    with pytest.raises(ValueError, match=r"unknown scenario 'nope'.*pass_3v2"):
        make_config("nope")


def test_unknown_override_key_lists_accepted_keys() -> None:
    with pytest.raises(ValueError, match=r"unknown override key\(s\) \['bogus'\].*decision"):
        make_config("pass_3v2", bogus=1)


@pytest.mark.parametrize(
    ("key", "value", "pattern"),
    [
        ("decision", "sometimes", "decision must be one of"),
        ("control_period", 0.123, "multiple of the 1/60 s"),
        ("n_candidates", 0, "n_candidates must be an integer >= 1"),
        ("max_episode_time", -1.0, "max_episode_time must be a positive"),
        ("opponents", (("keeper",), ("ninja",)), "unknown opponent profile"),
        ("reward", {"golas": 1.0}, r"unknown reward component\(s\) \['golas'\]"),
        ("region", (1.0, 0.0, -1.0, 1.0), "min < max"),
        ("pipeline", "fastest", "pipeline must be 'paper', 'release'"),
        ("pipeline", {"selection": {"bogus": 1}}, "bogus"),
        ("dynamic_scoring", "yes", "dynamic_scoring must be True or False"),
    ],
)
def test_bad_override_values(key: str, value: object, pattern: str) -> None:
    with pytest.raises(ValueError, match=pattern):
        make_config("pass_3v2", **{key: value})


def test_pipeline_presets() -> None:
    from heuristics.pipeline import PipelineConfig

    assert make_config("pass_3v2").pipeline_config == PipelineConfig.paper()
    assert make_config("pass_3v2", pipeline="release").pipeline_config == PipelineConfig.release()
    custom = PipelineConfig.release()
    assert make_config("pass_3v2", pipeline=custom).pipeline_config is custom


def test_overrides_apply_and_reward_mapping_merges_with_defaults() -> None:
    cfg = make_config("pass_3v2", decision="fixed", reward={"time_held": 0.5})
    assert cfg.decision == "fixed"
    assert cfg.reward.time_held == 0.5
    assert cfg.reward.goal == RewardWeights().goal
    assert SCENARIOS["pass_3v2"].decision == "event"  # the preset is untouched


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_sampled_starts_are_valid_and_reproducible(name: str) -> None:
    cfg = SCENARIOS[name]
    fld = cfg.field_geometry
    a = sample_start(cfg, np.random.default_rng(7))
    b = sample_start(cfg, np.random.default_rng(7))
    c = sample_start(cfg, np.random.default_rng(8))
    assert np.array_equal(a.blue_pos, b.blue_pos) and np.array_equal(a.yellow_pos, b.yellow_pos)
    assert not np.array_equal(a.blue_pos, c.blue_pos)
    for seed in range(150):
        s = sample_start(cfg, np.random.default_rng(seed))
        robots = np.concatenate([s.blue_pos, s.yellow_pos])
        assert robots.shape == (cfg.n_blue + cfg.n_yellow, 2)
        assert np.all(fld.is_inside(robots)) and fld.is_inside(s.ball_pos[None])[0]
        d = np.linalg.norm(robots[:, None] - robots[None], axis=2) + np.eye(len(robots)) * 9
        assert d.min() > 0.2, f"robots overlap at the start (seed {seed})"
        to_ball = np.linalg.norm(robots - s.ball_pos, axis=1)
        assert np.argmin(to_ball) == s.carrier and to_ball[s.carrier] < 0.15, seed
        assert np.sort(to_ball)[1] > 0.2, f"a second robot touches the ball (seed {seed})"
        for role, pool in zip(s.roles, cfg.opponents, strict=True):
            assert role in pool


# ----------------------------------------------------------------------------- actions


def _scores(inter: list[float]) -> np.ndarray:
    s = np.full((len(inter), 6), 0.5)
    s[:, INTERCEPTION_COLUMN] = inter
    return s


def test_carrier_slots_sorted_by_interception_and_keep_selected() -> None:
    inter = [0.1, 0.9, 0.5, 0.7, 0.3]
    targets = np.arange(10, dtype=float).reshape(5, 2)
    shooter = np.zeros(5, dtype=np.int64)
    table = carrier_slots(_scores(inter), targets, shooter, 0, selected=0, k=3, shoot_valid=True)
    # top-3 by interception are 1, 3, 2; the selected pass 0 replaces the last slot
    assert table.pass_index.tolist() == [1, 3, 0]
    assert np.array_equal(table.target[2], targets[0])
    assert table.mask().tolist() == [1, 1, 1, 1, 1]
    padded = carrier_slots(_scores(inter[:2]), targets[:2], shooter[:2], 0, None, 4, False)
    assert padded.valid.tolist() == [True, True, False, False]
    assert padded.mask().tolist() == [1, 1, 0, 0, 0, 1]


def test_receiver_slots_rank_spots_by_their_best_pass() -> None:
    spots = np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    targets = np.array([[2.0, 0.0], [2.0, 0.001], [3.0, 0.0], [9.0, 9.0]])
    receiver = np.array([1, 1, 1, 2])
    table = receiver_slots(spots, _scores([0.2, 0.6, 0.4, 1.0]), targets, receiver, 1, k=4)
    assert table.target[:3].tolist() == [[2.0, 0.0], [3.0, 0.0], [1.0, 0.0]]
    assert table.pass_index[:3].tolist() == [1, 2, -1]
    assert table.valid.tolist() == [True, True, True, False]
    assert not table.shoot_valid


@pytest.mark.parametrize(
    "bad", [10, -1, 2.0, float("nan"), True, "3", None, np.array([1, 2]), np.float32(1.0)]
)
def test_validate_action_rejects_bad_input(bad: object) -> None:
    with pytest.raises(ValueError, match="blue_0"):
        validate_action(bad, 10, "blue_0")


@pytest.mark.parametrize("good", [0, 9, np.int64(3), np.array(4), np.array([5], dtype=np.int32)])
def test_validate_action_accepts_integers(good: object) -> None:
    assert 0 <= validate_action(good, 10, "blue_0") < 10


def test_masked_actions_decode_to_hold() -> None:
    table = SlotTable.empty(3, is_carrier=True, shoot_valid=False)
    table.valid[0] = True
    table.pass_index[0] = 7
    assert decode_action(0, table).kind is IntentKind.PASS
    assert decode_action(0, table).pass_index == 7
    assert decode_action(1, table).kind is IntentKind.HOLD
    assert decode_action(3, table).kind is IntentKind.HOLD  # shoot unavailable
    assert decode_action(4, table).kind is IntentKind.HOLD


# ----------------------------------------------------------------------------- heuristic


def _world(their: list[list[float]], ball: tuple[float, float] = (2.0, 0.0)) -> WorldState:
    return WorldState(
        field=Field.div_b(),
        ball_pos=np.array(ball),
        ball_vel=np.zeros(2),
        our_pos=np.array([[ball[0] - 0.1, ball[1]]]),
        our_vel=np.zeros((1, 2)),
        their_pos=np.array(their).reshape(-1, 2),
        their_vel=np.zeros((len(their), 2)),
    )


def test_direct_shot_open_goal_scores_high_and_a_wall_scores_zero() -> None:
    open_score, target = direct_shot(_world([]), 0)
    assert open_score > 0.9
    assert abs(target[0] - 4.5) < 1e-9 and abs(target[1]) < 0.05
    wall = [[4.3, y] for y in np.linspace(-0.6, 0.6, 8)]
    blocked, _ = direct_shot(_world(wall), 0)
    assert blocked == 0.0


def test_direct_shot_aims_at_the_free_side() -> None:
    score, target = direct_shot(_world([[4.3, 0.15], [4.3, -0.15]]), 0)
    assert score > 0
    assert abs(target[1]) > 0.25


def test_heuristic_action_shoot_then_selected_then_hold() -> None:
    table = SlotTable.empty(4, is_carrier=True, shoot_valid=True)
    table.valid[:2] = True
    table.pass_index[:2] = [5, 2]
    assert heuristic_action(table, selected=2, shoot_score=0.8, threshold=0.5) == 4
    assert heuristic_action(table, selected=2, shoot_score=0.2, threshold=0.5) == 1
    assert heuristic_action(table, selected=None, shoot_score=0.2, threshold=0.5) == 5
    assert heuristic_action(table, None, 0.2, 0.5, must_play=True) == 0
    other = SlotTable.empty(4)
    other.valid[:1] = True
    other.pass_index[:1] = [2]
    assert heuristic_action(other, selected=2, shoot_score=0.0, threshold=0.5) == 0
    assert heuristic_action(other, selected=3, shoot_score=0.0, threshold=0.5) == 5


# ----------------------------------------------------------------------------- observations


def test_observation_is_clipped_into_its_bounds_and_blocks_tile_the_vector() -> None:
    fld = Field.div_b()
    layout = ObservationLayout(3, 2, 4, fld)
    assert sum(b.width for b in layout.blocks) == layout.size
    assert layout.offsets["slots"].stop == layout.size
    view = TeamView(
        our_pos=np.array([[0.0, 0.0], [4.8, 3.3], [-1.0, 1.0]]),
        our_vel=np.array([[50.0, 0.0], [0.0, 0.0], [1.0, 1.0]]),  # absurd speed gets clipped
        our_orientation=np.array([0.0, 1.0, -2.0]),
        our_has_ball=np.array([True, False, False]),
        their_pos=np.array([[1.0, 1.0], [4.0, 0.0]]),
        their_vel=np.zeros((2, 2)),
        ball_pos=np.array([0.1, 0.0]),
        ball_vel=np.zeros(2),
        ball_z=0.0,
        ball_vel_z=0.0,
        our_keeper=-1,
        their_keeper=1,
        receiver=2,
        game_state=GameState.FREE_KICK_US,
        possession=0,
        time_left=0.5,
        shoot_score=0.3,
        shoot_target_y=0.2,
    )
    inter = [0.2, 0.9]
    slots = [
        carrier_slots(
            _scores(inter), np.array([[1.0, 1.0], [2.0, 0.0]]), np.zeros(2, np.int64), 0, 1, 4, True
        ),
        SlotTable.empty(4),
        SlotTable.empty(4),
    ]
    feats = PassFeatures(
        scores=_scores(inter) * 3,  # above the declared score bound: clipped
        is_chip=np.array([False, True]),
        duration=np.array([1.0, 2.0]),
        kick_speed=np.array([3.0, 4.0]),
        receiving_speed=np.array([1.0, 2.0]),
        target=np.array([[1.0, 1.0], [2.0, 0.0]]),
        receiver=np.array([1, 2]),
        selected=1,
    )
    obs = build_observations(layout, view, slots, feats)
    assert obs.shape == (3, layout.size) and obs.dtype == np.float32
    space = layout.space()
    for row in obs:
        assert space.contains(row)
    slot0 = layout.slot_view(obs[0])
    assert slot0[0, 0] == 1.0 and slot0[0, 14] == 1.0  # pass 1 (interception 0.9) first, selected
    assert slot0[0, 7] == 1.0  # chip
    assert slot0[2:, 0].tolist() == [0.0, 0.0]
    assert obs[1][layout.offsets["self"]][8] == 0.0 and obs[2][layout.offsets["self"]][8] == 1.0
    game = obs[0][layout.offsets["game"]]
    assert game[list(GameState).index(GameState.FREE_KICK_US)] == 1.0


# ----------------------------------------------------------------------------- rewards


def test_reward_is_the_weighted_sum_of_named_components() -> None:
    tally = StepTally(goal=1, pass_completed=2, possession_lost=1, time_held=1.5)
    weights = RewardWeights(goal=10.0, pass_completed=0.5, possession_lost=-2.0, time_held=0.1)
    reward, weighted = reward_from_tally(tally, weights)
    assert set(weighted) == set(RewardWeights.names())
    assert weighted["goal"] == 10.0 and weighted["pass_completed"] == 1.0
    assert reward == pytest.approx(10.0 + 1.0 - 2.0 + 0.15)
    assert reward == pytest.approx(sum(weighted.values()))


def test_reward_weights_reject_non_numbers() -> None:
    with pytest.raises(ValueError, match=r"RewardWeights\.goal"):
        RewardWeights(goal=float("nan"))
    with pytest.raises(ValueError, match="must be a RewardWeights or a mapping"):
        ScenarioConfig(reward=3)  # type: ignore[arg-type]


# ----------------------------------------------------------------------------- fast mirror


def test_fast_world_snapshots_equal_the_simulators() -> None:
    import ssl_env.vision as module
    from ssl_env.physics import Simulation

    sim = Simulation(Field.div_b(), 3, 2)
    sim.reset(
        [0.5, 0.2],
        [[0.0, 0.0], [1.0, 1.0], [-1.0, 2.0]],
        [[2.0, 0.0], [3.0, -1.0]],
        ball_vel=[1.0, 0.5],
        blue_orientation=[0.3, 3.1, -3.1],
    )
    rng = np.random.default_rng(0)
    for _ in range(5):
        sim.step(rng)
    blue = sim.world_state("blue", GameState.FREE_KICK_US, our_keeper=None, their_keeper=0)
    slow = sim.world_state("yellow", GameState.FREE_KICK_THEM, our_keeper=0, their_keeper=None)
    fast_blue = module.blue_world(sim, GameState.FREE_KICK_US, None, 0)
    fast = module.mirrored_world(fast_blue, GameState.FREE_KICK_THEM, None)
    for reference, candidate in ((blue, fast_blue), (slow, fast)):
        for key in WorldState.__dataclass_fields__:
            a, b = getattr(reference, key), getattr(candidate, key)
            if isinstance(a, np.ndarray):
                assert np.array_equal(a, b) and not b.flags.writeable, key
            else:
                assert a == b, key


def _assert_same_world(
    reference: WorldState, candidate: WorldState, skip: tuple[str, ...] = ()
) -> None:
    for key in WorldState.__dataclass_fields__:
        if key in skip:
            continue
        a, b = getattr(reference, key), getattr(candidate, key)
        if isinstance(a, np.ndarray):
            assert np.array_equal(a, b), key
        else:
            assert a == b, key


def test_team_arrays_equal_the_per_team_read_outs() -> None:
    from ssl_env.physics import Simulation

    sim = Simulation(Field.div_b(), 3, 2)
    sim.reset([0.5, 0.2], [[0.0, 0.0], [1.0, 1.0], [-1.0, 2.0]], [[2.0, 0.0], [3.0, -1.0]])
    rng = np.random.default_rng(1)
    for _ in range(4):
        sim.step(rng)
    for team, arrays in zip(("blue", "yellow"), sim.team_arrays(), strict=True):
        expected = (
            sim.robot_pos(team),
            sim.robot_vel(team),
            sim.robot_orientation(team),
            sim.robot_angular_vel(team),
        )
        for got, want in zip(arrays, expected, strict=True):
            assert np.array_equal(got, want) and got.flags.c_contiguous
    assert np.array_equal(
        sim.robot_positions(), np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")])
    )


def test_noisy_blue_world_is_the_simulators_noisy_snapshot_from_the_same_rng() -> None:
    import ssl_env.vision as module
    from ssl_env.physics import PhysicsConfig, Simulation

    cfg = PhysicsConfig(obs_pos_noise=0.05, obs_vel_noise=0.1, obs_orientation_noise=0.02)
    sim = Simulation(Field.div_b(), 3, 2, cfg)
    sim.reset([0.5, 0.2], [[0.0, 0.0], [1.0, 1.0], [-1.0, 2.0]], [[2.0, 0.0], [3.0, -1.0]])
    with pytest.raises(ValueError, match="rng"):
        module.blue_world(sim, GameState.RUNNING, None, 0)
    a = module.blue_world(sim, GameState.RUNNING, None, 0, rng=np.random.default_rng(9))
    b = sim.world_state("blue", our_keeper=None, their_keeper=0, rng=np.random.default_rng(9))
    _assert_same_world(b, a)
    assert not np.array_equal(a.our_pos, sim.robot_pos("blue"))


def test_pipeline_input_is_the_validated_snapshot_with_the_ball_handler() -> None:
    import ssl_env

    env = ssl_env.parallel_env("pass_3v2", decision="fixed")
    _, infos = env.reset(seed=11)
    seen_handler = False
    for _ in range(30):
        _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
        if not env.agents:
            _, infos = env.reset()
            continue
        world = env._decision.world
        reference = env._sim.world_state(
            "blue", env._referee.game_state("blue"), our_keeper=None, their_keeper=0
        )
        # (their_markers: the scenario's opponent_markers flags, set by the env; our_targets:
        # our skill commands, tests/ssl_env/test_own_targets.py)
        _assert_same_world(reference, world, skip=("ball_handler", "their_markers", "our_targets"))
        assert world.their_markers.shape == (env.config.n_yellow,)
        assert world.our_targets is not None and world.our_targets.shape == (env.config.n_blue, 2)
        carrier = env._decision.carrier
        if carrier is not None:
            assert world.ball_handler == carrier
            seen_handler = True
    assert seen_handler


def test_profile_has_every_stage_and_a_selectable_clock() -> None:
    import time

    import ssl_env
    from ssl_env.env import STAGES

    env = ssl_env.parallel_env("pass_3v2", decision="fixed")
    env.clock = time.process_time
    _, infos = env.reset(seed=0)
    env.profile = dict.fromkeys(STAGES, 0.0)
    for _ in range(3):
        _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
    assert {"physics", "opponents", "behaviour", "tracking", "pipeline", "observation"} <= set(
        env.profile
    )
    assert all(env.profile[s] > 0 for s in ("physics", "tracking", "pipeline", "observation"))

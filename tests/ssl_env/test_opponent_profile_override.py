"""``opponent_profile=`` overrides the scenario's opponent role mix (the keeper stays)."""

import pytest

import ssl_env


@pytest.mark.parametrize("profile", ["interceptor", "passive", "marker", "zone"])
def test_every_field_opponent_plays_the_profile(profile: str) -> None:
    cfg = ssl_env.make_config("attack_4v3", opponent_profile=profile)
    assert cfg.opponents[0] == ("keeper",)
    assert all(pool == (profile,) for pool in cfg.opponents[1:])
    keepaway = ssl_env.make_config("keepaway_3v2", opponent_profile=profile)
    assert all(pool == (profile,) for pool in keepaway.opponents)  # no keeper there


def test_env_accepts_the_override_and_runs() -> None:
    env = ssl_env.parallel_env("pass_3v2", opponent_profile="passive", max_episode_time=2.0)
    _, infos = env.reset(seed=3)
    while env.agents:
        _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})


def test_unknown_profile_is_named() -> None:
    with pytest.raises(ValueError, match="opponent_profile must be one of"):
        ssl_env.make_config("pass_3v2", opponent_profile="keeper")
    with pytest.raises(ValueError, match="'nope'"):
        ssl_env.parallel_env("pass_3v2", opponent_profile="nope")

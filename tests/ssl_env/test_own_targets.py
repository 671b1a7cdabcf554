"""The env hands the pipeline our robots' commanded targets (issue 13 §1)."""

from __future__ import annotations

import numpy as np

import ssl_env


def test_pipeline_world_carries_the_skill_commands() -> None:
    env = ssl_env.parallel_env("pass_3v2", max_episode_time=3.0)
    _, infos = env.reset(seed=3)
    for _ in range(3):
        actions = {a: infos[a]["heuristic_action"] for a in env.agents}
        _, _, _, _, infos = env.step(actions)
        if not env.agents:
            break
    core = env.unwrapped if hasattr(env, "unwrapped") else env
    inner = getattr(core, "_env", core)
    ep = inner._episode()
    world = ep.previous.world
    sim, _ = inner._require()
    assert world.our_targets is not None
    assert world.our_targets.shape == (world.n_ours, 2)
    assert np.all(np.isfinite(world.our_targets))
    # the decision's world was built from the commands of the frame it was taken in; the last
    # decision happened at the last step's end, after which nothing was commanded
    commanded = np.array([sim.command("blue", i).target_pos for i in range(world.n_ours)])
    np.testing.assert_array_equal(world.our_targets, commanded)

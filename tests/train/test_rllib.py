"""train.rllib: arguments, checkpoints, the env adapter and the masked module (no Ray cluster).

The runs on a real Ray (training, export round trip, resume, fault tolerance, two nodes) are in
``test_rllib_ray.py`` (slow tier).
"""

from __future__ import annotations

import json
import socket
from pathlib import Path

import numpy as np
import pytest

from train import rllib

needs_ray = pytest.mark.skipif(
    not rllib.ray_available(), reason="ray[rllib] is not installed (pip install -e '.[rllib]')"
)


def _args(out: Path, **kw: object) -> rllib.Args:
    return rllib.Args(out=out, **kw)  # type: ignore[arg-type]


def test_bad_arguments_are_named(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="--scenario 'nope' is unknown"):
        _args(tmp_path, scenario="nope").validate()
    with pytest.raises(ValueError, match="--iterations must be >= 1"):
        _args(tmp_path, iterations=0).validate()
    with pytest.raises(ValueError, match="exceeds the local Ray's 2 CPUs"):
        _args(tmp_path, num_env_runners=3, num_cpus=2).validate()
    with pytest.raises(ValueError, match="--address must be HOST:PORT"):
        _args(tmp_path, address="localhost").validate()
    with pytest.raises(ValueError, match="Ray Client addresses"):
        _args(tmp_path, address="ray://head:10001").validate()
    with pytest.raises(ValueError, match="--object-store-mb must be >= 80"):
        _args(tmp_path, object_store_mb=10).validate()
    with pytest.raises(rllib.RLlibCheckpointError, match="no checkpoint"):
        _args(tmp_path, resume=True).validate()
    _args(tmp_path, address="10.0.0.1:6379", num_env_runners=64).validate()  # checked on join


def _marker(args: rllib.Args, **kw: object) -> dict[str, object]:
    return {
        "format": "ssl-pass-rllib",
        "iteration": 2,
        "agent_steps": 100,
        "args": args.to_json(),
        **kw,
    }


def test_resume_checks_the_checkpoint(tmp_path: Path) -> None:
    out = tmp_path / "run"
    last = out / "checkpoints" / "last"
    last.mkdir(parents=True)
    # A directory without the marker: foreign or half written.
    with pytest.raises(rllib.RLlibCheckpointError, match="not an ssl-pass RLlib checkpoint"):
        _args(out, resume=True).validate()
    (last / rllib.CHECKPOINT_MARKER).write_text("{not json")
    with pytest.raises(rllib.RLlibCheckpointError, match="unreadable"):
        _args(out, resume=True).validate()
    (last / rllib.CHECKPOINT_MARKER).write_text(json.dumps({"format": "something-else"}))
    with pytest.raises(rllib.RLlibCheckpointError, match="is not an 'ssl-pass-rllib'"):
        _args(out, resume=True).validate()
    base = _args(out, iterations=4)
    (last / rllib.CHECKPOINT_MARKER).write_text(json.dumps(_marker(base)))
    with pytest.raises(ValueError, match="already holds a run"):
        base.validate()
    with pytest.raises(rllib.RLlibCheckpointError, match=r"--hidden \[32\] differs"):
        _args(out, iterations=4, resume=True, hidden=(32,)).validate()
    with pytest.raises(rllib.RLlibCheckpointError, match="--scenario 'keepaway_3v2' differs"):
        _args(out, resume=True, scenario="keepaway_3v2").validate()
    # Resources and length may change on resume.
    _args(out, iterations=8, resume=True, num_env_runners=2, num_cpus=2).validate()
    # A lost `last` (kill between the two renames of a swap) falls back to `previous`.
    last.rename(out / "checkpoints" / "previous")
    assert rllib.find_checkpoint(out) == out / "checkpoints" / "previous"


@needs_ray
def test_an_unreachable_address_is_a_named_error(tmp_path: Path) -> None:
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    args = _args(tmp_path, address=f"127.0.0.1:{port}")
    with pytest.raises(rllib.RLlibRunError, match=rf"127.0.0.1:{port}: no Ray cluster reachable"):
        rllib.init_ray(args)
    assert not (tmp_path / "checkpoints").exists()


@needs_ray
def test_env_adapter_spaces_hint_and_episode_end() -> None:
    from agents.learned import heuristic_hint
    from train.rllib_parts import SslPassMultiAgentEnv

    cfg = {"scenario": "pass_3v2", "overrides": {"max_episode_time": 1.0}}
    env = SslPassMultiAgentEnv({**cfg, "heuristic_hint": True})
    plain = SslPassMultiAgentEnv({**cfg, "heuristic_hint": False})
    obs, infos = env.reset(seed=3)
    ref, ref_infos = plain.env.reset(seed=3)
    assert infos == {}
    assert set(obs) == set(env.possible_agents) == set(env.agents)
    n = env.n_actions
    for agent, o in obs.items():
        assert env.observation_spaces[agent].contains(o)
        vec = np.asarray(ref[agent]["observation"], dtype=np.float32)
        np.testing.assert_array_equal(o["observation"][: vec.size], vec)
        np.testing.assert_array_equal(
            o["observation"][vec.size :], heuristic_hint(ref_infos[agent], n)
        )
        np.testing.assert_array_equal(o["action_mask"], ref[agent]["action_mask"])
    steps = 0
    while True:
        obs, rewards, term, trunc, infos = env.step({a: n - 1 for a in obs})  # hold
        steps += 1
        assert set(rewards) <= set(env.possible_agents)
        if term["__all__"] or trunc["__all__"]:
            break
        assert set(obs) == set(env.agents)
    # Holding for the whole 1 s episode is a time-out: a truncation, not an ending.
    assert trunc["__all__"] and not term["__all__"]
    assert all(trunc[a] and not term[a] for a in env.possible_agents)
    assert set(obs) == set(env.possible_agents)  # every agent's final observation


@needs_ray
def test_masked_module_never_picks_a_masked_action_and_exports_as_a_learned_agent() -> None:
    import torch
    from ray.rllib.core.columns import Columns
    from ray.rllib.core.rl_module.rl_module import RLModuleSpec

    from agents import LearnedAgent
    from agents.learned import build_actor
    from train.rllib_parts import MASKED_LOGIT, MaskedMLPModule, SslPassMultiAgentEnv

    env = SslPassMultiAgentEnv({"scenario": "pass_3v2"})
    agent = env.possible_agents[0]
    torch.manual_seed(0)
    module = RLModuleSpec(
        module_class=MaskedMLPModule,
        observation_space=env.observation_spaces[agent],
        action_space=env.action_spaces[agent],
        model_config={"hidden": [16, 8], "activation": "relu"},
    ).build()
    rng = np.random.default_rng(0)
    d, n = env.observation_spaces[agent]["observation"].shape[0], env.n_actions
    x = rng.normal(size=(64, d)).astype(np.float32)
    mask = (rng.random((64, n)) < 0.4).astype(np.float32)
    mask[:, n - 1] = 1.0  # hold is always allowed
    batch = {
        Columns.OBS: {"observation": torch.from_numpy(x), "action_mask": torch.from_numpy(mask)}
    }
    out = module.forward_exploration(batch)[Columns.ACTION_DIST_INPUTS]
    assert out.shape == (64, n)
    assert torch.all(out[torch.from_numpy(mask) < 0.5] == MASKED_LOGIT)
    dist = module.get_exploration_action_dist_cls().from_logits(out)
    draws = torch.stack([dist.sample() for _ in range(50)])
    assert bool(torch.all(torch.from_numpy(mask)[torch.arange(64), draws] > 0.5))
    assert torch.isfinite(dist.entropy()).all()
    values = module.compute_values(batch)
    assert values.shape == (64,)
    # The policy MLP is build_actor's layout: its weights are a policy.pt as they are.
    actor = build_actor(d, n, [16, 8], "relu")
    actor.load_state_dict(module.actor_state_dict(), strict=True)
    learned = LearnedAgent(
        actor,
        {
            "observation_space": {"type": "Box", "shape": [d]},
            "action_space": {"type": "Discrete", "n": n},
            "network": {"hidden": [16, 8], "activation": "relu"},
        },
    )
    for i in range(8):
        a = learned.act({"observation": x[i], "action_mask": mask[i]})
        assert a == int(torch.argmax(out[i]))


def test_train_rllib_imports_ray_lazily() -> None:
    import subprocess
    import sys

    code = "import sys, train.rllib, train.ppo; print('ray' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"  # `python -m train.rllib --help` works without Ray


def test_help_lists_the_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        rllib.main(["--help"])
    assert stop.value.code == 0
    text = capsys.readouterr().out
    for flag in ("--num-env-runners", "--address", "--resume", "--object-store-mb"):
        assert flag in text

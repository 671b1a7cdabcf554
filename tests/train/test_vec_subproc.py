"""Env copies in worker processes (``train.ppo --vec subproc``): same slots bit for bit, errors."""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.train.fake_env import FakeParallelEnv
from train import ppo
from train.vec_env import EnvWorkerError, ParallelVecEnv, SubprocParallelVecEnv


def _fns(n: int, **kw: Any) -> list[Any]:
    return [lambda: FakeParallelEnv(**kw) for _ in range(n)]


def _trace(venv: Any, steps: int, seed: int) -> dict[str, Any]:
    """Obs, rewards, dones, masks, alive and the truncation flags of a seeded rollout."""
    rng = np.random.default_rng(123)
    venv.seed(seed)
    out: dict[str, list[Any]] = {"obs": [venv.reset()], "rew": [], "done": [], "trunc": []}
    out["mask"] = [venv.action_masks()]
    out["alive"] = [venv.alive]
    for _ in range(steps):
        actions = rng.integers(0, 3, size=venv.num_envs)
        obs, rew, done, infos = venv.step(actions)
        out["obs"].append(obs)
        out["rew"].append(rew)
        out["done"].append(done)
        out["trunc"].append([bool(i.get("TimeLimit.truncated", False)) for i in infos])
        out["mask"].append(venv.action_masks())
        out["alive"].append(venv.alive)
    venv.close()
    return {k: np.asarray(v) for k, v in out.items()}


@pytest.mark.parametrize(
    ("n_procs", "kw"),
    [(1, {"max_steps": 3}), (2, {"max_steps": 3}), (3, {"staggered": True, "p_terminate": 0.2})],
)
def test_subproc_gives_the_in_process_rollout_bit_for_bit(n_procs: int, kw: dict[str, Any]) -> None:
    ref = _trace(ParallelVecEnv(_fns(3, **kw)), 25, seed=7)
    got = _trace(SubprocParallelVecEnv(_fns(3, **kw), n_procs=n_procs), 25, seed=7)
    for key in ref:
        np.testing.assert_array_equal(got[key], ref[key], err_msg=key)
    # Time-outs are kept as truncations (the value is bootstrapped there), not as endings.
    if "max_steps" in kw:
        assert ref["trunc"].any()


def test_subproc_seeds_copies_like_the_in_process_env_and_serves_attributes() -> None:
    venv = SubprocParallelVecEnv(_fns(3), n_procs=2)
    try:
        assert venv.num_envs == 6 and venv.n_procs == 2
        venv.seed(10)
        venv.reset()
        # Slot j is agent j % 2 of copy j // 2; copy i was reset with seed 10 + i.
        assert venv.get_attr("resets") == [[10], [10], [11], [11], [12], [12]]
        venv.reset()
        assert venv.get_attr("resets", indices=[4]) == [[12, None]]
        assert venv.has_attr("action_masks")
        assert venv.env_method("action_masks", indices=[0])[0].dtype == bool
        assert isinstance(venv.template_env, FakeParallelEnv)
        assert all(i["heuristic_action"] in (0, 1, 2) for i in venv.last_infos)
    finally:
        venv.close()


def test_a_dead_worker_is_a_named_error() -> None:
    venv = SubprocParallelVecEnv(_fns(2), n_procs=2)
    venv.seed(0)
    venv.reset()
    pid = venv.worker_pids[1]
    os.kill(pid, signal.SIGKILL)
    with pytest.raises(EnvWorkerError, match=rf"env worker 1 \(pid {pid}, env copies \[1\]\) died"):
        for _ in range(3):  # the send may still succeed once; the receive cannot
            venv.step(np.zeros(venv.num_envs, dtype=np.int64))
    venv.close()


class _Exploding(FakeParallelEnv):
    def step(self, actions: dict[str, int]) -> tuple[Any, Any, Any, Any, Any]:
        raise RuntimeError("boom in the simulator")


def test_an_env_error_in_a_worker_is_reraised_with_its_traceback() -> None:
    venv = SubprocParallelVecEnv([_Exploding, FakeParallelEnv], n_procs=2)
    venv.reset()
    with pytest.raises(EnvWorkerError, match=r"(?s)env worker 0 .*boom in the simulator"):
        venv.step(np.zeros(venv.num_envs, dtype=np.int64))
    venv.close()


def test_bad_arguments_are_named() -> None:
    with pytest.raises(ValueError, match="n_procs must be in"):
        SubprocParallelVecEnv(_fns(2), n_procs=3)
    with pytest.raises(ValueError, match="start_method"):
        SubprocParallelVecEnv(_fns(1), start_method="teleport")
    with pytest.raises(ValueError, match="env_fns"):
        SubprocParallelVecEnv([])


def test_train_ppo_subproc_trains_exactly_like_in_process(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import torch

    monkeypatch.setattr(
        ppo, "env_factory", lambda args, evaluation=False: lambda: FakeParallelEnv(max_steps=5)
    )
    weights = {}
    for vec in ("dummy", "subproc"):
        args = ppo.Args(
            scenario="pass_3v2",
            timesteps=128,
            out=tmp_path / vec,
            n_envs=2,
            n_steps=16,
            batch_size=32,
            eval_every=0,
            checkpoint_every=0,
            eval_episodes=2,
            progress=False,
            vec=vec,  # type: ignore[arg-type]
        )
        ppo.train(args)
        weights[vec] = torch.load(tmp_path / vec / "policy.pt", weights_only=True)["state_dict"]
        config = json.loads((tmp_path / vec / "config.json").read_text())
        assert config["args"]["vec"] == vec
    for key, value in weights["dummy"].items():
        torch.testing.assert_close(weights["subproc"][key], value, rtol=0, atol=0)

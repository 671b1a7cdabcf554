"""PPO on Ray RLlib (new API stack) for ssl-pass: the distributed engine.

Usage::

    python -m train.rllib --scenario pass_3v2 --iterations 20 --out runs/rllib --num-env-runners 2
    python -m train.rllib --scenario pass_3v2 --iterations 40 --out runs/rllib --resume
    ray start --head --port 6379 --num-cpus 8                   # on the head node
    ray start --address HEAD_IP:6379 --num-cpus 8               # on every other node
    python -m train.rllib ... --address HEAD_IP:6379 --num-env-runners 15

One RLlib module (``"shared"``) acts for every robot of our team: the policy mapping sends all
agents to it, so the batch of an iteration holds every robot's decisions (parameter sharing, as in
:mod:`train.ppo`). The module (:class:`train.rllib_parts.MaskedMLPModule`) reads the Dict
observation itself (``observation`` into the MLPs, ``action_mask`` onto the logits), so no
flattening connector is needed and a masked action is never sampled. ``--init-from heuristic``
clones the heuristic first (data from :func:`train.bc.collect_heuristic`, the same masked
cross-entropy + value warm-up as :mod:`train.bc`) and loads the result into the learner before
the first iteration.

Ray: without ``--address`` a local Ray is started with ``--num-cpus`` CPUs (default: all),
no dashboard, warnings only and an object store capped at ``--object-store-mb`` (default 256 MiB;
RLlib moves only weights and sample batches of a few MB). Each env runner is an actor holding one
CPU, the learner runs in this process. ``--address HOST:PORT`` (or ``auto``) joins an existing
cluster instead; the checkout must be importable at the same path on every node (Ray workers get
it on ``PYTHONPATH``).

Outputs in ``--out``:

=================================  ==============================================================
``config.json``                    the arguments and versions
``policy.pt``                      the latest policy for :meth:`agents.LearnedAgent.load`
``checkpoints/last/``              RLlib algorithm checkpoint + ``ssl_pass.json`` (progress,
                                   arguments, versions) for ``--resume``
``checkpoints/previous/``          the checkpoint before it (kept if ``last`` is lost)
``progress.jsonl``                 one line per iteration: robot decisions, return, losses, time
=================================  ==============================================================

Checkpoints are written every ``--checkpoint-every`` iterations and at the end, to a temp
directory first and then renamed, so a kill or an error leaves the last good one. Errors are
named (:class:`RLlibRunError`, :class:`RLlibCheckpointError`, both ``RuntimeError``/
``ValueError`` subclasses): unreachable ``--address``, ``--resume`` with arguments that differ
from the checkpoint's, a corrupt or foreign checkpoint, an env runner that dies when restarts
are off or used up. A dead env runner is restarted by RLlib (``--restart-env-runners``, default
on) and the run goes on.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from train.args import parse_args
from train.common import TrainArgs

__all__ = [
    "CHECKPOINT_MARKER",
    "MODULE_ID",
    "Args",
    "RLlibCheckpointError",
    "RLlibRunError",
    "main",
    "ray_available",
    "train",
]

MODULE_ID = "shared"
"""The one RLModule every robot of our team maps to."""
CHECKPOINT_MARKER = "ssl_pass.json"
"""File in a checkpoint directory that says it is an ssl-pass RLlib run (and which)."""
_MARKER_FORMAT = "ssl-pass-rllib"
_ENV_NAME = "ssl_pass_multi_agent"
# Arguments that define the learning problem: --resume must not change them.
_RESUME_KEYS = (
    "scenario",
    "env_override",
    "heuristic_hint",
    "hidden",
    "activation",
    "init_from",
    "seed",
    "opponents",
)
_REPO = Path(__file__).resolve().parent.parent


class RLlibRunError(RuntimeError):
    """Ray or an env runner failed; the last good checkpoint is kept."""


class RLlibCheckpointError(ValueError):
    """A checkpoint directory is missing, corrupt, foreign or from a run with other arguments."""


def ray_available() -> bool:
    """Whether ``ray[rllib]`` is importable (the ``rllib`` extra)."""
    try:
        import ray.rllib  # noqa: F401
    except ImportError:
        return False
    return True


# ============================================================================================
# Arguments
# ============================================================================================


@dataclass(frozen=True)
class Args(TrainArgs):
    """Train a pass-selection policy with RLlib PPO (one policy shared by our robots)."""

    iterations: int = 10
    """total training iterations (each samples --train-batch robot decisions, then updates)"""
    out: Path = Path("runs/rllib")
    """output directory (policy.pt, checkpoints, progress.jsonl)"""
    seed: int = 0
    """seed of the module initialisation and of the env runners' envs"""
    num_env_runners: int = 1
    """env-runner actors sampling in parallel (0: sample in this process)"""
    envs_per_env_runner: int = 1
    """env copies stepped in turn inside each env runner"""
    address: str | None = None
    """join an existing Ray cluster at HOST:PORT (or 'auto'); default: start a local Ray"""
    num_cpus: int = 0
    """CPUs of the local Ray (0: os.cpu_count()); ignored with --address"""
    object_store_mb: int = 256
    """object-store cap of the local Ray in MiB (Ray's default takes 30 per cent of the RAM)"""
    worker_niceness: int = 0
    """nice value of the local Ray's worker processes (Ray's default, 15, makes the env runners
    yield to every other process: slow on a shared machine; 15 is the polite choice there)"""
    resume: bool = False
    """continue from OUT/checkpoints/last (the problem-defining arguments must match; only
    --iterations, --num-env-runners, --envs-per-env-runner, --address, --num-cpus, Ray
    limits and --checkpoint-every may change)"""
    heuristic_hint: bool = False
    """append the one-hot of the heuristic's action to the observation (as train.ppo)"""
    learning_rate: float = 3e-4
    """PPO learning rate"""
    train_batch: int = 1024
    """env steps sampled per iteration (x robots = robot decisions)"""
    minibatch_size: int = 128
    """PPO minibatch size in robot decisions"""
    num_epochs: int = 4
    """PPO epochs per iteration"""
    checkpoint_every: int = 2
    """write a checkpoint every this many iterations (and always at the end)"""
    restart_env_runners: bool = True
    """let RLlib restart an env runner that died (fault tolerance); off: a death ends the run"""
    max_env_runner_restarts: int = 10
    """restarts allowed over the run before a death ends it"""
    sample_timeout_s: float = 300.0
    """seconds an iteration may wait for samples before RLlib gives up"""

    def validate(self) -> None:
        self.validate_shared("parallel", self.resume)
        for name in (
            "iterations",
            "envs_per_env_runner",
            "object_store_mb",
            "train_batch",
            "minibatch_size",
            "num_epochs",
            "checkpoint_every",
        ):
            if getattr(self, name) < 1:
                raise ValueError(
                    f"--{name.replace('_', '-')} must be >= 1, got {getattr(self, name)}"
                )
        for name in ("num_env_runners", "num_cpus"):
            if getattr(self, name) < 0:
                raise ValueError(
                    f"--{name.replace('_', '-')} must be >= 0, got {getattr(self, name)}"
                )
        if not 0 <= self.worker_niceness <= 19:
            raise ValueError(f"--worker-niceness must be in [0, 19], got {self.worker_niceness}")
        if self.object_store_mb < 80:
            raise ValueError(
                f"--object-store-mb must be >= 80 (Ray's minimum), got {self.object_store_mb}"
            )
        if not self.sample_timeout_s > 0:
            raise ValueError(f"--sample-timeout-s must be > 0, got {self.sample_timeout_s}")
        if self.address is not None:
            parse_address(self.address)
        elif self.num_env_runners > self.local_cpus():
            raise ValueError(
                f"--num-env-runners {self.num_env_runners} exceeds the local Ray's "
                f"{self.local_cpus()} CPUs (--num-cpus): each env runner holds one CPU, "
                f"RLlib would wait for resources forever"
            )
        last = self.out / "checkpoints" / "last"
        if self.resume:
            marker = read_marker(find_checkpoint(self.out))
            saved = marker["args"]
            for key in _RESUME_KEYS:
                have = _jsonable(getattr(self, key))
                want = saved.get(key, "scripted" if key == "opponents" else None)
                if have != want:
                    raise RLlibCheckpointError(
                        f"--resume: --{key.replace('_', '-')} {have!r} differs from the "
                        f"checkpoint's {want!r} (the problem-defining arguments must match)"
                    )
        elif last.exists() or (self.out / "checkpoints" / "previous").exists():
            raise ValueError(
                f"{self.out} already holds a run (checkpoints/); pass --resume to continue it "
                f"or choose another --out"
            )

    def local_cpus(self) -> int:
        return self.num_cpus if self.num_cpus > 0 else int(os.cpu_count() or 1)

    def to_json(self) -> dict[str, Any]:
        return {k: _jsonable(v) for k, v in asdict(self).items()}


def _jsonable(value: Any) -> Any:
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, tuple):
        return list(value)
    return value


def parse_address(address: str) -> tuple[str, int] | None:
    """``(host, port)`` of ``HOST:PORT`` (``None`` for ``auto``); ``ValueError`` otherwise."""
    if address == "auto":
        return None
    host, sep, port = address.rpartition(":")
    if address.startswith("ray://"):
        raise ValueError(
            "--address: Ray Client addresses (ray://) are not supported; run this script on a "
            "cluster node and pass the GCS address HOST:PORT (default port 6379)"
        )
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"--address must be HOST:PORT or 'auto', got {address!r}")
    return host, int(port)


# ============================================================================================
# Checkpoints
# ============================================================================================


def find_checkpoint(out: Path) -> Path:
    """``OUT/checkpoints/last``, or ``previous`` if a kill during a swap lost ``last``."""
    for name in ("last", "previous"):
        path = out / "checkpoints" / name
        if (path / CHECKPOINT_MARKER).is_file():
            return path
        if path.exists():
            raise RLlibCheckpointError(
                f"{path} is not an ssl-pass RLlib checkpoint (no {CHECKPOINT_MARKER}): a "
                f"foreign or half-written directory; nothing was changed"
            )
    raise RLlibCheckpointError(f"--resume: no checkpoint in {out / 'checkpoints'}")


def read_marker(path: Path) -> dict[str, Any]:
    """The progress/arguments record of a checkpoint directory, checked for format."""
    marker = path / CHECKPOINT_MARKER
    try:
        data = json.loads(marker.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise RLlibCheckpointError(
            f"checkpoint {path}: {CHECKPOINT_MARKER} is unreadable ({exc})"
        ) from exc
    if not isinstance(data, dict) or data.get("format") != _MARKER_FORMAT:
        raise RLlibCheckpointError(
            f"checkpoint {path} is not an {_MARKER_FORMAT!r} checkpoint "
            f"(format={data.get('format') if isinstance(data, dict) else None!r})"
        )
    for key in ("args", "iteration", "agent_steps"):
        if key not in data:
            raise RLlibCheckpointError(f"checkpoint {path}: {CHECKPOINT_MARKER} lacks {key!r}")
    return data


def save_checkpoint_dir(algo: Any, out: Path, marker: dict[str, Any]) -> Path:
    """Save to ``checkpoints/last`` via a temp dir; the old ``last`` becomes ``previous``."""
    ckpts = out / "checkpoints"
    ckpts.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=ckpts))
    try:
        algo.save_to_path(str(tmp))
        (tmp / CHECKPOINT_MARKER).write_text(json.dumps(marker, indent=2, default=str))
        last, previous = ckpts / "last", ckpts / "previous"
        if last.exists():
            if previous.exists():
                shutil.rmtree(previous)
            os.replace(last, previous)
        os.replace(tmp, last)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return ckpts / "last"


# ============================================================================================
# Ray and the algorithm
# ============================================================================================


def init_ray(args: Args) -> None:
    """Start a quiet local Ray, or connect to ``--address`` (named error if unreachable)."""
    import logging

    import ray

    if ray.is_initialized():
        return
    runtime_env = {
        "env_vars": {
            "PYTHONPATH": os.pathsep.join([str(_REPO), os.environ.get("PYTHONPATH", "")]).rstrip(
                os.pathsep
            )
        }
    }
    common: dict[str, Any] = {
        "logging_level": logging.WARNING,
        "log_to_driver": True,
        "runtime_env": runtime_env,
        "configure_logging": True,
    }
    if args.address is not None:
        hostport = parse_address(args.address)
        if hostport is not None:
            try:
                with socket.create_connection(hostport, timeout=5.0):
                    pass
            except OSError as exc:
                raise RLlibRunError(
                    f"--address {args.address}: no Ray cluster reachable there ({exc}); start one "
                    f"with `ray start --head --port {hostport[1]}` (and `ray start --address "
                    f"{args.address}` on the other nodes), or leave --address out for a local Ray"
                ) from exc
        try:
            ray.init(address=args.address, **common)
        except ConnectionError as exc:
            raise RLlibRunError(
                f"--address {args.address}: cannot join the Ray cluster: {exc}"
            ) from exc
        cpus = float(ray.cluster_resources().get("CPU", 0))
        if args.num_env_runners > cpus:
            ray.shutdown()
            raise RLlibRunError(
                f"--num-env-runners {args.num_env_runners} exceeds the cluster's {cpus:g} CPUs"
            )
        return
    # The raylet reads RAY_<setting> from its environment; it inherits this process's.
    os.environ["RAY_worker_niceness"] = str(args.worker_niceness)  # noqa: SIM112 (Ray's name)
    ray.init(
        num_cpus=args.local_cpus(),
        include_dashboard=False,
        object_store_memory=args.object_store_mb * 1024 * 1024,
        **common,
    )


def env_config(args: Args) -> dict[str, Any]:
    return {
        "scenario": args.scenario,
        "overrides": args.overrides(),
        "heuristic_hint": bool(args.heuristic_hint),
    }


def build_config(args: Args) -> Any:
    """The ``PPOConfig`` of a run (new API stack, one shared module, fault tolerance)."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
    from ray.rllib.core.rl_module.rl_module import RLModuleSpec
    from ray.tune.registry import register_env

    from train.rllib_parts import MaskedMLPModule, make_env

    register_env(_ENV_NAME, make_env)
    model_config = {"hidden": list(args.hidden), "activation": args.activation}
    config = (
        PPOConfig()
        .api_stack(enable_rl_module_and_learner=True, enable_env_runner_and_connector_v2=True)
        .environment(_ENV_NAME, env_config=env_config(args))
        .framework("torch")
        .env_runners(
            num_env_runners=args.num_env_runners,
            num_envs_per_env_runner=args.envs_per_env_runner,
            num_cpus_per_env_runner=1,
            rollout_fragment_length="auto",
            sample_timeout_s=args.sample_timeout_s,
        )
        .learners(num_learners=0, num_gpus_per_learner=0)
        .multi_agent(
            policies={MODULE_ID},
            policy_mapping_fn=_map_to_shared,
            policies_to_train=[MODULE_ID],
        )
        .rl_module(
            rl_module_spec=MultiRLModuleSpec(
                rl_module_specs={
                    MODULE_ID: RLModuleSpec(module_class=MaskedMLPModule, model_config=model_config)
                }
            )
        )
        .training(
            lr=args.learning_rate,
            train_batch_size_per_learner=args.train_batch,
            minibatch_size=args.minibatch_size,
            num_epochs=args.num_epochs,
            gamma=args.gamma,
            lambda_=args.gae_lambda,
            clip_param=args.clip_range,
            entropy_coeff=args.ent_coef,
            vf_loss_coeff=args.vf_coef,
        )
        .fault_tolerance(
            restart_failed_env_runners=args.restart_env_runners,
            max_num_env_runner_restarts=args.max_env_runner_restarts,
            delay_between_env_runner_restarts_s=1.0,
        )
        .debugging(seed=args.seed, log_level="WARN")
        .reporting(metrics_num_episodes_for_smoothing=20)
    )
    return config


def _map_to_shared(agent_id: Any, episode: Any = None, **kwargs: Any) -> str:
    """Policy mapping: every robot acts with the one shared module: our team's, and with
    ``--opponents agents`` (self-play) yellow's ``yellow_*`` agents too, whose observations are
    in their own attacking frame and whose rewards are ``yellow_reward_scale`` x ours."""
    return MODULE_ID


# ============================================================================================
# Behaviour cloning warm start and policy export
# ============================================================================================


def behaviour_clone_weights(args: Args) -> tuple[dict[str, Any], dict[str, float]]:
    """Fit ``pi``/``vf`` MLPs to heuristic play; returns the module state and a report.

    The data is :func:`train.bc.collect_heuristic` on a :class:`train.vec_env.ParallelVecEnv`
    of the scenario (seed ``--seed``), so the inputs are what the env runners observe (with the
    hint if ``--heuristic-hint``). Loss: cross-entropy of the *masked* policy + 0.5 · MSE of the
    value to the discounted Monte-Carlo return, as in :func:`train.bc.behaviour_clone`.
    """
    import torch

    from agents.learned import build_actor
    from train.bc import collect_heuristic
    from train.evaluate import make_env
    from train.rllib_parts import MASKED_LOGIT
    from train.vec_env import ParallelVecEnv

    overrides = args.overrides()
    venv = ParallelVecEnv(
        [lambda: make_env(args.scenario, "parallel", **overrides)],
        heuristic_hint=args.heuristic_hint,
    )
    data = collect_heuristic(venv, args.bc_steps, seed=args.seed)
    venv.close()
    torch.manual_seed(args.seed)
    n = int(venv.action_space.n)
    d = int(venv.observation_space.shape[0])
    pi = build_actor(d, n, list(args.hidden), args.activation)
    vf = build_actor(d, 1, list(args.hidden), args.activation)
    obs = torch.as_tensor(data["obs"], dtype=torch.float32)
    actions = torch.as_tensor(data["actions"], dtype=torch.int64)
    masks = torch.as_tensor(data["masks"], dtype=torch.bool)
    returns = torch.as_tensor(data["returns"], dtype=torch.float32)
    params = [*pi.parameters(), *vf.parameters()]
    optimiser = torch.optim.Adam(params, lr=args.bc_lr)
    gen = np.random.default_rng(args.seed)
    m = obs.shape[0]
    ce_value = vf_value = 0.0

    def masked_logits(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        logits = pi(x)
        return torch.where(mask, logits, torch.full_like(logits, MASKED_LOGIT))

    for _ in range(args.bc_epochs):
        order = gen.permutation(m)
        for start in range(0, m, 256):
            idx = torch.as_tensor(order[start : start + 256])
            ce = torch.nn.functional.cross_entropy(
                masked_logits(obs[idx], masks[idx]), actions[idx]
            )
            value = torch.nn.functional.mse_loss(vf(obs[idx]).squeeze(-1), returns[idx])
            loss = ce + 0.5 * value
            optimiser.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(params, 0.5)
            optimiser.step()
            ce_value, vf_value = float(ce.detach()), float(value.detach())
    with torch.no_grad():
        accuracy = float((masked_logits(obs, masks).argmax(1) == actions).float().mean())
    state = {f"pi.{k}": v.detach().clone() for k, v in pi.state_dict().items()}
    state.update({f"vf.{k}": v.detach().clone() for k, v in vf.state_dict().items()})
    report = {
        "samples": float(m),
        "accuracy": accuracy,
        "cross_entropy_loss": ce_value,
        "value_loss": vf_value,
    }
    return state, report


def module_state(algo: Any) -> dict[str, Any]:
    """The learner's state dict of the shared module (tensors or numpy arrays)."""
    weights = algo.learner_group.get_weights(module_ids=[MODULE_ID])
    return dict(weights[MODULE_ID])


def export_policy(algo: Any, args: Args, progress: dict[str, Any]) -> Path:
    """Write ``OUT/policy.pt`` (format of :mod:`agents.learned`) from the learner's module."""
    import torch
    from gymnasium import spaces

    from agents.learned import describe_space, save_checkpoint
    from train.evaluate import make_env, versions

    state = module_state(algo)
    actor = {
        k[len("pi.") :]: torch.as_tensor(np.asarray(v)).clone()
        for k, v in state.items()
        if k.startswith("pi.")
    }
    env = make_env(args.scenario, "parallel", **args.overrides())
    agent = env.possible_agents[0]
    obs_space = env.observation_space(agent)
    act_space = env.action_space(agent)
    agents = list(env.possible_agents)
    env.close()
    assert isinstance(act_space, spaces.Discrete)
    meta = {
        "observation_space": describe_space(obs_space),
        "heuristic_hint": bool(args.heuristic_hint),
        "action_space": describe_space(act_space),
        "network": {"hidden": list(args.hidden), "activation": args.activation},
        "scenario": args.scenario,
        "env": "parallel",
        "env_overrides": args.overrides(),
        "agents": agents,
        "config": args.to_json(),
        "versions": {**versions(), "ray": _ray_version()},
        "timesteps": int(progress["agent_steps"]),
        "iterations": int(progress["iteration"]),
        "algorithm": "RLlib PPO",
    }
    return save_checkpoint(args.out / "policy.pt", actor, meta)


def _ray_version() -> str:
    import ray

    return str(ray.__version__)


# ============================================================================================
# Main
# ============================================================================================


def _get(result: dict[str, Any], *path: str) -> Any:
    node: Any = result
    for key in path:
        if not isinstance(node, dict) or key not in node:
            return None
        node = node[key]
    return node


def _count(value: Any) -> int:
    """A step counter of the result dict (an int, or a per-agent/module dict to be summed)."""
    if value is None:
        return 0
    if isinstance(value, dict):
        return int(sum(_count(v) for v in value.values()))
    return int(value)


def summarise(result: dict[str, Any], t0: float) -> dict[str, Any]:
    """The figures of one iteration that progress.jsonl records."""
    runners = result.get("env_runners", {})
    learner = _get(result, "learners", MODULE_ID) or {}
    return {
        "iteration": int(result.get("training_iteration", 0)),
        "agent_steps": _count(runners.get("num_agent_steps_sampled_lifetime")),
        "env_steps": _count(runners.get("num_env_steps_sampled_lifetime")),
        "episode_return_mean": runners.get("episode_return_mean"),
        "episode_len_mean": runners.get("episode_len_mean"),
        "policy_loss": learner.get("policy_loss"),
        "vf_loss": learner.get("vf_loss"),
        "entropy": learner.get("entropy"),
        "time_s": time.time() - t0,
    }


def train(
    args: Args, on_iteration: Callable[[Any, dict[str, Any]], None] | None = None
) -> dict[str, Any]:
    """Run training as ``args`` says; returns the final progress record.

    ``on_iteration(algo, record)`` is called after every iteration (tests use it to kill an env
    runner mid-run). Ray is shut down at the end if this call started it.
    """
    if not ray_available():
        raise RLlibRunError(
            'train.rllib needs Ray RLlib: pip install -e ".[rllib]" (see the README)'
        )
    import ray
    import torch

    from train.evaluate import versions

    torch.set_num_threads(1)
    started = not ray.is_initialized()
    args.out.mkdir(parents=True, exist_ok=True)
    restore_from: Path | None = None
    done_iterations = 0
    history: list[dict[str, Any]] = []
    if args.resume:
        restore_from = find_checkpoint(args.out)
        marker = read_marker(restore_from)
        done_iterations = int(marker["iteration"])
        history = list(marker.get("history", []))
    bc_state: dict[str, Any] | None = None
    bc_report: dict[str, float] | None = None
    if args.init_from == "heuristic" and not args.resume:
        bc_state, bc_report = behaviour_clone_weights(args)
        print(
            f"behaviour cloning: {bc_report['samples']:.0f} samples, accuracy "
            f"{bc_report['accuracy']:.3f}, cross-entropy {bc_report['cross_entropy_loss']:.3f}",
            file=sys.stderr,
        )
    init_ray(args)
    algo: Any = None
    record: dict[str, Any] = {"iteration": done_iterations, "agent_steps": 0}
    if history:
        record = history[-1]
    try:
        try:
            algo = build_config(args).build_algo()
        except Exception as exc:
            raise RLlibRunError(
                f"building the RLlib algorithm failed: {type(exc).__name__}: {exc}"
            ) from exc
        if restore_from is not None:
            try:
                algo.restore_from_path(str(restore_from))
            except Exception as exc:
                raise RLlibCheckpointError(
                    f"checkpoint {restore_from} is corrupt or does not fit this run "
                    f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}); "
                    f"it was left as it is"
                ) from exc
        if bc_state is not None:
            algo.learner_group.set_weights({MODULE_ID: bc_state})
            algo.env_runner_group.sync_weights(
                from_worker_or_learner_group=algo.learner_group, inference_only=True
            )
        if not args.resume:
            config = {"args": args.to_json(), "versions": {**versions(), "ray": _ray_version()}}
            if bc_report is not None:
                config["behaviour_cloning"] = bc_report
            (args.out / "config.json").write_text(json.dumps(config, indent=2, default=str))
        t0 = time.time()
        progress_file = args.out / "progress.jsonl"
        for it in range(done_iterations, args.iterations):
            try:
                result = algo.train()
            except Exception as exc:
                raise RLlibRunError(
                    f"iteration {it + 1} failed ({type(exc).__name__}: "
                    f"{str(exc).splitlines()[0] if str(exc) else ''}); an env runner died with "
                    f"restarts off or used up, or Ray lost a node. The last good checkpoint "
                    f"is kept in {args.out / 'checkpoints'} (--resume continues from it)"
                ) from exc
            record = summarise(result, t0)
            record["iteration"] = it + 1
            group = algo.env_runner_group
            record["healthy_env_runners"] = int(group.num_healthy_remote_env_runners())
            record["env_runner_restarts"] = int(group.num_remote_worker_restarts())
            history.append(record)
            with progress_file.open("a") as fh:
                fh.write(json.dumps(record, default=str) + "\n")
            print(
                f"iteration {it + 1}/{args.iterations}: {record['agent_steps']} robot decisions, "
                f"return {record['episode_return_mean']}, restarts {record['env_runner_restarts']}",
                file=sys.stderr,
            )
            if on_iteration is not None:
                on_iteration(algo, record)
            if (it + 1) % args.checkpoint_every == 0 or it + 1 == args.iterations:
                _save(algo, args, record, history)
        if done_iterations >= args.iterations and algo is not None:
            export_policy(algo, args, record)
    finally:
        if algo is not None:
            try:
                algo.stop()
            except Exception as exc:  # a dead actor can fail the stop; the run's outcome stands
                print(f"note: stopping the algorithm: {type(exc).__name__}: {exc}", file=sys.stderr)
        if started:
            ray.shutdown()
    return {**record, "out": str(args.out)}


def _save(algo: Any, args: Args, record: dict[str, Any], history: list[dict[str, Any]]) -> None:
    from train.evaluate import versions

    marker = {
        "format": _MARKER_FORMAT,
        "iteration": int(record["iteration"]),
        "agent_steps": int(record["agent_steps"]),
        "args": args.to_json(),
        "versions": {**versions(), "ray": _ray_version()},
        "history": history,
        "time": time.time(),
    }
    save_checkpoint_dir(algo, args.out, marker)
    export_policy(algo, args, record)


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(Args, argv, prog="python -m train.rllib")
    try:
        result = train(args)
    except (RLlibRunError, RLlibCheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(
        f"trained {result['iteration']} iterations, {result['agent_steps']} robot decisions; "
        f"policy: {args.out / 'policy.pt'}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

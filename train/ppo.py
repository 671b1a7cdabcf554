"""PPO with parameter sharing for ssl-pass, on CPU (stable-baselines3 + sb3-contrib).

Usage::

    python -m train.ppo --scenario pass_3v2 --timesteps 20000 --out runs/pass_3v2 --seed 0 \
        --n-envs 2 --init-from heuristic
    python -m train.ppo --scenario pass_3v2 --timesteps 40000 --out runs/pass_3v2 --resume
    python -m train.ppo --scenario pass_3v2 --n-envs 2 --vec subproc ...  # a process per copy

One policy acts for every robot of our team: :class:`train.vec_env.ParallelVecEnv` turns ``E``
env copies with ``n`` robots into ``E · n`` SB3 slots, so ``--timesteps`` counts *robot
decisions* (slot steps), not env steps. Actions are masked with ``sb3_contrib.MaskablePPO``
(``--masking none`` trains plain PPO; the env then executes a masked action as *hold*).

``--init-from heuristic`` first clones :class:`agents.HeuristicAgent` (behaviour cloning,
:mod:`train.bc`) so PPO starts where the heuristic is; the first evaluation (step 0) shows it.
The methods of :mod:`train.guided` keep it there: a decaying cross-entropy guide towards the
heuristic's action (``--guide-coef``, ``--guide-decay``), a lower learning rate and entropy after
the warm start (``--lr-after-bc``, ``--ent-after-bc``), value pre-training on heuristic play
(``--vf-pretrain-steps``) and the choice of the final policy on validation seeds
(``--val-seeds``, ``--val-every``, ``--val-seed``: ``best.pt``).

Outputs in ``--out``:

=============================  ==================================================================
``config.json``                the arguments, env spaces and versions
``policy.pt``                  the latest policy for :meth:`agents.LearnedAgent.load`
``checkpoints/last.zip``       SB3 model + optimiser state for ``--resume``
``checkpoints/last.json``      progress (timesteps, evaluation history), config, versions and the
                               SHA-256 of ``last.zip``
``checkpoints/previous.*``     the checkpoint before (``--resume`` falls back to it, with a
                               warning, if ``last`` is missing, corrupt or has non-finite weights)
``best.pt``                    with ``--val-seeds``: the policy with the best validation return
                               (:mod:`train.guided`; its step and return in the metadata)
``tb/``                        TensorBoard: ``charts/`` (returns, lengths, speed), ``losses/``
                               (PPO and BC losses), ``eval/`` (learned vs heuristic on fixed seeds)
=============================  ==================================================================

Every file is written atomically (temp file + rename, :func:`agents.learned.atomic_write`), and
``last`` is copied to ``previous`` before it is overwritten: a kill at any moment leaves at least
one consistent checkpoint, and ``--resume`` continues from it (TensorBoard events after it are
purged). If neither verifies, ``--resume`` fails naming both files and what to do.
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from agents.learned import CheckpointError, check_finite_weights
from train.args import parse_args
from train.common import TrainArgs

# ============================================================================================
# Arguments
# ============================================================================================


@dataclass(frozen=True)
class Args(TrainArgs):
    """Train a pass-selection policy with PPO (parameter sharing across our robots)."""

    timesteps: int = 20_000
    """total training steps, counted in robot decisions (env steps x controlled robots)"""
    out: Path = Path("runs/ppo")
    """output directory (policy, checkpoints, TensorBoard logs)"""
    seed: int = 0
    """seed of the policy initialisation, the env copies (copy i gets seed+i) and the BC data"""
    n_envs: int = 2
    """number of env copies"""
    vec: Literal["dummy", "subproc"] = "dummy"
    """'dummy': the env copies are stepped in turn in this process; 'subproc': one worker
    process per copy, stepped in parallel (same seeds, same rollout bit for bit)"""
    resume: bool = False
    """continue from OUT/checkpoints/last.zip (the other arguments must match, except
    --timesteps, which may grow)"""
    env: Literal["parallel", "pass_select"] = "parallel"
    """'parallel': the policy acts for every robot of our team; 'pass_select': only the ball
    carrier (ssl_env/PassSelect-v3), teammates heuristic"""
    masking: Literal["maskable", "none"] = "maskable"
    """'maskable': sb3-contrib MaskablePPO; 'none': plain PPO (masked actions act as hold)"""
    heuristic_hint: bool = False
    """append the one-hot of the heuristic's action (info['heuristic_action']) to the
    observation: cloning then matches the heuristic exactly and PPO learns when to deviate"""
    learning_rate: float = 3e-4
    """PPO learning rate (after a heuristic warm start a smaller one, e.g. 1e-4, keeps more)"""
    n_steps: int = 128
    """rollout length per slot between PPO updates"""
    batch_size: int = 128
    """PPO minibatch size (at most n_steps x slots)"""
    n_epochs: int = 4
    """PPO epochs per update"""
    eval_every: int = 5_000
    """evaluate learned vs heuristic every this many timesteps (0: only at start and end); both
    play blue (with --opponents agents against the TIGERs team, so the figure compares)"""
    eval_episodes: int = 8
    """episodes per evaluation (fixed seeds EVAL_SEED, EVAL_SEED+1, ...)"""
    eval_seed: int = 10_000
    """first seed of the evaluation episodes (kept apart from the training seeds)"""
    checkpoint_every: int = 5_000
    """write checkpoints every this many timesteps"""
    progress: bool = True
    """show a progress bar"""
    opponent_pool: str | None = None
    """league-lite, with --opponents agents: yellow is a frozen policy drawn per episode from
    this directory ('auto': OUT/pool), where the policy is saved at every checkpoint; only
    blue is trained on"""
    pool_latest_prob: float = 0.5
    """with --opponent-pool: probability that yellow plays the current policy instead of a
    pool checkpoint"""

    def pool_dir(self) -> Path | None:
        """The opponent pool directory (``None`` without ``--opponent-pool``)."""
        from train.selfplay import resolve_pool

        return resolve_pool(self.out, self.opponent_pool)

    lr_after_bc: float | None = None
    """PPO learning rate after the heuristic warm start (default: --learning-rate)"""
    ent_after_bc: float | None = None
    """PPO entropy bonus after the heuristic warm start (default: --ent-coef)"""
    guide_coef: float = 0.0
    """weight of the cross-entropy towards the heuristic's action, one auxiliary pass after each
    rollout (train.guided; 0: off)"""
    guide_decay: int = 0
    """half-life of --guide-coef in timesteps (0: no decay)"""
    vf_pretrain_steps: int = 0
    """robot decisions of heuristic play on which the value network alone is pre-trained (0: off)"""
    val_seeds: int = 0
    """validation episodes (seeds VAL_SEED, VAL_SEED+1, ...); > 0 keeps OUT/best.pt, the policy
    with the best validation return (0: off)"""
    val_every: int = 10_000
    """validate every this many timesteps (with --val-seeds)"""
    val_seed: int = 20_000
    """first validation seed (kept apart from the training and evaluation seeds)"""

    def validate(self) -> None:
        from train.selfplay import check_pool_flags

        self.validate_shared(self.env, self.resume)
        check_pool_flags(self.opponents, self.opponent_pool, self.pool_latest_prob)
        positive = ("timesteps", "n_envs", "n_steps", "batch_size", "n_epochs", "eval_episodes")
        for name in positive:
            if getattr(self, name) < 1:
                raise ValueError(
                    f"--{name.replace('_', '-')} must be >= 1, got {getattr(self, name)}"
                )
        for name in (
            "eval_every",
            "checkpoint_every",
            "guide_coef",
            "guide_decay",
            "vf_pretrain_steps",
            "val_seeds",
        ):
            if getattr(self, name) < 0:
                raise ValueError(
                    f"--{name.replace('_', '-')} must be >= 0, got {getattr(self, name)}"
                )
        slots = self.n_envs * self.n_agents()
        if self.batch_size > self.n_steps * slots:
            raise ValueError(
                f"--batch-size {self.batch_size} exceeds the rollout size n_steps x slots = "
                f"{self.n_steps} x {slots} = {self.n_steps * slots}"
            )
        self._validate_guided()
        ckpt = self.out / "checkpoints" / "last.zip"
        if self.resume:
            _, state = usable_checkpoints(self.out)[0]
            saved = state["config"]
            keys = ("scenario", "env", "masking", "hidden", "activation", "env_override")
            for key in (*keys, "heuristic_hint", "opponents", "opponent_pool"):
                have = (
                    list(getattr(self, key))
                    if key in ("hidden", "env_override")
                    else getattr(self, key)
                )
                want = saved.get(key, {"opponents": "scripted", "opponent_pool": None}.get(key))
                if have != want:
                    raise ValueError(
                        f"--resume: --{key.replace('_', '-')} {have!r} differs from the "
                        f"checkpoint's {want!r}"
                    )
        elif ckpt.is_file() or ckpt.with_name("previous.zip").is_file():
            raise ValueError(
                f"{self.out} already holds a run (checkpoints/); pass --resume to "
                f"continue it or choose another --out"
            )
        if self.out.exists() and not self.out.is_dir():
            raise ValueError(f"--out {self.out} is a file; give a directory for the run")

    def _validate_guided(self) -> None:
        """The train.guided flags (checked early, before any env is built)."""
        for name in ("lr_after_bc", "ent_after_bc"):
            value = getattr(self, name)
            flag = f"--{name.replace('_', '-')}"
            if value is None:
                continue
            if self.init_from != "heuristic":
                raise ValueError(f"{flag} needs the warm start --init-from heuristic")
            if name == "lr_after_bc" and not value > 0:
                raise ValueError(f"{flag} must be > 0, got {value}")
            if name == "ent_after_bc" and not value >= 0:
                raise ValueError(f"{flag} must be >= 0, got {value}")
        if self.val_seeds and self.val_every < 1:
            raise ValueError(f"--val-every must be >= 1 with --val-seeds, got {self.val_every}")
        if self.val_seeds:
            val = range(self.val_seed, self.val_seed + self.val_seeds)
            ev = range(self.eval_seed, self.eval_seed + self.eval_episodes)
            if set(val) & set(ev):
                raise ValueError(
                    f"--val-seed {self.val_seed} .. +{self.val_seeds} overlaps the evaluation "
                    f"seeds --eval-seed {self.eval_seed} .. +{self.eval_episodes}; choose apart"
                )

    def ppo_learning_rate(self) -> float:
        """The PPO learning rate (--lr-after-bc after a warm start, else --learning-rate)."""
        if self.init_from == "heuristic" and self.lr_after_bc is not None:
            return self.lr_after_bc
        return self.learning_rate

    def ppo_ent_coef(self) -> float:
        """The PPO entropy bonus (--ent-after-bc after a warm start, else --ent-coef)."""
        if self.init_from == "heuristic" and self.ent_after_bc is not None:
            return self.ent_after_bc
        return self.ent_coef

    def n_agents(self) -> int:
        """Robots the policy controls per env copy."""
        if self.env == "pass_select":
            return 1
        from ssl_env.scenarios import make_config

        cfg = make_config(self.scenario, **self.overrides())
        if cfg.opponent_mode == "agents" and self.opponent_pool is None:
            return int(cfg.n_blue + cfg.n_yellow)  # self-play: both teams' robots are slots
        return int(cfg.n_blue)


# ============================================================================================
# Environment, model and policy export
# ============================================================================================


def env_factory(args: Args, evaluation: bool = False) -> Any:
    """A zero-argument constructor of one env copy: for training (self-play: both teams'
    agents, or blue's with yellow from the opponent pool) or, ``evaluation``, the env the
    policy is evaluated on as blue (self-play: against the TIGERs team)."""
    from train.evaluate import make_env
    from train.selfplay import evaluation_overrides

    overrides = args.overrides()
    pool = args.pool_dir()
    if evaluation:
        overrides, pool = evaluation_overrides(overrides), None

    def make() -> Any:
        env = make_env(args.scenario, args.env, **overrides)
        if pool is not None:
            from train.selfplay import PoolOpponentEnv

            env = PoolOpponentEnv(env, pool, args.pool_latest_prob)
        return env

    return make


def make_vec_env(args: Args) -> Any:
    from train.vec_env import ParallelVecEnv, SubprocParallelVecEnv

    make = env_factory(args)
    fns = [make for _ in range(args.n_envs)]
    if args.vec == "subproc":
        return SubprocParallelVecEnv(fns, heuristic_hint=args.heuristic_hint)
    return ParallelVecEnv(fns, heuristic_hint=args.heuristic_hint)


def make_model(args: Args, venv: Any, tb_dir: Path | None = None) -> Any:
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import configure

    policy_kwargs = {
        "net_arch": {"pi": list(args.hidden), "vf": list(args.hidden)},
        "activation_fn": torch.nn.Tanh if args.activation == "tanh" else torch.nn.ReLU,
    }
    common: dict[str, Any] = {
        "learning_rate": args.ppo_learning_rate(),
        "n_steps": args.n_steps,
        "batch_size": args.batch_size,
        "n_epochs": args.n_epochs,
        "gamma": args.gamma,
        "gae_lambda": args.gae_lambda,
        "clip_range": args.clip_range,
        "ent_coef": args.ppo_ent_coef(),
        "vf_coef": args.vf_coef,
        "policy_kwargs": policy_kwargs,
        "seed": args.seed,
        "device": "cpu",
        "verbose": 0,
    }
    if args.masking == "maskable":
        from sb3_contrib import MaskablePPO

        model = MaskablePPO("MlpPolicy", venv, **common)
    else:
        model = PPO("MlpPolicy", venv, **common)
    # SB3 keeps the values of the last update in its logger; no output formats, we write our own
    # TensorBoard tags (charts/, losses/, eval/).
    model.set_logger(configure(None, []))
    return model


def load_model(args: Args, venv: Any, path: Path) -> Any:
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import configure

    if args.masking == "maskable":
        from sb3_contrib import MaskablePPO

        model = MaskablePPO.load(path, env=venv, device="cpu")
    else:
        model = PPO.load(path, env=venv, device="cpu")
    model.set_logger(configure(None, []))
    return model


def actor_state_dict(policy: Any, n_hidden: int) -> dict[str, Any]:
    """The SB3 actor (``mlp_extractor.policy_net`` + ``action_net``) as :func:`build_actor` keys."""
    sd = policy.state_dict()
    out = {}
    for i in range(n_hidden):
        for p in ("weight", "bias"):
            out[f"{2 * i}.{p}"] = sd[f"mlp_extractor.policy_net.{2 * i}.{p}"]
    for p in ("weight", "bias"):
        out[f"{2 * n_hidden}.{p}"] = sd[f"action_net.{p}"]
    return out


def policy_metadata(
    args: Args, venv: Any, timesteps: int, extra: dict[str, Any] | None = None
) -> dict[str, Any]:
    from agents.learned import describe_space
    from ssl_env.version import ENV_VERSION
    from train.evaluate import versions

    config = {k: (str(v) if isinstance(v, Path) else v) for k, v in asdict(args).items()}
    meta = {
        "observation_space": describe_space(venv.full_observation_space),
        "heuristic_hint": bool(args.heuristic_hint),
        "action_space": describe_space(venv.action_space),
        "network": {"hidden": list(args.hidden), "activation": args.activation},
        "scenario": args.scenario,
        "env_version": ENV_VERSION,
        "env": args.env,
        "env_overrides": args.overrides(),
        "agents": list(venv.agent_ids),
        "config": config,
        "versions": versions(),
        "timesteps": int(timesteps),
        "algorithm": "MaskablePPO" if args.masking == "maskable" else "PPO",
    }
    meta.update(extra or {})
    return meta


def export_agent(model: Any, args: Args, venv: Any) -> Any:
    """The current policy as an :class:`agents.LearnedAgent` (greedy), without a file."""
    import copy

    from agents.learned import LearnedAgent, build_actor

    meta = policy_metadata(args, venv, model.num_timesteps)
    actor = build_actor(
        int(venv.observation_space.shape[0]),
        int(venv.action_space.n),
        list(args.hidden),
        args.activation,
    )
    actor.load_state_dict(copy.deepcopy(actor_state_dict(model.policy, len(args.hidden))))
    return LearnedAgent(actor, meta)


def push_latest(model: Any, args: Args, venv: Any) -> None:
    """Give every env copy's :class:`train.selfplay.PoolOpponentEnv` the current actor."""
    meta = policy_metadata(args, venv, model.num_timesteps)
    actor = actor_state_dict(model.policy, len(args.hidden))
    first_slots = [c * venv.n_agents for c in range(venv.n_copies)]
    venv.env_method("set_latest_policy", actor, meta, indices=first_slots)


def _atomic_write_text(path: Path, text: str) -> None:
    from agents.learned import atomic_write

    atomic_write(path, lambda fh: fh.write(text.encode()))


CHECKPOINT_NAMES = ("last", "previous")
"""The resume checkpoints in ``OUT/checkpoints``, newest first."""


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def verify_checkpoint(out: Path, name: str) -> dict[str, Any]:
    """The progress state of checkpoint ``name`` (``last`` / ``previous``) of run ``out``;
    raises ``ValueError`` naming the file and the problem: missing, unreadable or malformed
    JSON, or a zip whose SHA-256 differs from the one recorded (half of an interrupted save).
    The weights are checked when the model is loaded (:func:`load_resume_model`)."""
    zip_path = out / "checkpoints" / f"{name}.zip"
    json_path = zip_path.with_suffix(".json")
    for path in (zip_path, json_path):
        if not path.is_file():
            raise ValueError(f"{path} is missing")
    try:
        state = json.loads(json_path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{json_path} is not readable JSON ({exc})") from None
    if (
        not isinstance(state, dict)
        or not isinstance(state.get("config"), dict)
        or not isinstance(state.get("timesteps"), int)
    ):
        raise ValueError(f"{json_path} lacks the 'config' / 'timesteps' of a checkpoint")
    want = state.get("zip_sha256")
    if want is not None and _sha256(zip_path) != want:
        raise ValueError(f"{zip_path} does not match {json_path.name} (SHA-256 differs)")
    return state


def usable_checkpoints(out: Path) -> list[tuple[str, dict[str, Any]]]:
    """``[(name, state), ...]`` of the checkpoints of run ``out`` that verify, newest first;
    warns (stderr) about each one skipped. Raises ``ValueError`` if none verifies."""
    found: list[tuple[str, dict[str, Any]]] = []
    problems: list[str] = []
    for name in CHECKPOINT_NAMES:
        try:
            found.append((name, verify_checkpoint(out, name)))
        except ValueError as exc:
            problems.append(str(exc))
    if not found:
        raise ValueError(
            f"--resume: no checkpoint in {out / 'checkpoints'} verifies: "
            + "; ".join(problems)
            + f". Start afresh with another --out (or delete {out / 'checkpoints'})."
        )
    if problems and found[0][0] != "last":
        print(
            f"warning: --resume: {problems[0]}; falling back to checkpoints/{found[0][0]} "
            f"({found[0][1]['timesteps']} timesteps)",
            file=sys.stderr,
        )
    return found


def load_resume_model(args: Args, venv: Any) -> tuple[Any, dict[str, Any]]:
    """The SB3 model and progress state of the newest checkpoint of ``args.out`` that verifies
    and loads with finite weights (falling back to ``previous`` with a warning); ``ValueError``
    naming the files and what to do if none does."""
    problems: list[str] = []
    for name, state in usable_checkpoints(args.out):
        path = args.out / "checkpoints" / f"{name}.zip"
        try:
            model = load_model(args, venv, path)
        except Exception as exc:  # SB3 raises zip, pickle, key and shape errors for a bad file
            problems.append(f"{path} does not load ({type(exc).__name__}: {exc})")
            continue
        try:
            check_finite_weights(model.policy.state_dict(), str(path))
        except CheckpointError as exc:
            problems.append(str(exc))
            continue
        if problems:
            print(f"warning: --resume: {problems[-1]}; falling back to {path}", file=sys.stderr)
        return model, state
    raise ValueError(
        "--resume: no usable checkpoint: "
        + "; ".join(problems)
        + f". Start afresh with another --out (or delete {args.out / 'checkpoints'})."
    )


def save_all(
    model: Any,
    args: Args,
    venv: Any,
    history: list[dict[str, Any]],
    guided: dict[str, Any] | None = None,
) -> None:
    """Write policy.pt, checkpoints/last.zip and checkpoints/last.json, each atomically."""
    from agents.learned import atomic_write, save_checkpoint
    from train.evaluate import versions

    ckpt_dir = args.out / "checkpoints"
    last_zip, last_json = ckpt_dir / "last.zip", ckpt_dir / "last.json"
    # keep the last good checkpoint as `previous` (copied, so `last` stays whole meanwhile):
    # a kill while `last` is rewritten leaves `previous` to resume from
    try:
        verify_checkpoint(args.out, "last")
    except ValueError:
        pass  # none yet, or a broken one that is not worth keeping
    else:
        for src in (last_zip, last_json):
            data = src.read_bytes()
            atomic_write(src.with_stem("previous"), lambda fh, data=data: fh.write(data))
    atomic_write(last_zip, model.save, suffix=".zip")
    config = {k: (str(v) if isinstance(v, Path) else v) for k, v in asdict(args).items()}
    state = {
        "timesteps": int(model.num_timesteps),
        "config": config,
        "versions": versions(),
        "eval_history": history,
        "guided": guided or {},
        "time": time.time(),
        "zip_sha256": _sha256(last_zip),
    }
    _atomic_write_text(last_json, json.dumps(state, indent=2, default=str))
    last_eval = history[-1] if history else None
    meta = policy_metadata(args, venv, model.num_timesteps, {"last_eval": last_eval})
    actor = actor_state_dict(model.policy, len(args.hidden))
    save_checkpoint(args.out / "policy.pt", actor, meta)
    pool = args.pool_dir()
    if pool is not None:  # league-lite: every checkpoint joins the opponents
        from train.selfplay import pool_path

        save_checkpoint(pool_path(pool, model.num_timesteps), actor, meta)


# ============================================================================================
# Evaluation during training
# ============================================================================================


class Evaluator:
    """Learned (greedy) vs heuristic on fixed seeds; the heuristic is evaluated once."""

    def __init__(self, args: Args) -> None:
        self.args = args
        self.env = env_factory(args, evaluation=True)()
        self.seeds = [args.eval_seed + k for k in range(args.eval_episodes)]
        self._heuristic: dict[str, Any] | None = None

    def _metrics(self, agent: Any) -> tuple[dict[str, Any], list[dict[str, Any]]]:
        from train.evaluate import aggregate, run_agent

        records = run_agent(self.env, agent, self.seeds)
        return {k: v.to_json() for k, v in aggregate(records).items()}, records

    def heuristic(self) -> dict[str, Any]:
        if self._heuristic is None:
            from agents import HeuristicAgent

            metrics, records = self._metrics(HeuristicAgent.for_env(self.env))
            self._heuristic = {"metrics": metrics, "records": records}
        return self._heuristic

    def __call__(self, agent: Any, step: int) -> dict[str, Any]:
        from train.stats import paired_difference

        metrics, records = self._metrics(agent)
        heur = self.heuristic()
        diff = paired_difference(
            [r["return"] for r in records],
            [r["return"] for r in heur["records"]],
            metric="return",
            a="learned",
            b="heuristic",
        )
        return {
            "step": int(step),
            "learned": metrics,
            "heuristic": heur["metrics"],
            "return_difference": diff.to_json(),
        }


def log_eval(writer: Any, entry: dict[str, Any]) -> None:
    step = entry["step"]
    for who in ("learned", "heuristic"):
        for name, s in entry[who].items():
            if s["mean"] is not None:
                writer.add_scalar(f"eval/{who}_{name}", s["mean"], step)
    d = entry["return_difference"]["difference"]
    if d["mean"] is not None:
        writer.add_scalar("eval/return_learned_minus_heuristic", d["mean"], step)


# ============================================================================================
# Callback: progress bar, charts/ and losses/ tags, periodic evaluation and checkpoints
# ============================================================================================


def make_callback(
    args: Args,
    venv: Any,
    writer: Any,
    evaluator: Evaluator,
    history: list[dict[str, Any]],
    guided: dict[str, Any] | None = None,
) -> Any:
    from stable_baselines3.common.callbacks import BaseCallback

    class TrainingCallback(BaseCallback):  # type: ignore[misc]
        def __init__(self) -> None:
            super().__init__()
            self.ep_return = np.zeros(venv.num_envs)
            self.ep_length = np.zeros(venv.num_envs, dtype=np.int64)
            self.bar: Any = None
            self.t0 = time.time()
            self.steps0 = 0
            self.next_eval = 0
            self.next_ckpt = 0
            ids = list(venv.agent_ids)
            self.yellow = [ids[j % len(ids)].startswith("yellow_") for j in range(venv.num_envs)]

        def _on_training_start(self) -> None:
            n = self.model.num_timesteps
            self.steps0 = n
            self.t0 = time.time()
            self.next_eval = n + args.eval_every if args.eval_every else args.timesteps + 1
            self.next_ckpt = (
                n + args.checkpoint_every if args.checkpoint_every else args.timesteps + 1
            )
            if args.progress:
                from tqdm import tqdm

                self.bar = tqdm(total=args.timesteps, initial=n, unit="step", file=sys.stderr)

        def _on_step(self) -> bool:
            rewards = self.locals["rewards"]
            dones = self.locals["dones"]
            infos = self.locals["infos"]
            self.ep_return += rewards
            self.ep_length += 1
            step = self.model.num_timesteps
            finished = np.flatnonzero(dones)
            for j in finished:
                if not infos[j].get("padding", False):
                    # self-play: yellow's slots (return = -blue's) get tags of their own
                    side = "_yellow" if self.yellow[j] else ""
                    writer.add_scalar(
                        f"charts/episodic_return{side}", float(self.ep_return[j]), step
                    )
                    writer.add_scalar(f"charts/episodic_length{side}", int(self.ep_length[j]), step)
                self.ep_return[j] = 0.0
                self.ep_length[j] = 0
            if self.bar is not None:
                self.bar.update(venv.num_envs)
            return True

        def _on_rollout_start(self) -> None:
            # Called after each PPO update: the policy is the one trained on num_timesteps.
            if args.opponent_pool is not None:  # yellow's "latest" opponent is this policy
                push_latest(self.model, args, venv)
            step = self.model.num_timesteps
            if step == self.steps0:
                return
            values = dict(self.model.logger.name_to_value)
            for key, value in values.items():
                if key.startswith("train/"):
                    name = key.split("/", 1)[1]
                    tag = "charts/learning_rate" if name == "learning_rate" else f"losses/{name}"
                    writer.add_scalar(tag, float(value), step)
            sps = (step - self.steps0) / max(time.time() - self.t0, 1e-9)
            writer.add_scalar("charts/steps_per_second", sps, step)
            if step >= self.next_eval:
                self._evaluate(step)
                self.next_eval = step + args.eval_every
            if step >= self.next_ckpt:
                save_all(self.model, args, venv, history, guided)
                self.next_ckpt = step + args.checkpoint_every

        def _evaluate(self, step: int) -> None:
            entry = evaluator(export_agent(self.model, args, venv), step)
            history.append(entry)
            log_eval(writer, entry)
            writer.flush()
            if self.bar is not None:
                d = entry["return_difference"]["difference"]
                self.bar.set_postfix_str(
                    f"eval return {entry['learned']['return']['mean']:.3f} "
                    f"(heuristic {entry['heuristic']['return']['mean']:.3f}, diff {d['mean']:+.3f})"
                )

        def _on_training_end(self) -> None:
            if self.bar is not None:
                self.bar.close()

    return TrainingCallback()


# ============================================================================================
# Main
# ============================================================================================


def _with_guided(
    callback: Any, model: Any, args: Args, venv: Any, writer: Any, guided: dict[str, Any]
) -> Any:
    """``callback`` plus :func:`train.guided.make_guided_callback` (guide penalty, validation)."""
    from stable_baselines3.common.callbacks import CallbackList

    from agents.learned import save_checkpoint
    from train.guided import make_guided_callback, make_validator

    validate = None
    if args.val_seeds:
        seeds = [args.val_seed + k for k in range(args.val_seeds)]
        validate = make_validator(env_factory(args, evaluation=True)(), seeds)

    def save_best(path: Path) -> None:
        extra = {
            "validation": {"step": guided.get("best_step"), "return": guided.get("best_return")}
        }
        meta = policy_metadata(args, venv, model.num_timesteps, extra)
        save_checkpoint(path, actor_state_dict(model.policy, len(args.hidden)), meta)

    guided_cb = make_guided_callback(
        args, venv, writer, validate, lambda: export_agent(model, args, venv), save_best, guided
    )
    return CallbackList([callback, guided_cb])


def train(args: Args) -> dict[str, Any]:
    """Run training as described by ``args``; returns the final state (also in last.json)."""
    import torch
    from torch.utils.tensorboard import SummaryWriter

    from train.evaluate import versions

    torch.set_num_threads(1)  # 2 shared cores: threads only add contention for a 64-wide MLP
    args.out.mkdir(parents=True, exist_ok=True)
    venv = make_vec_env(args)
    history: list[dict[str, Any]] = []
    guided: dict[str, Any] = {}  # train.guided's validation state, saved with the checkpoints
    if args.resume:
        model, state = load_resume_model(args, venv)
        history = list(state.get("eval_history", []))
        guided = dict(state.get("guided", {}))
        # Fresh episodes after a resume, not a replay of the first ones.
        venv.seed(args.seed + int(model.num_timesteps))
        writer = SummaryWriter(str(args.out / "tb"), purge_step=int(model.num_timesteps))
    else:
        model = make_model(args, venv)
        writer = SummaryWriter(str(args.out / "tb"))
        config = {
            "args": {k: (str(v) if isinstance(v, Path) else v) for k, v in asdict(args).items()},
            "observation_space": str(venv.observation_space),
            "action_space": str(venv.action_space),
            "agents": list(venv.agent_ids),
            "slots": venv.num_envs,
            "versions": versions(),
        }
        _atomic_write_text(args.out / "config.json", json.dumps(config, indent=2, default=str))
    evaluator = Evaluator(args)
    if not args.resume:
        if args.init_from == "heuristic":
            from train.bc import behaviour_clone

            report = behaviour_clone(
                model,
                venv,
                steps=args.bc_steps,
                epochs=args.bc_epochs,
                lr=args.bc_lr,
                seed=args.seed,
            )
            for name, value in report.items():
                tag = f"losses/bc_{name}" if "loss" in name else f"charts/bc_{name}"
                writer.add_scalar(tag, float(value), 0)
            print(
                f"behaviour cloning: {report['samples']:.0f} samples, accuracy "
                f"{report['accuracy']:.3f}, cross-entropy {report['cross_entropy_loss']:.3f}",
                file=sys.stderr,
            )
            venv.seed(args.seed)  # PPO starts from the seeded starts, like without BC
        if args.vf_pretrain_steps:
            from train.guided import pretrain_value

            vf_report = pretrain_value(model, venv, args.vf_pretrain_steps, seed=args.seed + 1)
            for name, value in vf_report.items():
                writer.add_scalar(f"losses/vf_pretrain_{name}", float(value), 0)
            venv.seed(args.seed)
        entry = evaluator(export_agent(model, args, venv), 0)
        history.append(entry)
        log_eval(writer, entry)
        save_all(model, args, venv, history, guided)
    remaining = args.timesteps - int(model.num_timesteps)
    if remaining > 0:
        callback = make_callback(args, venv, writer, evaluator, history, guided)
        if args.guide_coef > 0 or args.val_seeds:
            callback = _with_guided(callback, model, args, venv, writer, guided)
        model.learn(
            total_timesteps=remaining,
            callback=callback,
            reset_num_timesteps=False,
            progress_bar=False,
        )
        entry = evaluator(export_agent(model, args, venv), int(model.num_timesteps))
        history.append(entry)
        log_eval(writer, entry)
        save_all(model, args, venv, history, guided)
    writer.close()
    venv.close()
    final = history[-1]
    return {
        "timesteps": int(model.num_timesteps),
        "eval": final,
        "out": str(args.out),
        "guided": guided,
    }


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(Args, argv, prog="python -m train.ppo")
    try:
        result = train(args)
    except ValueError as exc:  # no usable checkpoint to resume from (names the files)
        print(f"error: {exc}", file=sys.stderr)
        return 2
    ev = result["eval"]
    d = ev["return_difference"]["difference"]
    print(
        f"trained {result['timesteps']} steps; eval return learned "
        f"{ev['learned']['return']['mean']:.3f} vs heuristic "
        f"{ev['heuristic']['return']['mean']:.3f} "
        f"(diff {d['mean']:+.3f}); policy: {args.out / 'policy.pt'}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())


__all__ = ["Args", "actor_state_dict", "export_agent", "main", "train"]

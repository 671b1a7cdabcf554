"""A trained policy loaded from a checkpoint file, runnable with torch alone (CPU).

Checkpoint format (``format = "ssl-pass-policy"``, ``format_version = 1``): one file written by
``torch.save`` holding a plain dict

========================  ===================================================================
key                       value
========================  ===================================================================
``format``                ``"ssl-pass-policy"``
``format_version``        ``1``
``metadata``              a JSON string (below)
``state_dict``            the actor's tensors, keys of :func:`build_actor` (``"0.weight"`` ...)
========================  ===================================================================

``metadata`` fields: ``observation_space`` (the env's observation, ``{"type": "Box",
"shape": [d], "dtype"}``), ``heuristic_hint`` (bool: the network also reads
:func:`heuristic_hint`, so its input is ``d + n`` wide and ``act`` needs
``info["heuristic_action"]``),
``action_space`` (``{"type": "Discrete", "n": n}``), ``network`` (``{"hidden": [64, 64],
"activation": "tanh"}``), ``scenario`` (name), ``env_version`` (:data:`ssl_env.ENV_VERSION` at
training time; ``train.evaluate`` warns on a mismatch), ``env_overrides`` (dict), ``config``
(the training arguments), ``versions`` (package versions), ``timesteps`` (environment steps
trained), and optionally ``metrics``. Only plain tensors and strings are stored, so loading uses
``torch.load(weights_only=True)``: a checkpoint cannot run code.

The actor is an MLP from the flat observation to one logit per action; masked actions get
``-inf`` before the argmax (greedy, the default) or the draw (``deterministic=False``, using the
agent's ``numpy.random.Generator``).

Every way a checkpoint can be wrong raises :class:`CheckpointError` (a ``ValueError``) naming
what is wrong: missing file, not a torch file / truncated, wrong format or version, tensors that
do not fit the network, or (via :meth:`LearnedAgent.check_spaces`) an observation or action space
different from the environment's.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, BinaryIO

import numpy as np

from agents.base import action_mask_of, features_of

if TYPE_CHECKING:
    import torch

__all__ = [
    "CHECKPOINT_FORMAT",
    "CHECKPOINT_VERSION",
    "CheckpointError",
    "LearnedAgent",
    "atomic_write",
    "build_actor",
    "check_finite_weights",
    "describe_space",
    "heuristic_hint",
    "load_checkpoint",
    "save_checkpoint",
]

CHECKPOINT_FORMAT = "ssl-pass-policy"
CHECKPOINT_VERSION = 1
_ACTIVATIONS = ("tanh", "relu")


def heuristic_hint(info: Mapping[str, Any] | None, n_actions: int) -> np.ndarray:
    """One-hot ``(n_actions,)`` float32 of ``info["heuristic_action"]``.

    Policies trained with ``--heuristic-hint`` read it appended to the observation: the
    heuristic's choice becomes an input feature, so behaviour cloning can match it exactly and
    PPO learns *when to deviate* from it (a residual on the heuristic).
    """
    if info is None or "heuristic_action" not in info:
        raise ValueError(
            "this policy reads the heuristic's action as a feature: info['heuristic_action'] "
            "is required (ssl_env puts it in every agent's info)"
        )
    action = int(info["heuristic_action"])
    if not 0 <= action < n_actions:
        raise ValueError(f"info['heuristic_action'] {action} is outside [0, {n_actions})")
    hint = np.zeros(n_actions, dtype=np.float32)
    hint[action] = 1.0
    return hint


class CheckpointError(ValueError):
    """A checkpoint is missing, corrupt, of another format/version or does not fit the env."""


def describe_space(space: Any) -> dict[str, Any]:
    """A JSON description of a Gymnasium ``Box`` or ``Discrete`` space (what checkpoints store).

    A ``Dict`` with ``"observation"``/``"action_mask"`` is described by its ``"observation"``
    part, since that is what the network reads.
    """
    kind = type(space).__name__
    if kind == "Dict" and "observation" in space.spaces:
        return describe_space(space.spaces["observation"])
    if kind == "Box":
        return {"type": "Box", "shape": [int(s) for s in space.shape], "dtype": str(space.dtype)}
    if kind == "Discrete":
        return {"type": "Discrete", "n": int(space.n)}
    raise CheckpointError(f"unsupported space {space!r}: checkpoints hold Box or Discrete spaces")


def build_actor(obs_dim: int, n_actions: int, hidden: list[int], activation: str) -> Any:
    """``torch.nn.Sequential`` MLP ``(batch, obs_dim) -> (batch, n_actions)`` logits."""
    import torch

    if activation not in _ACTIVATIONS:
        raise CheckpointError(f"activation must be one of {_ACTIVATIONS}, got {activation!r}")
    act = torch.nn.Tanh if activation == "tanh" else torch.nn.ReLU
    layers: list[torch.nn.Module] = []
    width = obs_dim
    for h in hidden:
        layers += [torch.nn.Linear(width, int(h)), act()]
        width = int(h)
    layers.append(torch.nn.Linear(width, n_actions))
    return torch.nn.Sequential(*layers)


def save_checkpoint(
    path: str | os.PathLike[str],
    state_dict: Mapping[str, torch.Tensor],
    metadata: Mapping[str, Any],
) -> Path:
    """Write a policy checkpoint atomically (temp file in the same directory, then rename).

    A kill during the write leaves either the old file or the new one, never half a file.
    """
    import torch

    for key in ("observation_space", "action_space", "network"):
        if key not in metadata:
            raise ValueError(f"checkpoint metadata needs {key!r}")
    payload = {
        "format": CHECKPOINT_FORMAT,
        "format_version": CHECKPOINT_VERSION,
        "metadata": json.dumps(dict(metadata), sort_keys=True, default=str),
        "state_dict": {k: v.detach().cpu().clone() for k, v in state_dict.items()},
    }
    return atomic_write(path, lambda fh: torch.save(payload, fh))


def atomic_write(
    path: str | os.PathLike[str], write: Callable[[BinaryIO], object], suffix: str = ".tmp"
) -> Path:
    """Write a file atomically: ``write(fh)`` fills a temp file (binary, ``suffix``) in the same
    directory (created if missing), which is flushed to disk and renamed to ``path``.

    A kill during the write leaves either the old file or the new one, never half a file; on an
    error the temp file is removed and the error re-raised. Returns ``path`` as a ``Path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=suffix, dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def check_finite_weights(state_dict: Mapping[str, Any], where: str) -> None:
    """Raise :class:`CheckpointError` naming ``where`` and the first tensor with a NaN or
    infinite value (such a policy acts on garbage, e.g. greedily always the first action)."""
    import torch

    for key, value in state_dict.items():
        finite = (
            not isinstance(value, torch.Tensor)
            or not value.is_floating_point()
            or bool(torch.isfinite(value).all())
        )
        if not finite:
            bad = int((~torch.isfinite(value)).sum())
            raise CheckpointError(
                f"{where}: weight {key!r} has {bad} non-finite (NaN or inf) value(s); "
                f"the checkpoint is unusable (retrain, or use an earlier checkpoint)"
            )


def load_checkpoint(path: str | os.PathLike[str]) -> tuple[dict[str, Any], dict[str, Any]]:
    """``(metadata, state_dict)`` of a checkpoint, checked for format and version."""
    import torch

    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint not found: {str(path)!r}")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types (pickle, zip, runtime) for a bad file
        raise CheckpointError(
            f"checkpoint {str(path)!r} is corrupt or not a torch file ({type(exc).__name__}: "
            f"{str(exc).splitlines()[0] if str(exc) else ''})"
        ) from exc
    if not isinstance(payload, dict) or payload.get("format") != CHECKPOINT_FORMAT:
        raise CheckpointError(
            f"checkpoint {str(path)!r} is not an {CHECKPOINT_FORMAT!r} file "
            f"(format={payload.get('format') if isinstance(payload, dict) else None!r})"
        )
    version = payload.get("format_version")
    if version != CHECKPOINT_VERSION:
        raise CheckpointError(
            f"checkpoint {str(path)!r} has format version {version!r}; this code reads version "
            f"{CHECKPOINT_VERSION}"
        )
    try:
        metadata = json.loads(payload["metadata"])
        state_dict = dict(payload["state_dict"])
    except (KeyError, TypeError, json.JSONDecodeError) as exc:
        raise CheckpointError(f"checkpoint {str(path)!r} has corrupt metadata: {exc}") from exc
    for key in ("observation_space", "action_space", "network"):
        if key not in metadata:
            raise CheckpointError(f"checkpoint {str(path)!r} metadata lacks {key!r}")
    check_finite_weights(state_dict, f"checkpoint {str(path)!r}")
    return metadata, state_dict


class LearnedAgent:
    """A trained actor network. Build with :meth:`load`.

    Args:
        actor: the ``torch.nn.Module`` mapping ``(batch, d)`` features to ``(batch, n)`` logits.
        metadata: the checkpoint metadata (see the module docstring).
        deterministic: greedy (``True``) or sample from the masked softmax.
        rng: generator for sampling (``seed`` makes one).
    """

    def __init__(
        self,
        actor: Any,
        metadata: Mapping[str, Any],
        deterministic: bool = True,
        rng: np.random.Generator | None = None,
        seed: int | None = None,
    ) -> None:
        self.actor = actor.eval()
        self.metadata = dict(metadata)
        self.deterministic = deterministic
        self.rng = rng if rng is not None else np.random.default_rng(seed)
        self.n_actions = int(self.metadata["action_space"]["n"])
        self.uses_hint = bool(self.metadata.get("heuristic_hint", False))
        self.obs_dim = int(self.metadata["observation_space"]["shape"][0]) + (
            self.n_actions if self.uses_hint else 0
        )

    @classmethod
    def load(
        cls,
        path: str | os.PathLike[str],
        deterministic: bool = True,
        rng: np.random.Generator | None = None,
        seed: int | None = None,
    ) -> LearnedAgent:
        """Load a checkpoint onto the CPU; raises :class:`CheckpointError` naming the problem."""
        metadata, state_dict = load_checkpoint(path)
        obs, act, net = metadata["observation_space"], metadata["action_space"], metadata["network"]
        if obs.get("type") != "Box" or len(obs.get("shape", [])) != 1:
            raise CheckpointError(f"checkpoint observation space must be a 1-D Box, got {obs}")
        if act.get("type") != "Discrete":
            raise CheckpointError(f"checkpoint action space must be Discrete, got {act}")
        n_in = int(obs["shape"][0]) + (int(act["n"]) if metadata.get("heuristic_hint") else 0)
        try:
            actor = build_actor(n_in, int(act["n"]), list(net["hidden"]), str(net["activation"]))
            actor.load_state_dict(state_dict, strict=True)
        except (KeyError, RuntimeError, TypeError) as exc:
            raise CheckpointError(
                f"checkpoint {str(path)!r}: weights do not fit the network {net} "
                f"(observation {obs['shape']}, {act['n']} actions): {exc}"
            ) from exc
        return cls(actor, metadata, deterministic=deterministic, rng=rng, seed=seed)

    @property
    def scenario(self) -> str | None:
        """The scenario the policy was trained on."""
        value = self.metadata.get("scenario")
        return None if value is None else str(value)

    @property
    def env_version(self) -> int | None:
        """The env version (:data:`ssl_env.ENV_VERSION`) the policy was trained on, if recorded."""
        value = self.metadata.get("env_version")
        return None if value is None else int(value)

    def check_spaces(self, observation_space: Any, action_space: Any) -> None:
        """Raise :class:`CheckpointError` if the env's spaces differ from the checkpoint's."""
        want_obs, want_act = self.metadata["observation_space"], self.metadata["action_space"]
        got_obs, got_act = describe_space(observation_space), describe_space(action_space)
        if got_obs["type"] != want_obs["type"] or got_obs["shape"] != want_obs["shape"]:
            raise CheckpointError(
                f"observation space mismatch: the checkpoint expects {want_obs['type']} of shape "
                f"{tuple(want_obs['shape'])} (scenario {self.scenario!r}), the environment gives "
                f"{got_obs['type']} of shape {tuple(got_obs.get('shape', ()))}"
            )
        if got_act != want_act:
            raise CheckpointError(
                f"action space mismatch: the checkpoint expects {want_act} "
                f"(scenario {self.scenario!r}), the environment gives {got_act}"
            )

    def logits(self, features: np.ndarray) -> np.ndarray:
        """Raw logits ``(batch, n_actions)`` for network inputs ``(batch, d)`` or ``(d,)``.

        ``d`` is the observation width, plus ``n_actions`` for the heuristic hint when the policy
        uses one (:attr:`uses_hint`).
        """
        import torch

        x = np.asarray(features, dtype=np.float32)
        if x.ndim == 1:
            x = x[None]
        if x.shape[-1] != self.obs_dim:
            raise ValueError(
                f"observation has {x.shape[-1]} features, the policy expects {self.obs_dim}"
            )
        with torch.no_grad():
            out = self.actor(torch.from_numpy(x))
        result: np.ndarray = out.numpy().astype(np.float64)
        return result

    def act(self, observation: Any, info: Mapping[str, Any] | None = None) -> int:
        """Greedy (or sampled) valid action for one observation."""
        features = features_of(observation)
        if self.uses_hint:
            features = np.concatenate([features, heuristic_hint(info, self.n_actions)])
        logits = self.logits(features)[0]
        mask = action_mask_of(observation, info)
        if mask is not None:
            if mask.shape != logits.shape:
                raise ValueError(
                    f"action mask has shape {mask.shape}, the policy has {logits.shape[0]} actions"
                )
            if not mask.any():
                raise ValueError("action mask allows no action")
            logits = np.where(mask, logits, -np.inf)
        if self.deterministic:
            return int(np.argmax(logits))
        z = np.exp(logits - logits.max())
        return int(self.rng.choice(logits.size, p=z / z.sum()))

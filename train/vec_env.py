"""An SB3 ``VecEnv`` over PettingZoo parallel envs: one slot per (env copy, agent).

Parameter sharing means one policy acts for every robot of our team, so SB3 should see each
robot as its own environment. :class:`ParallelVecEnv` runs ``E`` copies of a parallel env with
agents ``A = (blue_0, ..., blue_{n-1})`` and presents ``num_envs = E · n`` slots; slot
``j`` is agent ``A[j % n]`` of copy ``j // n``.

Why not SuperSuit's ``pettingzoo_env_to_vec_env_v1`` + ``concat_vec_envs_v1``: it rejects
``reset(seed=...)`` in current SB3 and drops ``TimeLimit.truncated``, so a time-out would be
learned as a real ending (no bootstrap of the value). Here:

* ``seed(s)`` makes the next ``reset`` seed copy ``i`` with ``s + i``; later auto-resets pass no
  seed and continue each copy's generator, so a seeded run is reproducible end to end.
* A slot's episode ends when its agent terminates or truncates. The info of that step carries
  ``"terminal_observation"`` and ``"TimeLimit.truncated" = truncated and not terminated``, which
  is what SB3's rollout collection uses to bootstrap time-outs.
* A copy is reset when all its agents are done. An agent that finishes before its teammates
  ("black death") sees zero observations and zero rewards until the copy resets, and its slot
  reports a second, terminating ``done`` then (info ``"padding": True``), so the padding is an
  episode of its own and never leaks into the next real one.
* Dict observations ``{"observation", "action_mask"}`` are split: SB3 sees the ``observation``
  Box; masks are served by :meth:`action_masks` (``env_method("action_masks")``, what
  ``sb3_contrib.MaskablePPO`` asks for). A padded slot allows every action.
* :attr:`last_infos` / :attr:`last_masks` hold the current per-slot infos and masks, so the
  heuristic (``info["heuristic_action"]``) can act on the vectorised env (behaviour cloning,
  evaluation during training).

:class:`SubprocParallelVecEnv` is the same vector env with the copies stepped in ``P`` worker
processes (``train.ppo --vec subproc``): worker ``w`` runs a :class:`ParallelVecEnv` over its
contiguous block of copies, so seeding (copy ``i`` gets ``seed + i``), truncation, padding and
masks are the in-process code path and a seeded run gives the same slots bit for bit. A worker
that dies raises :class:`EnvWorkerError` naming it.
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvStepReturn

__all__ = ["EnvWorkerError", "GymAsParallel", "ParallelVecEnv", "SubprocParallelVecEnv"]


def copy_seeds(seed: int | None, n_copies: int) -> list[int | None]:
    """Per-copy reset seeds of a vec env: copy ``i`` gets ``seed + i`` (all ``None`` without)."""
    if seed is None:
        return [None] * n_copies
    return [int(seed) + i for i in range(n_copies)]


class _SlotViews:
    """What both vector envs serve the same way from their per-slot state: seeding, the live
    slots, the masks, and SB3's index and wrapper queries (the transport differs)."""

    num_envs: int
    n_copies: int
    _env_seeds: list[int | None]
    _alive: np.ndarray
    last_masks: np.ndarray

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seeds for the next :meth:`reset`: copy ``i`` gets ``seed + i``."""
        self._env_seeds = copy_seeds(seed, self.n_copies)
        return list(self._env_seeds)

    @property
    def alive(self) -> np.ndarray:
        """(num_envs,) bool: slots whose agent is currently playing (not padding)."""
        return self._alive.copy()

    def action_masks(self) -> np.ndarray:
        """Current masks, shape ``(num_envs, n_actions)`` bool."""
        return self.last_masks.copy()

    @property
    def template_env(self) -> Any:
        raise NotImplementedError

    def has_attr(self, attr_name: str) -> bool:
        if attr_name == "action_masks":
            return True
        return hasattr(self.template_env, attr_name)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """``action_masks`` from the slots' masks (what MaskablePPO asks), else the env copies'
        method (once per slot of ``indices``)."""
        if method_name == "action_masks":
            return [self.last_masks[j].copy() for j in self._get_indices(indices)]
        return self._call(method_name, method_args, method_kwargs, indices)

    def _call(
        self, method_name: str, args: Sequence[Any], kwargs: dict[str, Any], indices: VecEnvIndices
    ) -> list[Any]:
        raise NotImplementedError

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def _get_indices(self, indices: VecEnvIndices) -> Iterable[int]:
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return indices


class ParallelVecEnv(_SlotViews, VecEnv):
    """``E`` copies of a PettingZoo ``ParallelEnv`` flattened to ``E · n_agents`` SB3 slots.

    Args:
        env_fns: one constructor per copy; every copy must have the same agents and spaces.
        agents: the agent ids to control (default: ``possible_agents`` of the first copy).
        heuristic_hint: append the one-hot of ``info["heuristic_action"]`` (width
            ``n_actions``) to every observation (:func:`agents.learned.heuristic_hint`).
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], Any]],
        agents: Sequence[str] | None = None,
        heuristic_hint: bool = False,
    ) -> None:
        if not env_fns:
            raise ValueError("env_fns must hold at least one environment constructor")
        self.envs = [fn() for fn in env_fns]
        first = self.envs[0]
        self.agent_ids: tuple[str, ...] = tuple(
            agents if agents is not None else first.possible_agents
        )
        if not self.agent_ids:
            raise ValueError("the environment has no agents")
        for env in self.envs:
            missing = set(self.agent_ids) - set(env.possible_agents)
            if missing:
                raise ValueError(f"agents {sorted(missing)} are not in the env's possible_agents")
        obs_space = first.observation_space(self.agent_ids[0])
        act_space = first.action_space(self.agent_ids[0])
        for agent in self.agent_ids[1:]:
            if (
                first.observation_space(agent) != obs_space
                or first.action_space(agent) != act_space
            ):
                raise ValueError(
                    "parameter sharing needs one observation and action space for all agents; "
                    f"{agent!r} differs from {self.agent_ids[0]!r}"
                )
        self.dict_observations = isinstance(obs_space, spaces.Dict)
        if self.dict_observations:
            if "observation" not in obs_space.spaces:
                raise ValueError("Dict observations need an 'observation' entry")
            flat_space = obs_space.spaces["observation"]
        else:
            flat_space = obs_space
        if not isinstance(act_space, spaces.Discrete):
            raise ValueError(f"only Discrete action spaces are supported, got {act_space!r}")
        self.n_copies = len(self.envs)
        self.n_agents = len(self.agent_ids)
        self.full_observation_space = obs_space
        self._n_actions = int(act_space.n)
        self.heuristic_hint = heuristic_hint
        if heuristic_hint:
            if len(flat_space.shape) != 1:
                raise ValueError("heuristic_hint needs 1-D observations")
            low = np.concatenate([flat_space.low, np.zeros(self._n_actions, np.float32)])
            high = np.concatenate([flat_space.high, np.ones(self._n_actions, np.float32)])
            flat_space = spaces.Box(
                low.astype(np.float32), high.astype(np.float32), dtype=np.float32
            )
        self._obs_shape = flat_space.shape
        self._obs_dtype = flat_space.dtype
        super().__init__(self.n_copies * self.n_agents, flat_space, act_space)
        self._env_seeds: list[int | None] = [None] * self.n_copies
        self._actions = np.zeros(self.num_envs, dtype=np.int64)
        self.last_infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        self.last_masks = np.ones((self.num_envs, self._n_actions), dtype=bool)
        self._alive = np.zeros(self.num_envs, dtype=bool)

    @property
    def template_env(self) -> Any:
        """One env copy to read the layout and config from (not to step)."""
        return self.envs[0]

    # ------------------------------------------------------------------ helpers
    def _slot(self, copy: int, k: int) -> int:
        return copy * self.n_agents + k

    def _split(self, obs: Any, info: Any) -> tuple[np.ndarray, np.ndarray]:
        if self.dict_observations:
            vec = np.asarray(obs["observation"], dtype=self._obs_dtype)
            mask = np.asarray(obs.get("action_mask", np.ones(self._n_actions)), dtype=bool)
        else:
            vec = np.asarray(obs, dtype=self._obs_dtype)
            mask = np.ones(self._n_actions, dtype=bool)
        if self.heuristic_hint:
            from agents.learned import heuristic_hint

            vec = np.concatenate([vec.reshape(-1), heuristic_hint(info, self._n_actions)])
        return vec, mask.reshape(-1)

    def _reset_copy(self, copy: int, out_obs: np.ndarray, seed: int | None, options: Any) -> None:
        kwargs: dict[str, Any] = {"seed": seed}
        if options:
            kwargs["options"] = options
        obs, infos = self.envs[copy].reset(**kwargs)
        for k, agent in enumerate(self.agent_ids):
            j = self._slot(copy, k)
            if agent in obs:
                out_obs[j], self.last_masks[j] = self._split(obs[agent], infos.get(agent, {}))
                self._alive[j] = True
            else:
                out_obs[j] = 0
                self.last_masks[j] = True
                self._alive[j] = False
            info = dict(infos.get(agent, {}))
            self.reset_infos[j] = info
            self.last_infos[j] = info

    # ------------------------------------------------------------------ VecEnv API
    def reset(self) -> np.ndarray:
        obs = np.zeros((self.num_envs, *self._obs_shape), dtype=self._obs_dtype)
        for copy in range(self.n_copies):
            options = self._options[copy * self.n_agents] if self._options else None
            self._reset_copy(copy, obs, self._env_seeds[copy], options)
        self._env_seeds = [None] * self.n_copies
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.num_envs)

    def step_wait(self) -> VecEnvStepReturn:
        obs = np.zeros((self.num_envs, *self._obs_shape), dtype=self._obs_dtype)
        rewards = np.zeros(self.num_envs, dtype=np.float32)
        dones = np.zeros(self.num_envs, dtype=bool)
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for copy, env in enumerate(self.envs):
            live = set(env.agents)
            actions = {
                agent: int(self._actions[self._slot(copy, k)])
                for k, agent in enumerate(self.agent_ids)
                if agent in live
            }
            o, r, term, trunc, info = env.step(actions)
            for k, agent in enumerate(self.agent_ids):
                j = self._slot(copy, k)
                if agent not in live:
                    continue  # already padded: zero obs, reward and info
                if agent in o:
                    obs[j], self.last_masks[j] = self._split(o[agent], info.get(agent, {}))
                rewards[j] = float(r.get(agent, 0.0))
                infos[j] = dict(info.get(agent, {}))
                terminated = bool(term.get(agent, False))
                truncated = bool(trunc.get(agent, False))
                if terminated or truncated:
                    dones[j] = True
                    infos[j]["terminal_observation"] = obs[j].copy()
                    infos[j]["TimeLimit.truncated"] = truncated and not terminated
                    obs[j] = 0
                    self.last_masks[j] = True
                    self._alive[j] = False
            if not env.agents:
                for k in range(self.n_agents):
                    j = self._slot(copy, k)
                    if not dones[j]:
                        # Padded since an earlier step: close its padding episode here.
                        dones[j] = True
                        infos[j]["terminal_observation"] = np.zeros_like(obs[j])
                        infos[j]["TimeLimit.truncated"] = False
                        infos[j]["padding"] = True
                for k in range(self.n_agents):
                    infos[self._slot(copy, k)]["episode_end"] = True
                self._reset_copy(copy, obs, None, None)
            else:
                for k in range(self.n_agents):
                    j = self._slot(copy, k)
                    self.last_infos[j] = infos[j]
        return obs, rewards, dones, infos

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def _copies(self, indices: VecEnvIndices) -> list[int]:
        return [j // self.n_agents for j in self._get_indices(indices)]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [getattr(self.envs[c], attr_name) for c in self._copies(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for c in sorted(set(self._copies(indices))):
            setattr(self.envs[c], attr_name, value)

    def _call(
        self, method_name: str, args: Sequence[Any], kwargs: dict[str, Any], indices: VecEnvIndices
    ) -> list[Any]:
        return [getattr(self.envs[c], method_name)(*args, **kwargs) for c in self._copies(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [env.render() for env in self.envs]


class EnvWorkerError(RuntimeError):
    """An env worker process of :class:`SubprocParallelVecEnv` died or raised."""


def _worker_main(
    conn: Any, fns: Any, agents: Sequence[str] | None, heuristic_hint: bool
) -> None:  # pragma: no cover - runs in the child process
    """Serve one :class:`ParallelVecEnv` over ``fns`` (a ``CloudpickleWrapper``) on ``conn``."""
    import traceback

    try:
        venv = ParallelVecEnv(fns.var, agents=agents, heuristic_hint=heuristic_hint)
    except BaseException:
        conn.send(("error", traceback.format_exc()))
        conn.close()
        return
    try:  # the env needs no torch threads; a worker with several would compete for the cores
        import torch

        torch.set_num_threads(1)
    except ImportError:
        pass
    conn.send(("ok", None))
    sent_reset: list[Any] = []

    def state() -> tuple[Any, ...]:
        # reset infos change only when a copy resets: sent then, else None (kept by the parent)
        nonlocal sent_reset
        reset = list(venv.reset_infos)
        fresh = len(reset) != len(sent_reset) or any(
            a is not b for a, b in zip(reset, sent_reset, strict=False)
        )
        if fresh:
            sent_reset = reset
        masks = venv.last_masks.copy()
        return (masks, venv.alive, list(venv.last_infos), reset if fresh else None)

    while True:
        try:
            cmd, data = conn.recv()
        except (EOFError, KeyboardInterrupt):
            break
        try:
            if cmd == "reset":
                seed, options = data
                if seed is not None:
                    venv.seed(seed)
                if options is not None:
                    venv.set_options(options)
                out: Any = (venv.reset(), *state())
            elif cmd == "step":
                out = (*venv.step(data), *state())
            elif cmd == "get_attr":
                out = venv.get_attr(data[0], data[1])
            elif cmd == "set_attr":
                out = venv.set_attr(data[0], data[1], data[2])
            elif cmd == "env_method":
                out = venv.env_method(data[0], *data[1], indices=data[3], **data[2])
            elif cmd == "render":
                out = venv.get_images()
            elif cmd == "close":
                venv.close()
                conn.send(("ok", None))
                break
            else:
                raise ValueError(f"unknown command {cmd!r}")
        except BaseException:
            conn.send(("error", traceback.format_exc()))
            continue
        conn.send(("ok", out))
    conn.close()


class SubprocParallelVecEnv(_SlotViews, VecEnv):
    """:class:`ParallelVecEnv` with the env copies stepped in worker processes.

    Slots, seeding, truncation, padding, masks and infos are those of :class:`ParallelVecEnv`
    (each worker runs one over its block of copies), so the same seed gives the same rollout bit
    for bit, whatever ``n_procs``. The main process keeps a one-copy ``ParallelVecEnv`` that is
    never stepped, for the spaces and :attr:`template_env`.

    Args:
        env_fns: one constructor per copy (pickled with cloudpickle, so closures work).
        agents: the agent ids to control (default: ``possible_agents``).
        heuristic_hint: as in :class:`ParallelVecEnv`.
        n_procs: worker processes, in ``[1, len(env_fns)]`` (default one per copy); copies are
            split into contiguous blocks.
        start_method: ``multiprocessing`` start method (default ``"forkserver"`` where available,
            else ``"spawn"``; ``"fork"`` is unsafe once torch has started threads).

    Raises:
        EnvWorkerError: a worker failed to build its envs, raised in an env, or died.
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], Any]],
        agents: Sequence[str] | None = None,
        heuristic_hint: bool = False,
        n_procs: int | None = None,
        start_method: str | None = None,
    ) -> None:
        from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper

        if not env_fns:
            raise ValueError("env_fns must hold at least one environment constructor")
        n_copies = len(env_fns)
        procs = n_copies if n_procs is None else int(n_procs)
        if not 1 <= procs <= n_copies:
            raise ValueError(
                f"n_procs must be in [1, {n_copies}] (one per env copy at most), got {n_procs}"
            )
        methods = mp.get_all_start_methods()
        method = start_method or ("forkserver" if "forkserver" in methods else "spawn")
        if method not in methods:
            raise ValueError(f"start_method {method!r} is not available; accepted: {methods}")
        self._template = ParallelVecEnv([env_fns[0]], agents=agents, heuristic_hint=heuristic_hint)
        t = self._template
        self.agent_ids = t.agent_ids
        self.n_agents = t.n_agents
        self.n_copies = n_copies
        self.full_observation_space = t.full_observation_space
        self.dict_observations = t.dict_observations
        self.heuristic_hint = heuristic_hint
        self._n_actions = t._n_actions
        self._obs_shape = t._obs_shape
        self._obs_dtype = t._obs_dtype
        super().__init__(n_copies * self.n_agents, t.observation_space, t.action_space)
        blocks = [b.tolist() for b in np.array_split(np.arange(n_copies), procs)]
        self._blocks: list[list[int]] = blocks
        self._worker_of = np.zeros(n_copies, dtype=np.int64)
        for w, block in enumerate(blocks):
            self._worker_of[block] = w
        ctx = mp.get_context(method)
        if method == "forkserver":
            # The server imports this module (numpy, torch via SB3) once; workers fork from it
            # with it loaded instead of importing it each (seconds per worker on a busy machine).
            ctx.set_forkserver_preload([__name__])
        self._conns: list[Any] = []
        self._procs: list[Any] = []
        self._closed = False
        for w, block in enumerate(blocks):
            parent, child = ctx.Pipe()
            fns = CloudpickleWrapper([env_fns[i] for i in block])
            proc = ctx.Process(
                target=_worker_main,
                args=(child, fns, list(self.agent_ids), heuristic_hint),
                daemon=True,
                name=f"ssl-pass-env-worker-{w}",
            )
            proc.start()
            child.close()
            self._conns.append(parent)
            self._procs.append(proc)
        try:
            for w in range(procs):
                self._recv(w)
        except BaseException:
            self.close()
            raise
        self._env_seeds: list[int | None] = [None] * n_copies
        self._actions = np.zeros(self.num_envs, dtype=np.int64)
        self.last_infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        self.last_masks = np.ones((self.num_envs, self._n_actions), dtype=bool)
        self._alive = np.zeros(self.num_envs, dtype=bool)

    @property
    def n_procs(self) -> int:
        """Number of worker processes."""
        return len(self._procs)

    @property
    def template_env(self) -> Any:
        """An env copy in this process to read the layout and config from (never stepped)."""
        return self._template.envs[0]

    @property
    def worker_pids(self) -> list[int]:
        """Process ids of the workers."""
        return [int(p.pid) for p in self._procs]

    # ------------------------------------------------------------------ transport
    def _dead(self, w: int, exc: BaseException | None) -> EnvWorkerError:
        proc = self._procs[w]
        proc.join(timeout=1.0)
        return EnvWorkerError(
            f"env worker {w} (pid {proc.pid}, env copies {self._blocks[w]}) died "
            f"(exit code {proc.exitcode}); the last checkpoint written is kept"
            + (f" [{type(exc).__name__}]" if exc is not None else "")
        )

    def _send(self, w: int, cmd: str, data: Any) -> None:
        if self._closed:
            raise EnvWorkerError("the vector env is closed")
        try:
            self._conns[w].send((cmd, data))
        except (BrokenPipeError, ConnectionResetError, EOFError, OSError) as exc:
            raise self._dead(w, exc) from exc

    def _recv(self, w: int) -> Any:
        try:
            status, payload = self._conns[w].recv()
        except (BrokenPipeError, ConnectionResetError, EOFError, OSError) as exc:
            raise self._dead(w, exc) from exc
        if status != "ok":
            raise EnvWorkerError(
                f"env worker {w} (env copies {self._blocks[w]}) raised:\n{payload}"
            )
        return payload

    def _slots(self, w: int) -> slice:
        block = self._blocks[w]
        return slice(block[0] * self.n_agents, (block[-1] + 1) * self.n_agents)

    def _store(self, w: int, masks: Any, alive: Any, infos: Any, reset_infos: Any) -> None:
        sl = self._slots(w)
        self.last_masks[sl] = masks
        self._alive[sl] = alive
        self.last_infos[sl] = infos
        if reset_infos is not None:  # None: unchanged since the worker last sent them
            self.reset_infos[sl] = reset_infos

    # ------------------------------------------------------------------ VecEnv API
    def reset(self) -> np.ndarray:
        obs = np.zeros((self.num_envs, *self._obs_shape), dtype=self._obs_dtype)
        for w, block in enumerate(self._blocks):
            sl = self._slots(w)
            options = list(self._options[sl]) if self._options else None
            self._send(w, "reset", (self._env_seeds[block[0]], options))
        for w in range(self.n_procs):
            o, *rest = self._recv(w)
            obs[self._slots(w)] = o
            self._store(w, *rest)
        self._env_seeds = [None] * self.n_copies
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.num_envs)
        for w in range(self.n_procs):
            self._send(w, "step", self._actions[self._slots(w)].copy())

    def step_wait(self) -> VecEnvStepReturn:
        obs = np.zeros((self.num_envs, *self._obs_shape), dtype=self._obs_dtype)
        rewards = np.zeros(self.num_envs, dtype=np.float32)
        dones = np.zeros(self.num_envs, dtype=bool)
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for w in range(self.n_procs):
            sl = self._slots(w)
            o, r, d, i, *rest = self._recv(w)
            obs[sl], rewards[sl], dones[sl] = o, r, d
            infos[sl] = i
            self._store(w, *rest)
        return obs, rewards, dones, infos

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        for conn in self._conns:
            try:
                conn.send(("close", None))
            except (BrokenPipeError, ConnectionResetError, EOFError, OSError):
                continue
        for conn, proc in zip(self._conns, self._procs, strict=True):
            try:
                if conn.poll(5.0):
                    conn.recv()
            except (BrokenPipeError, ConnectionResetError, EOFError, OSError):
                pass
            proc.join(timeout=5.0)
            if proc.is_alive():
                proc.terminate()
                proc.join(timeout=1.0)
            conn.close()
        self._template.close()

    def _route(self, indices: VecEnvIndices) -> list[tuple[int, int]]:
        """(worker, worker-local slot) for every global slot of ``indices``."""
        out = []
        for j in self._get_indices(indices):
            w = int(self._worker_of[j // self.n_agents])
            out.append((w, j - self._blocks[w][0] * self.n_agents))
        return out

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        if attr_name == "render_mode" or not hasattr(self, "_conns"):
            # Asked by VecEnv.__init__ before the workers exist; the same for every copy.
            return [getattr(self.template_env, attr_name) for _ in self._get_indices(indices)]
        out = []
        for w, local in self._route(indices):
            self._send(w, "get_attr", (attr_name, [local]))
            out.extend(self._recv(w))
        return out

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for w, local in self._route(indices):
            self._send(w, "set_attr", (attr_name, value, [local]))
            self._recv(w)

    def _call(
        self, method_name: str, args: Sequence[Any], kwargs: dict[str, Any], indices: VecEnvIndices
    ) -> list[Any]:
        out = []
        for w, local in self._route(indices):
            self._send(w, "env_method", (method_name, tuple(args), kwargs, [local]))
            out.extend(self._recv(w))
        return out

    def get_images(self) -> Sequence[np.ndarray | None]:
        images: list[np.ndarray | None] = []
        for w in range(self.n_procs):
            self._send(w, "render", None)
            images.extend(self._recv(w))
        return images

    def __del__(self) -> None:
        if not getattr(self, "_closed", True):
            self.close()


class GymAsParallel:
    """A single-agent Gymnasium env (``ssl_env/PassSelect-v3``) seen as a one-agent parallel env.

    The agent id is ``agent_id`` (default ``"carrier"``). Observations, rewards and infos pass
    through unchanged; a Dict observation keeps its ``action_mask``. If the env exposes
    ``action_masks()`` and its observations are flat, the mask is put into the info as
    ``"action_mask"`` (where :func:`agents.base.action_mask_of` finds it).
    """

    metadata: dict[str, Any] = {"name": "gym_as_parallel"}  # noqa: RUF012

    def __init__(self, env: Any, agent_id: str = "carrier") -> None:
        self.env = env
        self.agent_id = agent_id
        self.possible_agents = [agent_id]
        self.agents: list[str] = []
        self.render_mode = getattr(env, "render_mode", None)

    @property
    def unwrapped(self) -> Any:
        return self.env.unwrapped

    def observation_space(self, agent: str) -> Any:
        return self.env.observation_space

    def action_space(self, agent: str) -> Any:
        return self.env.action_space

    def _info(self, info: dict[str, Any]) -> dict[str, Any]:
        info = dict(info)
        masks = getattr(self.env, "action_masks", None)
        if "action_mask" not in info and callable(masks):
            info["action_mask"] = np.asarray(masks(), dtype=bool)
        return info

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
        obs, info = self.env.reset(seed=seed, options=options)
        self.agents = [self.agent_id]
        return {self.agent_id: obs}, {self.agent_id: self._info(info)}

    def step(self, actions: dict[str, Any]) -> tuple[Any, Any, Any, Any, Any]:
        a = self.agent_id
        obs, reward, terminated, truncated, info = self.env.step(actions[a])
        if terminated or truncated:
            self.agents = []
        return (
            {a: obs},
            {a: float(reward)},
            {a: bool(terminated)},
            {a: bool(truncated)},
            {a: self._info(info)},
        )

    def render(self) -> Any:
        return self.env.render()

    def close(self) -> None:
        self.env.close()

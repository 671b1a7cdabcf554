"""The AEC (agent-by-agent) view of the parallel env: ``ssl_env.env(...)``.

PettingZoo's ``parallel_to_aec`` collects one action per agent and hands them to the parallel
env's ``step`` after the last agent, so a malformed action surfaced only then, blamed on whichever
agent the parallel env validated first, and stayed stored (every later step re-raised). Here each
action is validated by the ``step`` that receives it (:func:`ssl_env.actions.validate_action`,
``ValueError`` naming that agent; the env stays as it was, so the agent can try again), and a
non-``None`` action for an agent that is already done raises :class:`DoneAgentActionError`
instead of pettingzoo's bare ``AssertionError``. Everything else is pettingzoo's wrapper
(tested against pettingzoo 1.24.3 and the current release).
"""

from __future__ import annotations

from typing import Any, ClassVar

from pettingzoo.utils.conversions import parallel_to_aec_wrapper  # type: ignore[import-untyped]
from pettingzoo.utils.wrappers import OrderEnforcingWrapper  # type: ignore[import-untyped]

from ssl_env.actions import validate_action
from ssl_env.env import SslParallelEnv


class DoneAgentActionError(ValueError):
    """A non-``None`` action was given for an agent that is already terminated or truncated
    (PettingZoo's AEC API: a done agent is stepped once more with ``None``)."""


class _ParallelToAec(parallel_to_aec_wrapper):  # type: ignore[misc]
    """``parallel_to_aec_wrapper`` that validates each action when it arrives."""

    metadata: ClassVar[dict[str, Any]] = dict(SslParallelEnv.metadata)

    def __init__(self, parallel_env: SslParallelEnv) -> None:
        super().__init__(parallel_env)
        # the wrapper copies metadata onto the instance; keep the class's (same content)
        self.__dict__.pop("metadata", None)
        self._n_actions = int(parallel_env.config.n_actions)

    def step(self, action: Any) -> None:
        """Validate ``action`` for ``agent_selection`` now, then pettingzoo's step."""
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            if action is not None:
                raise DoneAgentActionError(
                    f"agent {agent!r} is done (terminated or truncated): step it with None, "
                    f"got {action!r}"
                )
        else:
            action = validate_action(action, self._n_actions, agent)
        super().step(action)


class SslAecEnv(OrderEnforcingWrapper):  # type: ignore[misc]
    """The AEC env returned by :func:`ssl_env.env` (pettingzoo's order enforcing on top of the
    validating converter)."""

    metadata: ClassVar[dict[str, Any]] = dict(SslParallelEnv.metadata)

    def __init__(self, parallel_env: SslParallelEnv) -> None:
        super().__init__(_ParallelToAec(parallel_env))


__all__ = ["DoneAgentActionError", "SslAecEnv"]

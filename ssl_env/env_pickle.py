"""Pickling and deep copies of :class:`~ssl_env.env.SslParallelEnv` (a mixin, kept apart so
that the env module stays small).

Pickling (subprocess vector envs, branching episodes): a pickled or deep-copied env continues
bit-identically to the original for the same actions. Everything else is copied as is (rng,
episode state, tracker, previous pipeline output, yellow's team); the simulator carries its
pymunk solver state along (``Simulation.__getstate__``). The renderer is dropped, and the pass
pipeline travels as its config's plain data because the selection phase table holds mapping
proxies, which do not pickle; the pipeline keeps no state of its own, so rebuilding it loses
nothing.
"""

from __future__ import annotations

import copy
from typing import Any, Self


class PicklableEnv:
    """``__getstate__`` / ``__setstate__`` / ``__deepcopy__`` of the env (module docstring);
    the class using it has ``_renderer`` and ``_pipeline`` attributes."""

    _renderer: Any
    _pipeline: Any

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_renderer"] = None
        state["_pipeline"] = self._pipeline.config.to_dict()
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        from heuristics.pipeline import PassPipeline, PipelineConfig

        state = dict(state)
        state["_pipeline"] = PassPipeline(PipelineConfig.from_dict(state["_pipeline"]))
        self.__dict__.update(state)

    def __deepcopy__(self, memo: dict[int, Any]) -> Self:
        clone = copy.copy(self)
        memo[id(self)] = clone
        for key, value in self.__dict__.items():
            if key == "_renderer":
                value = None
            elif key != "_pipeline":  # stateless and immutable: shared
                value = copy.deepcopy(value, memo)
            setattr(clone, key, value)
        return clone


__all__ = ["PicklableEnv"]

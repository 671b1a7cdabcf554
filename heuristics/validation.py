"""One check for the numeric fields of the frozen configuration dataclasses.

Every configuration (``heuristics`` and ``ssl_env`` alike) validates its numbers in
``__post_init__`` with :func:`check_numbers`, so a bad value fails early with the same kind of
message everywhere: ``"<Class>.<field> must be <rule>, got <value>"``.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Iterable
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Rule", "check_numbers", "finite_array"]

Rule = Literal["finite", ">= 0", "> 0", "int >= 0", "int > 0"]

_WORDS: dict[str, str] = {
    "finite": "a finite number",
    ">= 0": "finite and >= 0",
    "> 0": "positive and finite",
    "int >= 0": "an int >= 0",
    "int > 0": "an int > 0",
}


def _ok(value: Any, rule: Rule) -> bool:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    if rule.startswith("int") and not isinstance(value, numbers.Integral):
        return False
    x = float(value)
    if not math.isfinite(x):
        return False
    if rule in (">= 0", "int >= 0"):
        return x >= 0
    if rule in ("> 0", "int > 0"):
        return x > 0
    return True


def check_numbers(
    config: Any,
    rule: Rule = "finite",
    names: Iterable[str] | None = None,
    *,
    exclude: Iterable[str] = (),
) -> None:
    """Raise ``ValueError`` for the first field of ``config`` that breaks ``rule``.

    Args:
        config: a dataclass instance (its class name prefixes the message).
        rule: ``"finite"`` (a real, finite number; ``bool`` is not a number), ``">= 0"``,
            ``"> 0"``, ``"int >= 0"`` or ``"int > 0"``.
        names: the fields to check; default: every dataclass field.
        exclude: fields left out (checked elsewhere or not numbers).
    """
    if rule not in _WORDS:
        raise ValueError(f"check_numbers: rule must be one of {sorted(_WORDS)}, got {rule!r}")
    if names is None:
        names = [f.name for f in dataclasses.fields(config)]
    skip = set(exclude)
    for name in names:
        if name in skip:
            continue
        value = getattr(config, name)
        if not _ok(value, rule):
            raise ValueError(
                f"{type(config).__name__}.{name} must be {_WORDS[rule]}, got {value!r}"
            )


def finite_array(value: ArrayLike, name: str, copy: bool = False) -> NDArray[np.float64]:
    """``value`` as a float64 array, or ``ValueError`` naming ``name`` if it is not numeric or
    holds NaN/inf. ``copy``: always a new array (else a view where numpy allows one)."""
    try:
        arr = np.array(value, dtype=np.float64) if copy else np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a real number or array, got {value!r}") from exc
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN/inf), got {value!r}")
    return arr

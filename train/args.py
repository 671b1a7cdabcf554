"""Command-line arguments from a frozen dataclass whose field docstrings are the ``--help``.

Each script declares its arguments once, as a dataclass with defaults, and documents each field
with a string literal right below it (the convention CleanRL uses with ``tyro``)::

    @dataclass(frozen=True)
    class Args:
        timesteps: int = 10_000
        \"\"\"total environment steps to train for\"\"\"

        def validate(self) -> None:
            if self.timesteps < 1:
                raise ValueError("--timesteps must be >= 1")

:func:`parse_args` builds the parser from the fields (``int``, ``float``, ``str``, ``bool``,
``Path``, ``Literal[...]``, ``X | None`` and ``tuple[X, ...]``), parses ``argv``, constructs the
dataclass and calls its ``validate()``; a ``ValueError`` there becomes a usage error (exit code 2)
*before* the script does any work. Field names map to ``--kebab-case`` flags; booleans get
``--flag/--no-flag``.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import itertools
import textwrap
import types
import typing
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypeVar

__all__ = ["field_docs", "make_parser", "parse_args"]

T = TypeVar("T")


def field_docs(cls: type) -> dict[str, str]:
    """Map field name → the string literal that follows its annotated assignment in ``cls``."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        if not dataclasses.is_dataclass(klass):
            continue
        try:
            source = textwrap.dedent(inspect.getsource(klass))
        except (OSError, TypeError):
            continue
        body = ast.parse(source).body[0]
        if not isinstance(body, ast.ClassDef):
            continue
        stmts = body.body
        for stmt, nxt in itertools.pairwise(stmts):
            if (
                isinstance(stmt, ast.AnnAssign)
                and isinstance(stmt.target, ast.Name)
                and isinstance(nxt, ast.Expr)
                and isinstance(nxt.value, ast.Constant)
                and isinstance(nxt.value.value, str)
            ):
                docs[stmt.target.id] = " ".join(nxt.value.value.split())
    return docs


def _unwrap_optional(tp: Any) -> tuple[Any, bool]:
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if len(args) == 1 and len(typing.get_args(tp)) == 2:
            return args[0], True
        raise TypeError(f"unsupported union type {tp!r}")
    return tp, False


def _converter(tp: Any) -> tuple[Any, dict[str, Any]]:
    """(argparse ``type``, extra kwargs such as ``choices``) for a scalar annotation."""
    if typing.get_origin(tp) is typing.Literal:
        choices = typing.get_args(tp)
        return type(choices[0]), {"choices": choices}
    if tp in (int, float, str, Path):
        return tp, {}
    raise TypeError(f"unsupported argument type {tp!r}")


def make_parser(cls: type, prog: str | None = None, description: str | None = None) -> Any:
    """An ``argparse.ArgumentParser`` with one option per field of the dataclass ``cls``."""
    if not dataclasses.is_dataclass(cls):
        raise TypeError(f"{cls!r} is not a dataclass")
    hints = typing.get_type_hints(cls)
    docs = field_docs(cls)
    parser = argparse.ArgumentParser(
        prog=prog,
        description=description if description is not None else (cls.__doc__ or "").strip(),
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    for f in dataclasses.fields(cls):
        flag = "--" + f.name.replace("_", "-")
        help_text = docs.get(f.name, "")
        tp, optional = _unwrap_optional(hints[f.name])
        has_default = f.default is not dataclasses.MISSING or (
            f.default_factory is not dataclasses.MISSING
        )
        default = (
            f.default
            if f.default is not dataclasses.MISSING
            else (f.default_factory() if f.default_factory is not dataclasses.MISSING else None)
        )
        kwargs: dict[str, Any] = {"help": help_text, "dest": f.name}
        if not has_default:
            kwargs["required"] = True
        else:
            kwargs["default"] = default
        if tp is bool:
            kwargs["action"] = argparse.BooleanOptionalAction
            parser.add_argument(flag, **kwargs)
            continue
        if typing.get_origin(tp) is tuple:
            inner = typing.get_args(tp)
            if len(inner) != 2 or inner[1] is not Ellipsis:
                raise TypeError(f"field {f.name}: only tuple[X, ...] is supported, got {tp!r}")
            conv, extra = _converter(inner[0])
            kwargs.update(extra, type=conv, nargs="+")
            parser.add_argument(flag, **kwargs)
            continue
        conv, extra = _converter(tp)
        kwargs.update(extra, type=conv)
        if optional:
            kwargs["metavar"] = f.name.upper()
        parser.add_argument(flag, **kwargs)
    return parser


def parse_args(
    cls: type[T],
    argv: Sequence[str] | None = None,
    prog: str | None = None,
    description: str | None = None,
) -> T:
    """Parse ``argv`` into a validated ``cls`` instance; bad values exit with a usage error."""
    parser = make_parser(cls, prog=prog, description=description)
    namespace = parser.parse_args(list(argv) if argv is not None else None)
    values = vars(namespace)
    hints = typing.get_type_hints(cls)
    for name, value in values.items():
        tp, _ = _unwrap_optional(hints[name])
        if typing.get_origin(tp) is tuple and isinstance(value, list):
            values[name] = tuple(value)
    try:
        args = cls(**values)
        validate = getattr(args, "validate", None)
        if callable(validate):
            validate()
    except ValueError as exc:
        parser.error(str(exc))
    return args

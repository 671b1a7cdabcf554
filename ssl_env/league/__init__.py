"""The league's protocols: vision, referee and log files (needs the ``ssl`` extra: protobuf).

* :mod:`ssl_env.league.proto`: the project's own ``.proto`` files, wire-compatible with the
  league's (same field numbers, types and names; package ``ssl_pass.league`` so they do not clash
  with a team's own copies in one process), and their generated Python code (checked in,
  generator pinned: see :mod:`ssl_env.league.proto.generate`).
* :mod:`ssl_env.league.log`: streaming reader and writer of the league's log files.
* :mod:`ssl_env.league.vision`: vision + referee → :class:`~heuristics.world.WorldState`
  (Kalman filters in :mod:`ssl_env.league.filter`, referee mapping in
  :mod:`ssl_env.league.referee`, geometry in :mod:`ssl_env.league.geometry`).
* :mod:`ssl_env.league.recorder`: env episode → league log.
* :mod:`ssl_env.league.synthetic`: generated game logs for tests and benchmarks.

Command lines: ``python -m ssl_env.replay`` and ``python -m ssl_env.live``.
"""

from __future__ import annotations

from ssl_env.league.log import (
    LogFormatError,
    LogHeaderError,
    LogReader,
    LogRecord,
    LogWriter,
    MessageType,
)
from ssl_env.league.vision import AdapterConfig, FilterConfig, VisionAdapter

__all__ = [
    "AdapterConfig",
    "FilterConfig",
    "LogFormatError",
    "LogHeaderError",
    "LogReader",
    "LogRecord",
    "LogWriter",
    "MessageType",
    "VisionAdapter",
]

"""The league's log file format: a streaming reader and a writer.

Format (big-endian throughout, optionally gzip-compressed): the 12 ASCII bytes ``SSL_LOG_FILE``
and an int32 format version (1), then records until the end of the file, each an int64 receive
timestamp [ns, Unix], an int32 message type (:class:`MessageType`), an int32 size and ``size``
bytes of one serialised message.

The reader streams (one record in memory at a time, so a 1 GB log is fine), detects gzip by its
magic bytes (not by the file name), raises :class:`LogHeaderError` for a file that is not such a
log, and reports instead of raising what a recorded game may contain: a truncated last record
(dropped, never read as data) and a record with an impossible size (the rest of the file is
unreadable: reading stops there). Unknown message types are yielded like any other record; the
consumer decides (the vision adapter skips them and counts them).
"""

from __future__ import annotations

import enum
import gzip
import struct
import zlib
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import BinaryIO, Self

HEADER = b"SSL_LOG_FILE"
FORMAT_VERSION = 1
_VERSION = struct.Struct(">i")
_RECORD = struct.Struct(">qii")
_GZIP_MAGIC = b"\x1f\x8b"
MAX_RECORD_SIZE = 64 * 1024 * 1024
"""Largest message size [bytes] accepted in a record; larger means a corrupt record (one UDP
datagram carries one message, so real messages are below 64 KiB)."""


class MessageType(enum.IntEnum):
    """Record message types of the league's log format."""

    BLANK = 0
    UNKNOWN = 1
    SSL_VISION_2010 = 2
    SSL_REFBOX_2013 = 3
    SSL_VISION_2014 = 4
    SSL_VISION_TRACKER_2020 = 5
    INDEX_2021 = 6


VISION_TYPES = frozenset({MessageType.SSL_VISION_2010, MessageType.SSL_VISION_2014})
"""Types read as ``SSL_WrapperPacket``."""
REFEREE_TYPES = frozenset({MessageType.SSL_REFBOX_2013})
"""Types read as ``Referee``."""


class LogFormatError(ValueError):
    """The file is not a league log (bad header or unsupported format version)."""


class LogHeaderError(LogFormatError):
    """The first 16 bytes are not ``SSL_LOG_FILE`` and format version 1."""


@dataclass(frozen=True)
class LogRecord:
    """One record: ``timestamp_ns`` [ns, Unix], ``message_type`` (an int: unknown types are kept
    as read), ``payload`` (the serialised message)."""

    timestamp_ns: int
    message_type: int
    payload: bytes

    @property
    def timestamp(self) -> float:
        """The receive timestamp [s, Unix]."""
        return self.timestamp_ns * 1e-9


def _open_binary(path: Path) -> tuple[BinaryIO, BinaryIO]:
    """(the stream to read records from, the raw file under it: its position is progress)."""
    raw = path.open("rb")
    magic = raw.read(2)
    raw.seek(0)
    if magic == _GZIP_MAGIC:
        return gzip.GzipFile(fileobj=raw, mode="rb"), raw  # type: ignore[return-value]
    return raw, raw


class _ClosedOnExit:
    """A context manager that closes its file on exit (the reader and the writer)."""

    def close(self) -> None:
        raise NotImplementedError

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


class LogReader(_ClosedOnExit):
    """Iterate the records of a league log, streaming.

    Args:
        path: ``.log`` or ``.log.gz`` (gzip is recognised by content).

    Use as an iterable (``for record in LogReader(path)``) or a context manager. After the
    iteration, :attr:`issues` counts what was dropped: ``"truncated_record"`` (a last record cut
    short), ``"corrupt_record"`` (a negative or impossibly large size; reading stopped) and
    ``"truncated_gzip"`` / ``"corrupt_gzip"`` (the compressed stream ended early / is damaged);
    :attr:`records` counts the records read. Raises :class:`LogHeaderError` when iteration
    starts on a file that is not a log.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(f"log file {self.path} does not exist")
        self.issues: Counter[str] = Counter()
        self.records = 0
        self._file: BinaryIO | None = None
        self._raw: BinaryIO | None = None
        self.size = self.path.stat().st_size
        """Size of the file on disk [bytes] (compressed, for a gzip log)."""

    @property
    def position(self) -> int:
        """Bytes of the file on disk consumed so far (for a progress bar against :attr:`size`)."""
        if self._raw is None or self._raw.closed:
            return self.size
        return self._raw.tell()

    def close(self) -> None:
        """Close the file (iteration closes it at its end as well)."""
        if self._file is not None:
            self._file.close()
            self._file = None
        if self._raw is not None:
            self._raw.close()
            self._raw = None

    def __iter__(self) -> Iterator[LogRecord]:
        self.close()
        f, self._raw = _open_binary(self.path)
        self._file = f
        try:
            self._check_header(f)
            while True:
                try:
                    head = f.read(_RECORD.size)
                    if not head:
                        return
                    if len(head) < _RECORD.size:
                        self.issues["truncated_record"] += 1
                        return
                    timestamp, kind, size = _RECORD.unpack(head)
                    if size < 0 or size > MAX_RECORD_SIZE:
                        self.issues["corrupt_record"] += 1
                        return
                    payload = f.read(size)
                except EOFError:
                    # gzip stream cut mid-member: the record being read is lost
                    self.issues["truncated_gzip"] += 1
                    return
                except (gzip.BadGzipFile, zlib.error):
                    self.issues["corrupt_gzip"] += 1
                    return
                if len(payload) < size:
                    self.issues["truncated_record"] += 1
                    return
                self.records += 1
                yield LogRecord(timestamp, kind, payload)
        finally:
            self.close()

    def _check_header(self, f: BinaryIO) -> None:
        try:
            head = f.read(len(HEADER) + _VERSION.size)
        except (EOFError, OSError, zlib.error) as exc:
            raise LogHeaderError(f"{self.path}: unreadable header ({exc})") from exc
        if len(head) < len(HEADER) + _VERSION.size or head[: len(HEADER)] != HEADER:
            raise LogHeaderError(
                f"{self.path} is not a league log: it must start with b'SSL_LOG_FILE' and an "
                f"int32 format version, got {head[:16]!r}"
            )
        (version,) = _VERSION.unpack(head[len(HEADER) :])
        if version != FORMAT_VERSION:
            raise LogHeaderError(
                f"{self.path}: unsupported log format version {version}; accepted: {FORMAT_VERSION}"
            )


class LogWriter(_ClosedOnExit):
    """Write a league log (gzip when the name ends in ``.gz``).

    Args:
        path: output file; its parent directory must exist.

    Use as a context manager; :meth:`write` appends one record.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if not self.path.parent.is_dir():
            raise FileNotFoundError(f"directory {self.path.parent} does not exist")
        # mtime=0: the same records give the same bytes (reproducible logs)
        self._file: BinaryIO = (
            gzip.GzipFile(self.path, "wb", mtime=0)  # type: ignore[assignment]
            if self.path.name.endswith(".gz")
            else self.path.open("wb")
        )
        self._file.write(HEADER + _VERSION.pack(FORMAT_VERSION))
        self.records = 0

    def write(self, timestamp_ns: int, message_type: int, payload: bytes) -> None:
        """Append one record (``timestamp_ns`` [ns, Unix], a :class:`MessageType` or int)."""
        if not isinstance(payload, bytes | bytearray):
            raise ValueError(f"payload must be bytes, got {type(payload).__name__}")
        self._file.write(_RECORD.pack(int(timestamp_ns), int(message_type), len(payload)))
        self._file.write(payload)
        self.records += 1

    def close(self) -> None:
        """Flush and close the file."""
        self._file.close()


__all__ = [
    "FORMAT_VERSION",
    "HEADER",
    "MAX_RECORD_SIZE",
    "REFEREE_TYPES",
    "VISION_TYPES",
    "LogFormatError",
    "LogHeaderError",
    "LogReader",
    "LogRecord",
    "LogWriter",
    "MessageType",
]

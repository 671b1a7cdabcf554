"""The league log format: header, records, gzip, streaming, truncation (issue 17 §1)."""

from __future__ import annotations

import gzip
import struct
from pathlib import Path

import pytest

pytest.importorskip("google.protobuf")

from ssl_env.league.log import (
    LogHeaderError,
    LogReader,
    LogWriter,
    MessageType,
)


def hand_log(records: list[tuple[int, int, bytes]]) -> bytes:
    """A log built byte by byte from the spec page (big-endian)."""
    out = b"SSL_LOG_FILE" + struct.pack(">i", 1)
    for stamp, kind, payload in records:
        out += struct.pack(">q", stamp) + struct.pack(">i", kind) + struct.pack(">i", len(payload))
        out += payload
    return out


RECORDS = [
    (1_767_225_600_000_000_000, 4, b"\x01\x02"),
    (1_767_225_600_016_000_000, 3, b""),
    (-5, 99, b"abc"),
]


@pytest.mark.parametrize("name", ["game.log", "game.log.gz"])
def test_writer_writes_the_spec_bytes_and_reader_reads_them(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    with LogWriter(path) as w:
        for rec in RECORDS:
            w.write(*rec)
    raw = path.read_bytes()
    if name.endswith(".gz"):
        assert raw[:2] == b"\x1f\x8b"
        raw = gzip.decompress(raw)
    assert raw == hand_log(RECORDS)
    reader = LogReader(path)
    got = [(r.timestamp_ns, r.message_type, r.payload) for r in reader]
    assert got == RECORDS
    assert reader.records == 3 and not reader.issues


def test_gzip_is_recognised_by_content_not_name(tmp_path: Path) -> None:
    path = tmp_path / "plain_name.log"
    path.write_bytes(gzip.compress(hand_log(RECORDS[:1])))
    assert [r.payload for r in LogReader(path)] == [b"\x01\x02"]


@pytest.mark.parametrize(
    "head",
    [b"SSL_LOG_FILX\x00\x00\x00\x01", b"SSL_LOG_FILE\x00\x00\x00\x02", b"SSL_LOG", b""],
    ids=["magic", "version", "short", "empty"],
)
def test_wrong_header_is_a_named_error(tmp_path: Path, head: bytes) -> None:
    path = tmp_path / "bad.log"
    path.write_bytes(head + b"\x00" * 3)
    with pytest.raises(LogHeaderError, match=r"bad\.log"):
        list(LogReader(path))


def test_missing_file_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="does not exist"):
        LogReader(tmp_path / "nope.log")


@pytest.mark.parametrize("cut", [1, 5, 15, 16, 17])
def test_truncated_last_record_is_reported_and_dropped(tmp_path: Path, cut: int) -> None:
    data = hand_log([(1, 4, b"first"), (2, 4, b"second-record")])
    path = tmp_path / "cut.log"
    path.write_bytes(data[:-cut])
    reader = LogReader(path)
    assert [r.payload for r in reader] == [b"first"]
    assert reader.issues == {"truncated_record": 1}


def test_truncated_gzip_is_reported(tmp_path: Path) -> None:
    data = gzip.compress(hand_log([(i, 4, bytes(200)) for i in range(50)]))
    path = tmp_path / "cut.log.gz"
    path.write_bytes(data[: len(data) // 2])
    reader = LogReader(path)
    records = list(reader)
    assert len(records) < 50
    assert sum(reader.issues.values()) == 1
    assert set(reader.issues) <= {"truncated_gzip", "truncated_record"}


def test_impossible_size_stops_reading(tmp_path: Path) -> None:
    data = hand_log([(1, 4, b"ok")]) + struct.pack(">qii", 2, 4, -7) + b"junk"
    path = tmp_path / "corrupt.log"
    path.write_bytes(data)
    reader = LogReader(path)
    assert [r.payload for r in reader] == [b"ok"]
    assert reader.issues == {"corrupt_record": 1}


def test_reader_streams(tmp_path: Path) -> None:
    """Records come one at a time while the file position advances (no full read)."""
    path = tmp_path / "big.log"
    with LogWriter(path) as w:
        for i in range(2000):
            w.write(i, MessageType.SSL_VISION_2014, bytes(500))
    reader = LogReader(path)
    it = iter(reader)
    next(it)
    assert reader.position < reader.size / 10
    assert sum(1 for _ in it) == 1999
    assert reader.position == reader.size


def test_message_type_numbers_match_the_spec() -> None:
    assert [m.value for m in MessageType] == [0, 1, 2, 3, 4, 5, 6]
    assert MessageType.SSL_VISION_2014 == 4 and MessageType.SSL_REFBOX_2013 == 3


def test_import_ssl_env_needs_no_protobuf() -> None:
    """The league code is imported on use only: users without the ssl extra keep ssl_env."""
    import subprocess
    import sys

    code = (
        "import sys, ssl_env, ssl_env.render, ssl_env.replay, ssl_env.live; "
        "print(any(m.startswith('google.protobuf') for m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"

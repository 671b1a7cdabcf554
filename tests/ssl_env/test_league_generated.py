"""The checked-in generated code is what the pinned generator makes of the .proto files."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("grpc_tools", reason="the pinned generator (dev extra: grpcio-tools)")

from ssl_env.league.proto import generate


def test_generated_code_is_up_to_date(tmp_path: Path) -> None:
    generate.generate(tmp_path)
    fresh = tmp_path / "ssl_env" / "league" / "proto"
    names = sorted(p.name for p in fresh.iterdir())
    assert len(names) == 2 * len(generate.PROTOS)
    for name in names:
        checked_in = generate.PROTO_DIR / name
        assert checked_in.read_text() == (fresh / name).read_text(), (
            f"{name} is stale: run python -m ssl_env.league.proto.generate"
        )


def test_generator_pin_matches_pyproject() -> None:
    text = (generate.ROOT / "pyproject.toml").read_text()
    assert f'"{generate.GENERATOR}"' in text
    code = (generate.PROTO_DIR / "ssl_vision_wrapper_pb2.py").read_text()
    assert "Protobuf Python Version: 7.35.1" in code
    assert '"protobuf>=7.35.1,<8"' in text

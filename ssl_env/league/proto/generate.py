"""Regenerate the checked-in Python code of the ``.proto`` files beside this module.

Run from the repository root: ``python -m ssl_env.league.proto.generate`` (needs the pinned
generator of the ``dev`` extra, ``grpcio-tools==1.86.0``, which bundles protoc 35.1 and emits
code for the protobuf runtime 7.35.1 or newer, below 8). ``--check DIR`` writes into ``DIR``
instead, for the test that the checked-in code is up to date.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

PROTO_DIR = Path(__file__).resolve().parent
ROOT = PROTO_DIR.parents[2]
PROTOS = (
    "ssl_vision_detection.proto",
    "ssl_vision_geometry.proto",
    "ssl_vision_wrapper.proto",
    "ssl_gc_referee_message.proto",
)
GENERATOR = "grpcio-tools==1.86.0"


def generate(out_dir: Path) -> None:
    """Compile the protos into ``out_dir`` (mirrors the package path ``ssl_env/league/proto``)."""
    try:
        from grpc_tools import protoc
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise SystemExit(f"the generator is not installed: pip install {GENERATOR}") from exc
    out_dir.mkdir(parents=True, exist_ok=True)
    rel = PROTO_DIR.relative_to(ROOT)
    args = [
        "protoc",
        f"-I{ROOT}",
        f"--python_out={out_dir}",
        f"--pyi_out={out_dir}",
        *(str(rel / name) for name in PROTOS),
    ]
    code = protoc.main(args)
    if code != 0:
        raise SystemExit(f"protoc failed with exit code {code}")


def main(argv: Sequence[str] | None = None) -> None:
    """CLI: regenerate in place, or into ``--check DIR``."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--check", type=Path, default=None, help="write into this directory")
    args = parser.parse_args(argv)
    generate(args.check if args.check is not None else ROOT)


if __name__ == "__main__":
    main(sys.argv[1:])

"""The pass pipeline beside a team's own AI: ``python -m ssl_env.live --team blue``.

Listens to the vision stream (``SSL_WrapperPacket``, default multicast 224.5.23.2:10006;
simulators often send on port 10020) and the game controller (``Referee``, default
224.5.23.1:10003), builds our team's world per detection frame
(:class:`~ssl_env.league.vision.VisionAdapter`), runs the pass pipeline and prints one JSON line
per frame, ``{"time", "frame", "game_state", "selected": {...} | null}`` (the fields of
``passes.csv`` of :mod:`ssl_env.replay`: robot ids, source and target in our attacking frame
[m], kick, speed, ratings); ``--publish HOST:PORT`` also sends each line as one UDP datagram.

A multicast address (224.0.0.0/4) is joined on ``--interface`` (default any); any other
address is bound as a unicast socket (e.g. 127.0.0.1 for tests and local simulators). The loop
stops after ``--max-frames`` worlds, after ``--idle-timeout`` seconds without a vision packet, or
on Ctrl-C.
"""

from __future__ import annotations

import argparse
import ipaddress
import json
import select
import socket
import struct
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from heuristics.pipeline import PassPipeline
from ssl_env.replay import fallback_field, pass_row

Address = tuple[str, int]
DEFAULT_VISION: Address = ("224.5.23.2", 10006)
DEFAULT_REFEREE: Address = ("224.5.23.1", 10003)
_BUFFER = 65536


def parse_address(text: str) -> Address:
    """``"HOST:PORT"`` → ``(host, port)``; ``ValueError`` naming the accepted form."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 <= int(port) <= 65535:
        raise ValueError(f"address must be HOST:PORT (e.g. 224.5.23.2:10006), got {text!r}")
    return host, int(port)


def open_socket(address: Address, interface: str = "0.0.0.0") -> socket.socket:
    """A non-blocking UDP socket receiving on ``address`` (joined if multicast)."""
    host, port = address
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    if ipaddress.ip_address(host).is_multicast:
        sock.bind(("", port))
        membership = struct.pack("4s4s", socket.inet_aton(host), socket.inet_aton(interface))
        sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, membership)
    else:
        sock.bind((host, port))
    sock.setblocking(False)
    return sock


@dataclass
class LiveResult:
    """What :func:`run_live` did: worlds built, messages sent, bad input counts."""

    worlds: int
    messages: int
    issues: dict[str, int]
    stopped_by: str


def run_live(
    vision: socket.socket,
    referee: socket.socket | None,
    *,
    team: str = "blue",
    side: str = "auto",
    field: str = "div_a",
    publish: Address | None = None,
    max_frames: int | None = None,
    idle_timeout: float = 5.0,
    seed: int = 0,
    on_message: Callable[[dict[str, Any]], None] | None = None,
) -> LiveResult:
    """Serve until ``max_frames`` worlds, ``idle_timeout`` [s] without vision, or Ctrl-C.

    Args:
        vision / referee: bound sockets (:func:`open_socket`); ``referee`` may be ``None``.
        team, side, field: as for :class:`~ssl_env.league.vision.AdapterConfig` (``field`` a
            name: ``div_a``, ``div_b`` or a scenario).
        publish: send each JSON message there as a UDP datagram.
        max_frames: stop after this many worlds (``None``: no limit).
        idle_timeout: stop after this long without a vision packet [s].
        seed: seed of the pipeline's generator.
        on_message: called with each message (default: print it as a JSON line).
    """
    from ssl_env.league.vision import AdapterConfig, VisionAdapter

    if idle_timeout <= 0:
        raise ValueError(f"idle_timeout must be > 0 s, got {idle_timeout!r}")
    adapter = VisionAdapter(AdapterConfig(team=team, side=side, field=fallback_field(field)))
    pipeline = PassPipeline()
    rng = np.random.default_rng(seed)
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM) if publish is not None else None
    emit = on_message or (lambda msg: print(json.dumps(msg), flush=True))
    sockets = [s for s in (vision, referee) if s is not None]
    worlds = messages = 0
    last_vision = time.monotonic()
    stopped_by = "max_frames"
    previous = None
    previous_ids: tuple[Any, Any] | None = None
    try:
        while max_frames is None or worlds < max_frames:
            ready, _, _ = select.select(sockets, [], [], 0.05)
            if not ready and time.monotonic() - last_vision > idle_timeout:
                stopped_by = "idle_timeout"
                break
            for sock in ready:
                while True:
                    try:
                        data = sock.recv(_BUFFER)
                    except BlockingIOError:
                        break
                    if sock is referee:
                        adapter.feed_referee(data)
                        continue
                    last_vision = time.monotonic()
                    if not adapter.feed_vision(data):
                        continue
                    world = adapter.world()
                    if world is None:
                        continue
                    ids = (adapter.our_ids.copy(), adapter.their_ids.copy())
                    same = previous_ids is not None and all(
                        np.array_equal(a, b) for a, b in zip(ids, previous_ids, strict=True)
                    )
                    out = pipeline.run(world, previous=previous if same else None, rng=rng)
                    previous, previous_ids = out, ids
                    msg = {
                        "time": world.time,
                        "frame": adapter.counts["detection_frames"] - 1,
                        "game_state": world.game_state.value,
                        "selected": None
                        if out.selected is None
                        else pass_row(world, out, out.selected, worlds, ids[0]),
                    }
                    worlds += 1
                    emit(msg)
                    if sender is not None and publish is not None:
                        sender.sendto(json.dumps(msg).encode(), publish)
                    messages += 1
                    if max_frames is not None and worlds >= max_frames:
                        break
    except KeyboardInterrupt:
        stopped_by = "interrupt"
    finally:
        if sender is not None:
            sender.close()
    return LiveResult(worlds, messages, dict(adapter.issues), stopped_by)


def main(argv: Sequence[str] | None = None) -> None:
    """CLI entry point."""
    parser = argparse.ArgumentParser(prog="python -m ssl_env.live", description=__doc__)
    parser.add_argument("--vision", default="224.5.23.2:10006", help="vision HOST:PORT")
    parser.add_argument("--referee", default="224.5.23.1:10003", help="referee HOST:PORT")
    parser.add_argument("--no-referee", action="store_true", help="do not listen to a referee")
    parser.add_argument("--team", choices=("blue", "yellow"), required=True, help="our colour")
    parser.add_argument("--side", choices=("auto", "negative", "positive"), default="auto")
    parser.add_argument("--field", default="div_a", help="field until a geometry arrives")
    parser.add_argument("--interface", default="0.0.0.0", help="interface for multicast")
    parser.add_argument("--publish", default=None, help="send JSON messages to HOST:PORT")
    parser.add_argument("--max-frames", type=int, default=None, help="stop after N worlds")
    parser.add_argument("--idle-timeout", type=float, default=5.0, help="stop after S s idle")
    parser.add_argument("--quiet", action="store_true", help="do not print the messages")
    args = parser.parse_args(argv)
    try:
        vision = open_socket(parse_address(args.vision), args.interface)
        referee = (
            None if args.no_referee else open_socket(parse_address(args.referee), args.interface)
        )
        publish = None if args.publish is None else parse_address(args.publish)
        result = run_live(
            vision,
            referee,
            team=args.team,
            side=args.side,
            field=args.field,
            publish=publish,
            max_frames=args.max_frames,
            idle_timeout=args.idle_timeout,
            on_message=(lambda msg: None) if args.quiet else None,
        )
    except (ValueError, OSError) as exc:
        raise SystemExit(f"error: {exc}") from exc
    print(
        f"stopped ({result.stopped_by}) after {result.worlds} worlds; bad input: "
        f"{result.issues or 'none'}",
        file=sys.stderr,
    )


if __name__ == "__main__":
    main()

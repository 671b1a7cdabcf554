"""Simulator → league log → vision adapter gives back the simulator (issue 17 §3)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("google.protobuf")

import ssl_env
from heuristics.world import GameState
from ssl_env.league.log import LogReader, MessageType
from ssl_env.league.proto import ssl_vision_wrapper_pb2 as wrap_pb2
from ssl_env.league.vision import AdapterConfig, VisionAdapter
from ssl_env.render import record_log


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    env = ssl_env.parallel_env("game_6v6")
    truth: list[tuple[float, Any, Any, Any, GameState]] = []

    def grab(sim: Any, referee: Any) -> None:
        truth.append(
            (
                sim.time,
                sim.robot_pos("blue").copy(),
                sim.robot_pos("yellow").copy(),
                sim.ball_pos.copy(),
                referee.game_state("blue"),
            )
        )

    env.frame_listeners.append(grab)
    path = tmp_path_factory.mktemp("roundtrip") / "episode.log.gz"
    rec = record_log(env, None, path, seed=3, max_steps=8)
    env.frame_listeners.remove(grab)
    return {"rec": rec, "truth": truth, "field": env.field, "path": path}


def replay_worlds(path: Path, **config: Any) -> tuple[list[Any], VisionAdapter]:
    adapter = VisionAdapter(AdapterConfig(**config))
    worlds = []
    for record in LogReader(path):
        if adapter.feed(record):
            worlds.append(adapter.world())
    return worlds, adapter


def test_log_has_60_hz_vision_geometry_every_second_and_referee(recorded: dict[str, Any]) -> None:
    rec = recorded["rec"]
    assert rec.frames == len(recorded["truth"]) > 300
    stamps: dict[str, list[int]] = {"detection": [], "geometry": [], "referee": []}
    for r in LogReader(rec.path):
        if r.message_type == MessageType.SSL_REFBOX_2013:
            stamps["referee"].append(r.timestamp_ns)
            continue
        assert r.message_type == MessageType.SSL_VISION_2014
        p = wrap_pb2.SSL_WrapperPacket.FromString(r.payload)
        stamps["detection" if p.HasField("detection") else "geometry"].append(r.timestamp_ns)
    det = np.diff(stamps["detection"]) * 1e-9
    assert np.allclose(det, 1 / 60, atol=1e-6)
    assert np.allclose(np.diff(stamps["geometry"]) * 1e-9, 1.0, atol=1e-6)
    assert len(stamps["geometry"]) == math.ceil(rec.frames / 60)
    assert len(stamps["referee"]) >= rec.frames / 6


def test_positions_come_back_within_the_filter_error(recorded: dict[str, Any]) -> None:
    worlds, adapter = replay_worlds(recorded["path"], team="blue")
    truth = recorded["truth"]
    assert len(worlds) == len(truth)
    assert adapter.geometry_received and not adapter.issues
    robot_err = np.concatenate(
        [np.abs(w.our_pos - t[1]).ravel() for w, t in zip(worlds, truth, strict=True)]
        + [np.abs(w.their_pos - t[2]).ravel() for w, t in zip(worlds, truth, strict=True)]
    )
    ball_err = np.array(
        [np.hypot(*(w.ball_pos - t[3])) for w, t in zip(worlds, truth, strict=True)]
    )
    # measured on commit of this test: robots max 3.1 mm; ball median < 0.01 mm, 99 % 9 mm,
    # max 2.4 cm (the frames right after a kick, while the filter's velocity catches up)
    assert np.max(robot_err) < 0.01
    assert np.median(ball_err) < 0.001
    assert np.percentile(ball_err, 99) < 0.02
    assert np.max(ball_err) < 0.05
    f = adapter.field
    assert (f.length, f.width, f.penalty_area_depth) == pytest.approx(
        (recorded["field"].length, recorded["field"].width, recorded["field"].penalty_area_depth)
    )


def test_same_game_states(recorded: dict[str, Any]) -> None:
    """With the log's commands alone (no ball-moved release) the states are the env's, frame by
    frame; with the league's 0.05 m rule the adapter may only release a restart earlier (the env
    also waits for the executing team's touch)."""
    truth = recorded["truth"]
    strict, _ = replay_worlds(recorded["path"], team="blue", release_distance=math.inf)
    assert [w.game_state for w in strict] == [t[4] for t in truth]
    assert len({t[4] for t in truth}) >= 2  # the episode has restarts, not only RUNNING
    league, _ = replay_worlds(recorded["path"], team="blue")
    for w, t in zip(league, truth, strict=True):
        if w.game_state is not t[4]:
            assert t[4].is_standard_situation and w.game_state is GameState.RUNNING
    yellow, _ = replay_worlds(recorded["path"], team="yellow", release_distance=math.inf)
    assert [w.game_state for w in yellow] == [t[4].mirrored() for t in truth]
    # yellow defends +x: its world is the mirrored one
    assert yellow[-1].our_pos == pytest.approx(-truth[-1][2], abs=0.01)


def test_same_seed_same_bytes(tmp_path: Path) -> None:
    paths = []
    for name in ("a.log", "b.log"):
        env = ssl_env.parallel_env("pass_3v2")
        record_log(env, None, tmp_path / name, seed=11, max_steps=3)
        paths.append(tmp_path / name)
    assert paths[0].read_bytes() == paths[1].read_bytes()

"""``python -m ssl_env.replay`` and ``python -m ssl_env.live`` on logs the tests write."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("google.protobuf")

from ssl_env.league.log import LogReader, MessageType
from ssl_env.league.synthetic import Faults, write_synthetic_log
from ssl_env.live import open_socket, parse_address, run_live
from ssl_env.replay import ReplayConfig, replay

ROOT = Path(__file__).resolve().parents[2]
FAULTS = Faults(
    malformed_packets=3,
    unknown_types=2,
    out_of_order_frames=4,
    duplicate_robots=5,
    robots_without_orientation=2,
    ball_missing_seconds=1.5,
    no_geometry=True,
    truncated_end=True,
)


@pytest.fixture(scope="module")
def faulty_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("replay") / "faulty.log"
    write_synthetic_log(path, 6.0, seed=2, n_per_team=6, faults=FAULTS)
    return path


def test_every_bad_input_is_counted_in_the_summary(faulty_log: Path, tmp_path: Path) -> None:
    result = replay(
        faulty_log, ReplayConfig(field="div_b", pictures=False, progress=False), tmp_path
    )
    bad = json.loads((tmp_path / "summary.json").read_text())["bad_input"]
    assert bad["malformed_packet"] == 3
    assert bad["unknown_message_type"] == 2
    assert bad["out_of_order_frame"] == 4
    assert bad["duplicate_robot"] == 5
    assert bad["robot_without_orientation"] == 2 * 12  # two frames of twelve robots
    assert bad["ball_interpolated"] + bad["ball_missing"] == 90  # 1.5 s at 60 Hz
    assert bad["truncated_record"] == 1
    assert bad["geometry_missing"] == result.worlds
    summary = result.summary()
    assert summary["geometry"] == "missing: used div_b"
    assert summary["field"]["length"] == pytest.approx(9.0)
    assert result.worlds == result.frames == 360
    assert result.pipeline_runs == 360


def test_outputs_and_rate(faulty_log: Path, tmp_path: Path) -> None:
    result = replay(
        faulty_log,
        ReplayConfig(field="div_b", rate=10.0, view_at=(2.0,), progress=False),
        tmp_path,
    )
    assert 55 <= result.pipeline_runs <= 61  # 6 s at 10 Hz
    rows = json.loads((tmp_path / "passes.json").read_text())
    assert len(rows) == result.selected > 0
    csv_lines = (tmp_path / "passes.csv").read_text().splitlines()
    assert len(csv_lines) == len(rows) + 1
    header = csv_lines[0].split(",")
    assert {"shooter_id", "receiver_id", "interception", "goal_kick", "phase"} <= set(header)
    for row in rows:
        assert 0 <= row["interception"] <= 1.5 and row["shooter_id"] in range(6)
    assert (tmp_path / "view_2s.png").stat().st_size > 10_000
    assert (tmp_path / "targets_heatmap.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "tracked_passes.json").read_text()) == result.tracked


def test_yellow_team_with_geometry(tmp_path: Path) -> None:
    log = tmp_path / "game.log.gz"
    write_synthetic_log(log, 2.0, seed=4, n_per_team=4)
    result = replay(log, ReplayConfig(team="yellow", pictures=False, progress=False))
    assert result.field_source == "geometry" and not result.issues
    assert result.worlds == 120


def test_cli_smoke(faulty_log: Path, tmp_path: Path) -> None:
    out = tmp_path / "cli"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "ssl_env.replay",
            str(faulty_log),
            "--team",
            "blue",
            "--out",
            str(out),
            "--field",
            "div_b",
            "--max-frames",
            "30",
            "--view-at",
            "0.2",
            "--no-progress",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=600,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert "30 worlds" in proc.stdout
    assert (out / "view_0.2s.png").exists() and (out / "summary.json").exists()
    bad = subprocess.run(
        [
            sys.executable,
            "-m",
            "ssl_env.replay",
            str(out / "summary.json"),
            "--team",
            "blue",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=600,
        check=False,
    )
    assert bad.returncode != 0 and "not a league log" in bad.stderr


def test_live_over_loopback(tmp_path: Path) -> None:
    log = tmp_path / "live.log"
    write_synthetic_log(log, 1.0, seed=5, n_per_team=4)
    vision = open_socket(("127.0.0.1", 0))
    referee = open_socket(("127.0.0.1", 0))
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(("127.0.0.1", 0))
    listener.settimeout(5.0)
    targets = {
        MessageType.SSL_VISION_2014: vision.getsockname(),
        MessageType.SSL_REFBOX_2013: referee.getsockname(),
    }

    def send() -> None:
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for r in LogReader(log):
            out.sendto(r.payload, targets[MessageType(r.message_type)])
            time.sleep(0.002)
        out.close()

    messages: list[dict[str, Any]] = []
    sender = threading.Thread(target=send, daemon=True)
    sender.start()
    result = run_live(
        vision,
        referee,
        team="blue",
        publish=listener.getsockname(),
        max_frames=20,
        idle_timeout=10.0,
        on_message=messages.append,
    )
    sender.join(timeout=30)
    vision.close()
    referee.close()
    assert result.worlds == 20 and result.stopped_by == "max_frames"
    published = json.loads(listener.recv(65536))
    listener.close()
    assert published == json.loads(json.dumps(messages[0]))
    assert {"time", "frame", "game_state", "selected"} <= set(messages[0])


def test_live_stops_when_idle() -> None:
    vision = open_socket(("127.0.0.1", 0))
    result = run_live(vision, None, idle_timeout=0.2, on_message=lambda m: None)
    vision.close()
    assert result.stopped_by == "idle_timeout" and result.worlds == 0


def test_address_parsing() -> None:
    assert parse_address("224.5.23.2:10006") == ("224.5.23.2", 10006)
    for bad in ("224.5.23.2", ":10006", "host:port", "h:99999"):
        with pytest.raises(ValueError, match="HOST:PORT"):
            parse_address(bad)


def test_tracker_statistics_on_a_recorded_env_episode(tmp_path: Path) -> None:
    """An env episode with passes, recorded and replayed: the tracker sees them (seed 2 of
    pass_3v2 played four tracked passes when this test was written)."""
    import ssl_env
    from ssl_env.render import record_log

    log = tmp_path / "episode.log"
    record_log(ssl_env.parallel_env("pass_3v2"), None, log, seed=2, max_steps=7)
    result = replay(log, ReplayConfig(field="pass_3v2", pictures=False, progress=False), tmp_path)
    assert len(result.tracked) >= 1
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["tracked_passes"] == len(result.tracked)
    assert sum(summary["tracked_outcomes"].values()) == len(result.tracked)
    for t in result.tracked:
        assert t["shooter_id"] in range(3) and t["receiver_id"] in range(3)

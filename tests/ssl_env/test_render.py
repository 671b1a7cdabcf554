"""Rendering: rgb_array frames, the human window (headless), GIF export."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import numpy as np
import pytest

import ssl_env
from ssl_env.render import FRAME_WIDTH, record_episode, score_colour, write_video


def _env(render_mode: str | None = "rgb_array") -> ssl_env.SslParallelEnv:
    return ssl_env.parallel_env("pass_3v2", render_mode=render_mode, max_episode_time=2.0)


def test_rgb_array_frame_shape_and_content() -> None:
    env = _env()
    env.reset(seed=0)
    frame = env.render()
    assert frame is not None
    rect = env.field.rect_with_boundary
    height = round((rect.y_max - rect.y_min) * FRAME_WIDTH / (rect.x_max - rect.x_min))
    assert frame.shape == (height, FRAME_WIDTH, 3) and frame.dtype == np.uint8
    colours = {tuple(c) for c in frame.reshape(-1, 3)[::97]}
    assert len(colours) > 5  # field, lines, robots, ball: not a blank picture
    # the blue robot pixel at robot 0's centre-back (behind the id text) is blue-ish
    sim = env._sim
    assert sim is not None
    pos, ori = sim.robot_pos("blue")[0], sim.robot_orientation("blue")[0]
    back = pos - 0.06 * np.array([np.cos(ori), np.sin(ori)])
    px = round((back[0] - rect.x_min) * FRAME_WIDTH / (rect.x_max - rect.x_min))
    py = round((rect.y_max - back[1]) * FRAME_WIDTH / (rect.x_max - rect.x_min))
    r, g, b = frame[py, px].astype(int)
    assert b > r and b > g, f"expected a blue robot pixel, got {(r, g, b)}"
    env.close()


def test_render_changes_as_the_game_moves() -> None:
    env = _env()
    _, infos = env.reset(seed=1)
    first = env.render()
    env.step({a: infos[a]["heuristic_action"] for a in env.agents})
    assert first is not None and not np.array_equal(first, env.render())


def test_no_render_mode_renders_nothing_and_human_works_headless() -> None:
    env = _env(None)
    env.reset(seed=0)
    assert env.render() is None
    human = _env("human")
    human.reset(seed=0)  # draws into the (dummy) window
    assert human.render() is None
    human.close()


def test_score_colours_go_from_red_to_green() -> None:
    red, mid, green = score_colour(0.0), score_colour(0.5), score_colour(1.0)
    assert red[0] > red[1] and green[1] > green[0]
    assert mid[0] > 150 and mid[1] > 150
    assert score_colour(2.0) == green and score_colour(-1.0) == red


def test_gif_writer_round_trips(tmp_path: Path) -> None:
    import imageio.v3 as iio

    frames = [np.full((20, 30, 3), v, dtype=np.uint8) for v in (0, 120, 250)]
    path = write_video(frames, tmp_path / "clip.gif", fps=10)
    back = iio.imread(path, index=None)
    assert back.shape[0] == 3 and back.shape[1:3] == (20, 30)
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        write_video(frames, tmp_path / "clip.avi")
    with pytest.raises(ValueError, match="at least one frame"):
        write_video([], tmp_path / "empty.gif")


def test_mp4_writer_round_trips_and_keeps_the_picture(tmp_path: Path) -> None:
    import imageio_ffmpeg

    # Odd sizes: the writer pads to 16-pixel blocks instead of rescaling the picture.
    frames = [np.full((21, 31, 3), v, dtype=np.uint8) for v in (0, 120, 250, 60)]
    frames[1][5:10, 5:10] = (255, 0, 0)
    path = write_video(frames, tmp_path / "clip.mp4", fps=10)
    # Decoded with the packaged ffmpeg binary (imageio's reader leaks its pipes at exit).
    decode = ["-v", "error", "-i", str(path), "-f", "rawvideo", "-pix_fmt", "rgb24", "pipe:1"]
    raw = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), *decode],
        check=True,
        capture_output=True,
    ).stdout
    back = np.frombuffer(raw, np.uint8).reshape(-1, 32, 32, 3)
    assert back.shape == (4, 32, 32, 3)
    # Lossy codec: flat grey levels survive within a few per cent; the red square stays red.
    assert np.allclose(back[:, 17, 25, 0], [0, 120, 250, 60], atol=12)
    assert back[1, 7, 7, 0] > 180 and back[1, 7, 7, 1] < 80


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_record_episode_writes_a_video(tmp_path: Path, suffix: str) -> None:
    env = _env()
    path = record_episode(env, None, tmp_path / f"episode{suffix}", seed=3, max_steps=4, every=6)
    assert path.exists() and path.stat().st_size > 1000
    with pytest.raises(ValueError, match="rgb_array"):
        record_episode(_env(None), None, tmp_path / "x.gif")

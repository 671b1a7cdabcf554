"""Drawing the env with pygame: ``rgb_array`` frames and a ``human`` window; GIF / MP4 export.

What a frame shows: the field with lines, penalty areas and goals; robots as circles cut flat at
the dribbler (orientation) with their id, blue ours and yellow theirs, the ball carrier ringed;
the ball in orange with its height shown as a larger, lighter disc above a shadow on the ground
(chips); the pipeline's candidate targets as dots coloured by INTERCEPTION score (red 0 → green
1); the phase selector's pass as a white line from the ball, the ongoing pass as a dashed one.

pygame (and imageio for files) are imported here only, on first use, so ``import ssl_env``
stays free of them. Set ``SDL_VIDEODRIVER=dummy`` for headless ``rgb_array`` rendering.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from heuristics.geometry import BALL_RADIUS, CENTER_TO_DRIBBLER, ROBOT_RADIUS, Field

if TYPE_CHECKING:
    from ssl_env.accounting import OngoingPass
    from ssl_env.decision import Decision
    from ssl_env.physics import Simulation

Frame = NDArray[np.uint8]

_GREEN = (24, 110, 48)
_LINE = (235, 235, 235)
_BLUE = (40, 90, 230)
_YELLOW = (240, 210, 40)
_BALL = (255, 140, 0)
_WALL = (60, 60, 60)

FRAME_WIDTH = 800
"""Width of a rendered frame [px]; the height follows the field's aspect ratio."""


def score_colour(score: float) -> tuple[int, int, int]:
    """Red (0) → yellow (0.5) → green (1) for a score in [0, 1] (clipped)."""
    s = float(np.clip(score, 0.0, 1.0))
    if s < 0.5:
        return 230, int(60 + 340 * s), 40
    return int(230 - 400 * (s - 0.5)), 230, 40


class Renderer:
    """Draws :meth:`ssl_env.env.SslParallelEnv.snapshot` dicts.

    Args:
        field: the field geometry (sets the scale: the walls fill ``width`` pixels).
        human: open a window and show each frame.
        width: frame width [px].
    """

    def __init__(self, field: Field, human: bool = False, width: int = FRAME_WIDTH) -> None:
        if not human:
            os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        import pygame

        self._pg = pygame
        pygame.init()
        self.field = field
        rect = field.rect_with_boundary
        self.scale = width / (rect.x_max - rect.x_min)
        self.size = (width, round((rect.y_max - rect.y_min) * self.scale))
        self.human = human
        self._window = pygame.display.set_mode(self.size) if human else None
        self._surface = pygame.Surface(self.size)
        self._font = pygame.font.Font(None, max(12, round(0.22 * self.scale)))
        self._clock = pygame.time.Clock()

    def _px(self, xy: Sequence[float] | NDArray[np.float64]) -> tuple[int, int]:
        rect = self.field.rect_with_boundary
        return (
            round((float(xy[0]) - rect.x_min) * self.scale),
            round((rect.y_max - float(xy[1])) * self.scale),
        )

    def _len(self, metres: float) -> int:
        return max(1, round(metres * self.scale))

    def draw(self, snap: dict[str, Any]) -> Frame:
        """Draw one snapshot; returns the frame as (H, W, 3) uint8."""
        pg = self._pg
        surf = self._surface
        surf.fill(_GREEN)
        self._draw_field()
        for pos, score in zip(snap["candidates"], snap["candidate_scores"], strict=True):
            pg.draw.circle(surf, score_colour(float(score)), self._px(pos), self._len(0.04))
        ball = np.asarray(snap["ball"], dtype=np.float64)
        if snap["selected_target"] is not None:
            pg.draw.line(
                surf, (255, 255, 255), self._px(ball), self._px(snap["selected_target"]), 2
            )
            pg.draw.circle(
                surf, (255, 255, 255), self._px(snap["selected_target"]), self._len(0.07), 2
            )
        if snap["ongoing_pass"] is not None:
            self._dashed(ball, np.asarray(snap["ongoing_pass"]), (200, 200, 255))
        for team, colour in (("blue", _BLUE), ("yellow", _YELLOW)):
            pos = snap[f"{team}_pos"]
            ori = snap[f"{team}_orientation"]
            for i in range(pos.shape[0]):
                ring = team == "blue" and snap["carrier"] == i
                self._robot(pos[i], float(ori[i]), colour, str(i), ring)
        self._ball(ball)
        label = f"{snap['scenario']}  t={snap['time']:.2f} s"
        surf.blit(self._font.render(label, True, _LINE), (6, 4))
        if self._window is not None:
            self._window.blit(surf, (0, 0))
            pg.event.pump()
            pg.display.flip()
            self._clock.tick(30)
        frame: Frame = np.ascontiguousarray(
            pg.surfarray.array3d(surf).transpose(1, 0, 2), dtype=np.uint8
        )
        return frame

    def _draw_field(self) -> None:
        pg, surf, f = self._pg, self._surface, self.field
        hl, hw = f.half_length, f.half_width
        w = 2
        pg.draw.rect(surf, _WALL, pg.Rect(0, 0, *self.size), self._len(0.03))
        corners = [(-hl, hw), (hl, hw), (hl, -hw), (-hl, -hw)]
        pg.draw.lines(surf, _LINE, True, [self._px(c) for c in corners], w)
        pg.draw.line(surf, _LINE, self._px((0, hw)), self._px((0, -hw)), w)
        pg.draw.circle(surf, _LINE, self._px((0, 0)), self._len(f.center_circle_radius), w)
        for sign in (-1.0, 1.0):
            x0, x1 = sign * hl, sign * (hl - f.penalty_area_depth)
            pw = f.penalty_area_width / 2
            pts = [(x0, pw), (x1, pw), (x1, -pw), (x0, -pw)]
            pg.draw.lines(surf, _LINE, False, [self._px(p) for p in pts], w)
            gw, gd = f.goal_width / 2, f.goal_depth
            goal = [(x0, gw), (x0 + sign * gd, gw), (x0 + sign * gd, -gw), (x0, -gw)]
            pg.draw.lines(surf, (20, 20, 20), False, [self._px(p) for p in goal], w + 1)

    def _robot(
        self,
        pos: NDArray[np.float64],
        ori: float,
        colour: tuple[int, int, int],
        label: str,
        ring: bool,
    ) -> None:
        pg, surf = self._pg, self._surface
        # The circle cut flat at the dribbler: the arc behind the chord ends, closed by the chord.
        cut = float(np.arccos(CENTER_TO_DRIBBLER / ROBOT_RADIUS))
        angles = np.linspace(cut, 2 * np.pi - cut, 24) + ori
        pts = pos + ROBOT_RADIUS * np.column_stack([np.cos(angles), np.sin(angles)])
        pg.draw.polygon(surf, colour, [self._px(p) for p in pts])
        pg.draw.polygon(surf, (15, 15, 15), [self._px(p) for p in pts], 1)
        if ring:
            pg.draw.circle(surf, (255, 255, 255), self._px(pos), self._len(ROBOT_RADIUS + 0.03), 2)
        text = self._font.render(label, True, (0, 0, 0))
        centre = self._px(pos)
        surf.blit(text, (centre[0] - text.get_width() // 2, centre[1] - text.get_height() // 2))

    def _ball(self, ball: NDArray[np.float64]) -> None:
        pg, surf = self._pg, self._surface
        ground = self._px(ball[:2])
        z = float(ball[2]) if ball.shape[0] > 2 else 0.0
        if z > 0.005:
            pg.draw.circle(surf, (10, 60, 20), ground, self._len(BALL_RADIUS))  # shadow
            lifted = (ground[0], ground[1] - self._len(z * 0.5))
            radius = self._len(BALL_RADIUS * (1.0 + 1.5 * z))
            pg.draw.circle(surf, (255, 190, 90), lifted, radius)
            pg.draw.circle(surf, _BALL, lifted, radius, 1)
        else:
            pg.draw.circle(surf, _BALL, ground, self._len(BALL_RADIUS + 0.005))

    def _dashed(
        self, a: NDArray[np.float64], b: NDArray[np.float64], colour: tuple[int, int, int]
    ) -> None:
        a2, b2 = a[:2], b[:2]
        length = float(np.hypot(*(b2 - a2)))
        n = max(2, int(length / 0.1))
        ts = np.linspace(0.0, 1.0, n)
        for t0, t1 in zip(ts[::2], ts[1::2], strict=False):
            self._pg.draw.line(
                self._surface,
                colour,
                self._px(a2 + t0 * (b2 - a2)),
                self._px(a2 + t1 * (b2 - a2)),
                2,
            )

    def close(self) -> None:
        """Close the window (if any)."""
        if self._window is not None:
            self._pg.display.quit()
            self._window = None


MACRO_BLOCK = 16
"""H.264 encodes 16 x 16 pixel blocks; MP4 frames are padded to a multiple of it."""


def _pad_to_macro_blocks(frames: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """(T, H, W, 3) frames padded at the bottom/right edge (edge pixels repeated) to multiples of
    :data:`MACRO_BLOCK`, so the encoder neither rescales (blurring the field lines) nor warns."""
    _, h, w, _ = frames.shape
    pad_h, pad_w = -h % MACRO_BLOCK, -w % MACRO_BLOCK
    if pad_h == 0 and pad_w == 0:
        return frames
    return np.pad(frames, ((0, 0), (0, pad_h), (0, pad_w), (0, 0)), mode="edge")


def write_video(frames: Sequence[Frame], path: str | Path, fps: float = 30.0) -> Path:
    """Write frames (each (H, W, 3) uint8) to ``path``: ``.gif`` (pillow) or ``.mp4``
    (H.264 through the ``imageio-ffmpeg`` package of the ``render`` extra; frames are padded to
    multiples of 16 pixels). Returns the path."""
    path = Path(path)
    if not frames:
        raise ValueError("write_video needs at least one frame")
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"video path must end in .gif or .mp4, got {str(path)!r}")
    import imageio.v3 as iio

    if suffix == ".gif":
        iio.imwrite(path, np.stack(frames), duration=1000.0 / fps, loop=0)
        return path
    try:
        import imageio_ffmpeg
    except ImportError as exc:
        raise ValueError(
            f"writing {suffix} needs the imageio-ffmpeg package ({exc}); write a .gif instead"
        ) from exc
    video = _pad_to_macro_blocks(np.stack(frames))
    # The encoder process is driven directly so that its pipes are closed deterministically.
    writer = imageio_ffmpeg.write_frames(
        str(path),
        (video.shape[2], video.shape[1]),
        fps=fps,
        codec="libx264",
        macro_block_size=MACRO_BLOCK,
    )
    writer.send(None)
    try:
        for frame in video:
            writer.send(np.ascontiguousarray(frame))
    finally:
        writer.close()
    return path


def play_episode(
    env: Any,
    policy: Callable[[str, Any, dict[str, Any]], int] | None,
    *,
    seed: int | None = None,
    max_steps: int = 200,
) -> int:
    """Reset a parallel env with ``seed`` and play up to ``max_steps`` decision steps (until
    no agent is left) with ``policy`` ``(agent, observation, info) -> action`` (``None``: each
    agent's ``heuristic_action``); returns the number of steps played."""
    observations, infos = env.reset(seed=seed)
    steps = 0
    for _ in range(max_steps):
        if not env.agents:
            break
        actions = {
            a: (
                infos[a]["heuristic_action"]
                if policy is None
                else policy(a, observations[a], infos[a])
            )
            for a in env.agents
        }
        observations, _, _, _, infos = env.step(actions)
        steps += 1
    return steps


def record_episode(
    env: Any,
    policy: Callable[[str, Any, dict[str, Any]], int] | None,
    path: str | Path,
    *,
    seed: int | None = None,
    max_steps: int = 200,
    every: int = 2,
    fps: float = 30.0,
) -> Path:
    """Play one episode of a parallel env made with ``render_mode="rgb_array"`` and write it.

    Args:
        env: an :class:`~ssl_env.env.SslParallelEnv` with ``render_mode="rgb_array"``.
        policy: ``(agent, observation, info) -> action``; ``None`` plays ``heuristic_action``.
        path: ``.gif`` or ``.mp4`` output.
        seed: reset seed.
        max_steps: decision steps at most.
        every: keep every ``every``-th physics frame (2 → 30 fps of the 60 Hz simulation).
        fps: playback rate.
    """
    if env.render_mode != "rgb_array":
        raise ValueError("record_episode needs an env made with render_mode='rgb_array'")
    frames: list[Frame] = []
    env.start_recording(every)
    play_episode(env, policy, seed=seed, max_steps=max_steps)
    frames = env.stop_recording()
    return write_video(frames, path, fps=fps)


def record_log(
    env: Any,
    policy: Callable[[str, Any, dict[str, Any]], int] | None,
    path: str | Path,
    **options: Any,
) -> Any:
    """Play one episode and write it as a league log (vision at 60 Hz, geometry every second,
    referee messages): :func:`ssl_env.league.recorder.record_log`, which has the options.
    Needs the ``ssl`` extra (protobuf), imported here only on use."""
    from ssl_env.league.recorder import record_log as _record_log

    return _record_log(env, policy, path, **options)


def snapshot_of(
    sim: Simulation,
    decision: Decision | None,
    ongoing: OngoingPass | None,
    elapsed: float,
    scenario: str,
) -> dict[str, Any]:
    """What the renderer draws: positions, orientations, ball height (3,) [m], the pipeline's
    candidate targets (c, 2) [m] with their INTERCEPTION scores (c,), the selected target, the
    ongoing pass's target, the episode time ``elapsed`` [s] and the scenario name."""
    from ssl_env.actions import INTERCEPTION_COLUMN

    candidates = np.zeros((0, 2))
    cand_scores = np.zeros(0)
    selected_target = None
    if decision is not None and len(decision.output.batch):
        out = decision.output
        candidates = out.batch.target
        cand_scores = np.asarray(out.score_array)[:, INTERCEPTION_COLUMN]
        if out.selected is not None:
            selected_target = out.batch.target[out.selected]
    return {
        "ball": sim.ball_pos3.copy(),
        "blue_pos": sim.robot_pos("blue"),
        "blue_orientation": sim.robot_orientation("blue"),
        "yellow_pos": sim.robot_pos("yellow"),
        "yellow_orientation": sim.robot_orientation("yellow"),
        "carrier": None if decision is None else decision.carrier,
        "candidates": candidates,
        "candidate_scores": cand_scores,
        "selected_target": selected_target,
        "ongoing_pass": None if ongoing is None else ongoing.target,
        "time": elapsed,
        "scenario": scenario,
    }


__all__ = [
    "FRAME_WIDTH",
    "Renderer",
    "play_episode",
    "record_episode",
    "record_log",
    "score_colour",
    "snapshot_of",
    "write_video",
]

"""The former (non-incremental) position score of the pass tracker, kept as the reference.

Until the per-kick cache (``heuristics.tracking._PositionFit`` with
``heuristics._tracking_kernels.position_ratio_kernel``) the tracker rebuilt every candidate
plan's ball trajectory each frame and re-scored every sample since the kick. The incremental
tracker must give exactly the same fit scores, hence the same matches and tracked passes.
"""

from __future__ import annotations

import numpy as np

from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.geometry import normalize_angle, relative
from heuristics.passes import Pass
from heuristics.tracking import FloatArray, PassTracker
from heuristics.world import WorldState


def predicted_xy(passes: list[Pass], age: FloatArray, params: BallParams) -> FloatArray:
    """Ball xy of each plan at the given ages after its kick: (len(passes), len(age), 2)."""
    out = np.empty((len(passes), age.shape[0], 2))
    for i, p in enumerate(passes):
        if p.kick_vel[2] > 0:
            chip = ChipBallTrajectory.from_kick(np.array(p.source), np.array(p.kick_vel), params)
            out[i] = chip.pos_at(age)[..., :2]
        else:
            flat = FlatBallTrajectory.from_kick(
                np.array(p.source), np.array(p.kick_vel[:2]), params
            )
            out[i] = flat.pos_at(age)
    return out


class ReferencePassTracker(PassTracker):
    """:class:`PassTracker` with the former per-frame recomputation of the fit scores."""

    def _fit_scores(self, passes: list[Pass], world: WorldState) -> FloatArray:
        assert self._kick is not None
        c = self.config
        kick_pos = np.array(self._kick.pos)
        obs = np.array(self._samples)
        travelled = world.ball_pos - kick_pos
        if np.hypot(*travelled) > 0.05:
            direction = float(np.arctan2(travelled[1], travelled[0]))
        else:
            direction = float(np.arctan2(self._kick.vel[1], self._kick.vel[0]))
        plan_dir = np.array([np.arctan2(p.kick_vel[1], p.kick_vel[0]) for p in passes])
        angle = np.abs(normalize_angle(plan_dir - direction))
        angle_fit = relative(angle, c.max_kick_angle_change, 0.0)
        age = obs[:, 0] - self._kick.time
        pred = predicted_xy(passes, age, self.ball_params)
        err = np.linalg.norm(pred - obs[None, :, 1:], axis=-1)
        dist = np.linalg.norm(obs[:, 1:] - kick_pos, axis=1)
        tol = c.position_tolerance + c.position_tolerance_per_metre * dist
        pos_fit = 1.0 - relative(np.mean(err / tol, axis=1), 0.0, 1.0)
        fit: FloatArray = np.minimum(angle_fit, pos_fit)
        return fit

"""A constant-velocity Kalman filter per tracked object (robots, ball, robot orientations).

Vision sends positions only; velocities are estimated here. Each object has the state
``(p, v)`` per axis, moving with constant velocity between frames and disturbed by white
acceleration noise of standard deviation ``q`` [m/s² or rad/s²] (the discrete white-noise
acceleration model), observed with measurement noise of standard deviation ``r`` [m or rad].
Over a time step ``dt``::

    predict:  p += v dt                      P = F P Fᵀ + q² [[dt⁴/4, dt³/2], [dt³/2, dt²]]
    update:   S = P₀₀ + r²,  K = (P₀₀, P₀₁) / S,  (p, v) += K (z − p),  P = (I − K H) P

with ``F = [[1, dt], [0, 1]]``, ``H = [1, 0]``. The axes share one 2 × 2 covariance (same noise,
same measurement times), so an object costs three numbers of covariance whatever its dimension;
all objects of a bank are updated with one set of array operations.

Why this filter: it is the smallest one that turns noisy positions at 60 Hz into a velocity
with a known error, and it needs no model of the robots' or the ball's dynamics (a kick is a
large acceleration: :attr:`ConstantVelocityBank.update` re-initialises an object whose
measurement is further than ``gate`` from its prediction, so the ball's velocity catches up with
a kick within a few frames instead of lagging for a second).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._jit import njit

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]


def wrap_angle(angle: FloatArray) -> FloatArray:
    """``angle`` [rad] wrapped to [−π, π)."""
    wrapped: FloatArray = (angle + np.pi) % (2 * np.pi) - np.pi
    return wrapped


class ConstantVelocityBank:
    """Constant-velocity Kalman filters for ``capacity`` objects of dimension ``dim``.

    Args:
        capacity: number of object slots (e.g. 16 robot ids of a team).
        dim: dimension of a position (2 for x, y; 1 for an orientation).
        measurement_noise: ``r``, standard deviation of a measured position [m or rad].
        acceleration_noise: ``q``, standard deviation of the white acceleration [m/s²,
            rad/s²].
        initial_speed_std: standard deviation of the velocity of a new object [m/s, rad/s].
        gate: a measurement further than this from the prediction re-initialises the object
            [m, rad]; ``inf`` never.
        angular: positions are angles: innovations are wrapped to [−π, π) and so are the
            reported positions.

    Attributes (shapes): ``pos (capacity, dim)``, ``vel (capacity, dim)``, ``cov (capacity, 3)``
    = (P₀₀, P₀₁, P₁₁) per axis, ``time (capacity,)`` of the last update [s], ``alive
    (capacity,)``.
    """

    def __init__(
        self,
        capacity: int,
        dim: int,
        measurement_noise: float,
        acceleration_noise: float,
        initial_speed_std: float = 3.0,
        gate: float = float("inf"),
        angular: bool = False,
    ) -> None:
        if capacity < 1 or dim < 1:
            raise ValueError(f"capacity and dim must be >= 1, got {capacity}, {dim}")
        for name, value in (
            ("measurement_noise", measurement_noise),
            ("acceleration_noise", acceleration_noise),
            ("initial_speed_std", initial_speed_std),
            ("gate", gate),
        ):
            if not value > 0:
                raise ValueError(f"{name} must be > 0, got {value!r}")
        self.r2 = float(measurement_noise) ** 2
        self.q2 = float(acceleration_noise) ** 2
        self.v2 = float(initial_speed_std) ** 2
        self.gate = float(gate)
        self.angular = angular
        self.pos = np.zeros((capacity, dim))
        self.vel = np.zeros((capacity, dim))
        self.cov = np.zeros((capacity, 3))
        self.time = np.full(capacity, -np.inf)
        self.alive = np.zeros(capacity, dtype=bool)

    def reset(self) -> None:
        """Forget every object."""
        self.alive[:] = False
        self.time[:] = -np.inf

    def update(self, slots: IntArray, t: float, z: FloatArray) -> int:
        """Fold the measurements ``z (k, dim)`` taken at time ``t`` [s] into ``slots (k,)``
        (distinct slots).

        New objects (and objects whose measurement fails the gate) start at the measurement with
        zero velocity; measurements older than an object's last update are ignored (they arrive
        late from another camera). Returns how many objects were (re-)initialised.
        """
        if slots.size == 0:
            return 0
        return int(
            _update(
                self.pos,
                self.vel,
                self.cov,
                self.time,
                self.alive,
                np.ascontiguousarray(slots, dtype=np.intp),
                float(t),
                np.ascontiguousarray(z, dtype=np.float64),
                self.r2,
                self.q2,
                self.v2,
                self.gate,
                self.angular,
            )
        )

    def predict(self, slots: IntArray, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Positions ``(k, dim)``, velocities ``(k, dim)`` and position standard deviations
        ``(k,)`` of ``slots`` extrapolated to ``t`` [s] (the state is not changed)."""
        k, dim = slots.shape[0], self.pos.shape[1]
        p, v, std = np.empty((k, dim)), np.empty((k, dim)), np.empty(k)
        _predict(
            self.pos,
            self.vel,
            self.cov,
            self.time,
            np.ascontiguousarray(slots, dtype=np.intp),
            float(t),
            self.q2,
            self.angular,
            p,
            v,
            std,
        )
        return p, v, std

    def drop_stale(self, t: float, timeout: float) -> IntArray:
        """Forget objects not updated within ``timeout`` [s] before ``t``; returns their slots."""
        stale = np.flatnonzero(self.alive & (t - self.time > timeout))
        self.alive[stale] = False
        return stale


def _wrap(x: float) -> float:
    """:func:`wrap_angle` for one float, for the kernels."""
    return (x + math.pi) % (2 * math.pi) - math.pi


_wrap_jit = njit(_wrap)


@njit
def _update(
    pos: FloatArray,
    vel: FloatArray,
    cov: FloatArray,
    time: FloatArray,
    alive: BoolArray,
    slots: IntArray,
    t: float,
    z: FloatArray,
    r2: float,
    q2: float,
    v2: float,
    gate: float,
    angular: bool,
) -> int:
    """The predict and update step of the module docstring for each slot, in place."""
    dim = pos.shape[1]
    restarted = 0
    innovation = np.empty(dim)
    for j in range(slots.shape[0]):
        i = slots[j]
        fresh = not alive[i]
        dt = 0.0 if fresh else t - time[i]
        if dt < 0.0:
            continue  # late measurement
        a, b, c = cov[i, 0], cov[i, 1], cov[i, 2]
        dt2 = dt * dt
        qdt2 = q2 * dt2
        a = a + dt * (2.0 * b + dt * c) + qdt2 * dt2 / 4.0
        b = b + dt * (c + qdt2 / 2.0)
        c = c + qdt2
        far = False
        for d in range(dim):
            e = z[j, d] - (pos[i, d] + vel[i, d] * dt)
            if angular:
                e = _wrap_jit(e)
            innovation[d] = e
            if abs(e) > gate:
                far = True
        if fresh or far:
            for d in range(dim):
                pos[i, d] = z[j, d]
                vel[i, d] = 0.0
            cov[i, 0], cov[i, 1], cov[i, 2] = r2, 0.0, v2
            restarted += 1
        else:
            s = a + r2
            k0, k1 = a / s, b / s
            for d in range(dim):
                p = pos[i, d] + vel[i, d] * dt + k0 * innovation[d]
                pos[i, d] = _wrap_jit(p) if angular else p
                vel[i, d] = vel[i, d] + k1 * innovation[d]
            cov[i, 0], cov[i, 1], cov[i, 2] = a * r2 / s, b * r2 / s, c - b * k1
        time[i] = t
        alive[i] = True
    return restarted


@njit
def _predict(
    pos: FloatArray,
    vel: FloatArray,
    cov: FloatArray,
    time: FloatArray,
    slots: IntArray,
    t: float,
    q2: float,
    angular: bool,
    out_p: FloatArray,
    out_v: FloatArray,
    out_std: FloatArray,
) -> None:
    """Extrapolation of each slot to ``t`` into the ``out_*`` arrays."""
    dim = pos.shape[1]
    for j in range(slots.shape[0]):
        i = slots[j]
        dt = max(t - time[i], 0.0)
        for d in range(dim):
            p = pos[i, d] + vel[i, d] * dt
            out_p[j, d] = _wrap_jit(p) if angular else p
            out_v[j, d] = vel[i, d]
        a, b, c = cov[i, 0], cov[i, 1], cov[i, 2]
        dt2 = dt * dt
        out_std[j] = math.sqrt(a + 2.0 * dt * b + dt2 * c + q2 * dt2 * dt2 / 4.0)


__all__ = ["ConstantVelocityBank", "wrap_angle"]

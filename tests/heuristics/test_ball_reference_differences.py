"""Where our ball model knowingly differs from the released one (docs/decisions.md).

The review of issue 13 found one in-flight chip whose ``time_by_dist`` differs from the release
by 0.86 ms. The reason is the reference's snap of rolling-phase times below 1 ms to 0 (spec
§3.3 ``timeByDist``: "0 if < 1e-3"), which :mod:`heuristics.ball` omits on purpose: the ball of
this case reaches 0.5 m 0.86 ms *after* its second touchdown, and the release reports the
touchdown time itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from heuristics.ball import BallParams, ChipBallTrajectory

# code-default chip dampings (spec §2.1), other parameters the project defaults
PARAMS = BallParams(
    chip_damping_xy_first_hop=0.8, chip_damping_xy_other_hops=0.85, chip_damping_z=0.47
)
POS3 = np.array([-1.3852, -3.6682, 0.1412])
VEL3 = np.array([1.596, -0.474, 0.024])
RELEASE_TIME = 0.331635  # what the released model gives for time_by_dist(0.5)


def _by_hand() -> tuple[float, float, float]:
    """(second touchdown time [s], distance left after it [m], rolling speed [m/s]) from the
    spec's hop equations, independent of the library code."""
    g = PARAMS.gravity
    vz_kick = math.sqrt(VEL3[2] ** 2 + 2 * g * POS3[2])
    tau = (vz_kick - VEL3[2]) / g  # time since the current hop's launch
    v_xy = math.hypot(VEL3[0], VEL3[1])
    t1 = 2 * vz_kick / g - tau  # first touchdown
    d1 = v_xy * t1
    # zero spin: the first touchdown damps with the first-hop factor
    v_xy2, vz2 = v_xy * PARAMS.chip_damping_xy_first_hop, vz_kick * PARAMS.chip_damping_z
    assert vz2**2 / (2 * g) > PARAMS.min_hop_height  # a real second hop
    t2 = t1 + 2 * vz2 / g
    d2 = d1 + v_xy2 * 2 * vz2 / g
    vz3 = vz2 * PARAMS.chip_damping_z
    assert vz3**2 / (2 * g) < PARAMS.min_hop_height  # then it rolls
    return t2, 0.5 - d2, v_xy2 * PARAMS.chip_damping_xy_other_hops


def test_in_flight_chip_case_differs_from_the_release_only_by_its_1_ms_snap() -> None:
    t2, left, v_roll = _by_hand()
    # the release's value is the second touchdown: its rolling time (< 1 ms) was snapped to 0
    assert t2 == pytest.approx(RELEASE_TIME, abs=2e-6)
    assert 0.0 < left < 1e-3 * v_roll
    got = float(ChipBallTrajectory.from_state(POS3, VEL3, PARAMS).time_by_dist(0.5))
    # ours: the touchdown plus the real rolling time of the last millimetre
    t_roll = 2 * left / (v_roll + math.sqrt(v_roll**2 + 2 * PARAMS.acc_roll * left))
    assert got == pytest.approx(t2 + t_roll, abs=1e-9)
    assert got - RELEASE_TIME == pytest.approx(0.000859, abs=5e-6)
    # and it is consistent with the forward model: the ball is 0.5 m from its start then
    traj = ChipBallTrajectory.from_state(POS3, VEL3, PARAMS)
    assert float(np.hypot(*(traj.pos_at(got)[:2] - POS3[:2]))) == pytest.approx(0.5, abs=1e-9)

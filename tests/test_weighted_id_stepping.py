"""The weighted-objective inverse dynamics (7.3) as the stepping force controller: single support, the swing row
(5.34), the posture row, the joint-range rows and the fallbacks."""

import numpy as np
import pytest

import humanoid_push_envs  # noqa: F401
from hpe_baselines.wbc.weighted_id import WeightedIDConfig, WeightedInverseDynamics
from humanoid_push_envs.core.errors import ConfigError
from tests.helpers.dynamics import constrained_forward

W = {"COM": (0.1, 0.1, 0.1), "ANG": 1e-3, "HIP": 1.0, "TOR": 1e-4, "COP": 0.0, "SWING": 10.0, "POSTURE": 1e-2}


@pytest.fixture(scope="module")
def robot(thesis72_standing):
    return thesis72_standing


def test_single_support_with_a_swing_foot_is_consistent(robot):
    u, dyn = robot
    wid = WeightedInverseDynamics(dyn, u.desc.torque_limits, WeightedIDConfig(weights=W))
    swing = np.array([0.5, 0.0, 1.0, 0.0, 0.0, 0.0])
    res = wid.solve(np.zeros(3), np.zeros(3), None, np.zeros(3), contacts=[0], swing=(1, swing))
    assert res.ok and not res.relaxed
    np.testing.assert_array_equal(res.F[1], 0.0)  # no wrench on the foot in the air
    qdd, F = constrained_forward(dyn, res.tau, [0])  # DYN and CON hold exactly: the torques give that motion
    np.testing.assert_allclose(F[0], res.F[0], atol=1e-3)
    np.testing.assert_allclose(qdd, res.qdd, atol=1e-5)
    np.testing.assert_allclose(dyn.J_feet[1] @ qdd + dyn.Jdv_feet[1], swing, atol=0.05)  # Eq. (5.34)
    assert np.all(np.abs(res.tau) <= u.desc.torque_limits + 1e-6)
    fz, (mx, my) = res.F[0, 2], res.F[0, 3:5]
    assert fz > 0 and abs(mx / fz) <= 0.05 + 1e-9 and abs(my / fz) <= 0.1 + 1e-9  # COP inside the stance foot


def test_posture_and_joint_range_rows(robot):
    u, dyn = robot
    wid = WeightedInverseDynamics(dyn, u.desc.torque_limits, WeightedIDConfig(weights=dict(W, POSTURE=1.0)))
    names = list(u.joint_names)
    elbow = names.index("l_elbow")
    want = np.zeros(dyn.nj)
    want[elbow] = -3.0
    res = wid.solve(np.zeros(3), np.zeros(3), None, np.zeros(3), posture=want)
    assert res.qdd[6 + elbow] == pytest.approx(-3.0, abs=0.05)
    # the same request with the elbow's range ending at its current angle: q + q̇T + ½q̈T² ≥ q_min forbids it
    lo, hi = np.asarray(u.desc.joint_ranges, float).T.copy()
    lo[elbow] = dyn.q[7 + elbow]
    res = wid.solve(np.zeros(3), np.zeros(3), None, np.zeros(3), posture=want, joint_limits=(lo, hi, 0.05))
    assert res.ok and res.qdd[6 + elbow] >= -1e-6


def test_infeasible_qp_takes_the_documented_fallbacks(robot):
    u, dyn = robot
    # every joint pinned by its range (q̈_j = 0, the feet fixed: the robot must be held still) and torques too
    # small to hold it: infeasible
    limits = np.full(dyn.nj, 1e-3)
    pinned = (dyn.q[7:].copy(), dyn.q[7:].copy(), 0.05)
    wid = WeightedInverseDynamics(dyn, limits, WeightedIDConfig(weights=W))
    res = wid.solve(np.zeros(3), np.zeros(3), None, np.zeros(3), joint_limits=pinned)
    assert res.ok and res.relaxed and np.abs(res.tau).max() > 1.0  # fallback 1: solved without the limits
    wid.relax_torque_limits = False
    again = wid.solve(np.zeros(3), np.zeros(3), None, np.zeros(3), joint_limits=pinned)
    assert not again.ok and again.status != "solved"
    np.testing.assert_array_equal(again.tau, res.tau)  # fallback 2: the last good solution
    fresh = WeightedInverseDynamics(dyn, limits, WeightedIDConfig(weights=W))
    fresh.relax_torque_limits = False
    first = fresh.solve(np.zeros(3), np.zeros(3), None, np.zeros(3), joint_limits=pinned)
    assert not first.ok and np.all(first.tau == 0.0) and np.all(np.isfinite(first.qdd))


def test_bad_contacts_and_weights_are_named(robot):
    u, dyn = robot
    wid = WeightedInverseDynamics(dyn, u.desc.torque_limits)
    with pytest.raises(ConfigError, match="contacts"):
        wid.solve(np.zeros(3), np.zeros(3), None, np.zeros(3), contacts=[2])
    with pytest.raises(ConfigError, match="swing foot 0"):
        wid.solve(np.zeros(3), np.zeros(3), None, np.zeros(3), contacts=[0], swing=(0, np.zeros(6)))
    with pytest.raises(ConfigError, match="SWNG"):
        WeightedIDConfig(weights={"SWNG": 1.0})

"""COM state estimation from the simulated humanoid's sensors (kinematics, IMU, foot F/T)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from hpe_baselines.estimation.compare import compare
from hpe_baselines.estimation.robot import StateEstimator, truth_in_support_frame
from hpe_baselines.pd_hold import JointPDHoldPolicy


def _run(steps, estimator_args=("A2", "S12"), **env_kwargs):
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", **env_kwargs)
    policy = JointPDHoldPolicy.from_env(env)
    obs, info = env.reset(seed=0)
    est = StateEstimator(env, *estimator_args)
    est.reset(obs)
    out = []
    for _ in range(steps):
        obs, _, term, _, info = env.step(policy.predict(obs)[0])
        assert not term
        s = est.update(obs)
        out.append((s, truth_in_support_frame(info)))
    return out


def test_kinematic_com_and_ft_cop_match_the_truth():
    """Eqs. (6.29)-(6.33) on noise-free sensors: the kinematic COM and the F/T COP equal the simulator's."""
    for s, (com, _, cop) in _run(400, push={"enabled": False})[50:]:
        np.testing.assert_allclose(s.measured_com, com, atol=1e-6)
        np.testing.assert_allclose(s.measured_cop, cop, atol=2e-3)  # foot inertia neglected in the F/T COP


def test_velocity_without_joint_velocity_sensing():
    """No joint velocity sensor: F_{12|2} still estimates the COM velocity through pushes to a few cm/s."""
    out = _run(1600, joint_velocity_sensing=False, sensor_noise={"joint_pos": 5e-4, "ft_force": 2.0},
               push={"impulse_range": (6.0, 6.0), "first_time": 1.0, "interval_range": (1.0, 1.0)})
    err = np.array([s.com_vel - v for s, (_, v, _) in out[200:]])
    speed = np.array([v for _, (_, v, _) in out[200:]])
    assert np.sqrt(np.mean(err ** 2)) < 0.03
    assert np.abs(speed).max() > 0.05  # the pushes did move the COM


def test_offset_estimator_finds_a_com_offset_of_the_simulated_robot():
    out = _run(2000, estimator_args=("A1", "S12"), push={"enabled": False},
               model_error={"com_offset": (0.02, 0.0, 0.0)})
    s, (com, _, _) = out[-1]
    assert s.disturbance["dx"][0] == pytest.approx(0.02, abs=0.004)  # y1 = x_true − Δx (Eq. 6.9)
    assert abs(s.com_pos[0] - com[0]) < 0.004
    assert abs(s.measured_com[0] - com[0]) == pytest.approx(0.02, abs=1e-3)


def test_compare_table_ranks_filters_over_finite_differences():
    rows = {r["estimator"]: r for r in compare(seconds=4.0, seed=0)}
    assert not rows["F12|2"]["fell"]
    assert rows["F12|2"]["rms_vel_x"] < 0.1 * rows["finite difference"]["rms_vel_x"]
    assert rows["F12|0"]["rms_pos_x"] == pytest.approx(0.02, abs=0.003)  # the 2 cm offset shows as bias

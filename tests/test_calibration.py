"""Automatic calibration (thesis 7.6) on the simulator with injected sensor offsets."""

from __future__ import annotations

import numpy as np
import pytest

from hpe_baselines.calibration import (
    FootPoseSample,
    calibrate_dynamic_offsets,
    calibrate_joint_offsets,
    dynamic_offset_system,
)
from hpe_baselines.robot_model import RobotModel
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.envs import StandEnv

NAMES = StandEnv().joint_names
LEGS = np.array([i for i, n in enumerate(NAMES) if n[:2] in ("l_", "r_") and
                 n[2:] in ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")])


def _postures(model_error, crouches=(0.0, 0.2, -0.2, 0.1), yaw=0.0, torso=1.0):
    """Hold a few standing postures in pd mode; yield (env, observation) when settled."""
    env = StandEnv(model="thesis72", action_mode="pd", push={"enabled": False}, reset_noise_scale=0.0,
                   model_error=model_error)
    for c in crouches:
        obs, _ = env.reset(seed=0)
        a = np.zeros(21)
        for j in LEGS:
            kind, side = NAMES[j][2:], 1.0 if NAMES[j][0] == "l" else -1.0
            a[j] = {"hip_pitch": -c, "knee": 2 * c, "ankle_pitch": -c, "hip_yaw": yaw * c * side}.get(kind, 0.0)
        a[NAMES.index("torso_pitch")] = torso * c
        for _ in range(1600):
            obs, _, term, _, info = env.step(a)
            assert not term, info.get("termination")
        yield env, obs


def test_kinematic_offsets_recovered_from_known_foot_placements():
    rng = np.random.default_rng(0)
    offsets = np.zeros(21)
    offsets[LEGS] = rng.uniform(-0.03, 0.03, LEGS.size)
    samples, robot = [], None
    for env, obs in _postures({"sensor_offsets": {"joint_pos": offsets}}, (0.0, 0.4, -0.3, 0.2), yaw=0.3, torso=0.0):
        L = env.obs_layout
        rot = [env.data.body(f"{s}_foot").xmat.reshape(3, 3).copy() for s in "lr"]
        delta = env.data.site("r_sole").xpos - env.data.site("l_sole").xpos
        samples.append(FootPoseSample(obs[L["joint_pos"]].astype(float), obs[L["imu_quat"]].astype(float), rot[0],
                                      rot[1], delta))
        robot = robot or RobotModel(env.desc)
    cal = calibrate_joint_offsets(robot, samples, LEGS)
    assert cal.residual_before > 0.02 and cal.residual_after < 1e-6
    assert cal.unobservable.shape[0] == 0
    np.testing.assert_allclose(cal.offsets[LEGS], offsets[LEGS], atol=1e-3)  # 1 mrad
    with pytest.raises(ConfigError, match="at least one sample"):
        calibrate_joint_offsets(robot, [], LEGS)


def _dynamic_samples(model_error):
    out, robot = [], None
    for env, obs in _postures(model_error):
        L = env.obs_layout
        out.append(tuple(obs[L[k]].astype(float) for k in ("joint_pos", "imu_quat", "joint_torque", "ft_l", "ft_r")))
        robot = robot or RobotModel(env.desc)
    return robot, out


def test_dynamic_offsets_ft_forces_and_hose_force():
    """Eqs. (7.20)-(7.22) over 4 held postures: F/T force offsets and the hose force to 0.5 N."""
    ftl, ftr, hose = (8.0, -5.0, 12.0), (-6.0, 4.0, -9.0), (6.0, -3.0, 0.0)
    robot, samples = _dynamic_samples({"hose_force": hose, "sensor_offsets": {
        "ft_l": [*ftl, 0, 0, 0], "ft_r": [*ftr, 0, 0, 0]}})
    cal = calibrate_dynamic_offsets(robot, samples, estimate=("ft_force", "hose"))
    np.testing.assert_allclose(cal.ft_l[:3], ftl, atol=0.5)
    np.testing.assert_allclose(cal.ft_r[:3], ftr, atol=0.5)
    np.testing.assert_allclose(cal.hose_force, hose, atol=0.5)
    assert cal.rank == cal.unknowns == 9


def test_dynamic_offsets_joint_torque_sensors():
    rng = np.random.default_rng(3)
    tau = rng.uniform(-3.0, 3.0, 21)
    robot, samples = _dynamic_samples({"sensor_offsets": {"joint_torque": tau}})
    cal = calibrate_dynamic_offsets(robot, samples, estimate=("joint_torque",))
    np.testing.assert_allclose(cal.joint_torque, tau, atol=0.2)


def test_equation_7_21_is_consistent_at_the_true_offsets():
    rng = np.random.default_rng(1)
    tau, ftl = rng.uniform(-3, 3, 21), np.r_[rng.uniform(-10, 10, 3), rng.uniform(-1, 1, 3)]
    robot, samples = _dynamic_samples({"hose_force": (6.0, -3.0, 0.0),
                                       "sensor_offsets": {"joint_torque": tau, "ft_l": ftl}})
    truth = np.r_[tau, ftl, np.zeros(6), 6.0, -3.0, 0.0]
    for s in samples:
        A, b = dynamic_offset_system(robot, *s)
        assert np.abs(A @ truth - b).max() < 5.0  # N / N·m: what the held postures still move
        assert np.abs(b).max() > 5.0
    with pytest.raises(ConfigError, match="offset group"):
        calibrate_dynamic_offsets(robot, samples, estimate=("imu",))

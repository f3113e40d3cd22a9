"""The generated model family: presets, anthropometry, validation, and MuJoCo-Pinocchio agreement."""

from __future__ import annotations

import os
import tempfile

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models import PRESETS, PRIMUS, THESIS72, HumanoidParams, JointSpec, describe
from humanoid_push_envs.models import anthropometry as anth
from humanoid_push_envs.models.params import resolve_params


@pytest.mark.parametrize("params,mass,com_z", [(PRIMUS, 95.0, 0.95), (THESIS72, 72.0, 1.0)])
def test_presets_hit_mass_and_com_height(params, mass, com_z):
    d = describe(params)
    assert d.total_mass == pytest.approx(mass, rel=1e-12)
    assert d.home_com[2] == pytest.approx(com_z, abs=1e-3)
    assert params.ankle_to_toe == pytest.approx(0.10)
    assert len(d.joint_names) == 21  # 2 x 6 legs, 3 torso, 2 x 3 arms


def test_segment_masses_follow_winter_ratios():
    d = describe(PRIMUS)
    m = d.make_model()
    for body, key in (("l_thigh", "thigh"), ("r_shank", "shank"), ("torso", "torso"), ("head", "head"),
                      ("l_foot", "foot"), ("pelvis", "pelvis"), ("l_forearm", "forearm")):
        assert m.body(body).mass[0] == pytest.approx(anth.MASS_RATIO[key] * 95.0, rel=1e-9)


def test_home_pose_feet_flat_on_floor_and_ankles_under_hips():
    d = describe(THESIS72)
    m = d.make_model()
    data = mujoco.MjData(m)
    data.qpos[:] = d.home_qpos
    mujoco.mj_kinematics(m, data)
    for side in "lr":
        sole = data.site(f"{side}_sole").xpos
        assert sole[2] == pytest.approx(0.0, abs=1e-9)
        np.testing.assert_allclose(data.body(f"{side}_foot").xquat, [1, 0, 0, 0], atol=1e-12)
    assert data.site("l_ft").xpos[1] - data.site("r_ft").xpos[1] == pytest.approx(THESIS72.stance_width)


def test_feet_geometry_and_ankle_position():
    d = describe(PRIMUS)
    m = d.make_model()
    g = m.geom("l_foot")
    assert 2 * g.size[0] == pytest.approx(PRIMUS.foot_length)
    assert 2 * g.size[1] == pytest.approx(PRIMUS.foot_width)
    # Toe at +ankle_to_toe in front of the ankle joint.
    assert g.pos[0] + g.size[0] == pytest.approx(PRIMUS.ankle_to_toe)


def test_custom_parameters_and_joint_overrides():
    p = HumanoidParams(name="small", total_mass=40.0, com_height=0.6, foot_length=0.15, foot_width=0.08,
                       ankle_to_toe=0.08, stance_width=0.18, joints={"knee": JointSpec((0.0, 2.0), 90.0)})
    d = describe(p)
    assert d.total_mass == pytest.approx(40.0)
    assert d.home_com[2] == pytest.approx(0.6, abs=1e-3)
    assert d.torque_limits[d.joint_names.index("l_knee")] == 90.0
    m = d.make_model()
    assert m.actuator("l_knee").ctrlrange[1] == pytest.approx(90.0)


def test_compiled_joint_ranges_are_in_radians():
    d = describe(PRIMUS)
    m = d.make_model()
    np.testing.assert_allclose(m.jnt_range[1:], d.joint_ranges, rtol=1e-6)
    assert m.jnt_range[m.joint("l_knee").id][1] == pytest.approx(2.3, rel=1e-6)


def test_right_side_ranges_are_mirrored():
    d = describe(PRIMUS)
    lo, hi = PRIMUS.joints["hip_roll"].range
    np.testing.assert_allclose(d.joint_ranges[d.joint_names.index("l_hip_roll")], [lo, hi])
    np.testing.assert_allclose(d.joint_ranges[d.joint_names.index("r_hip_roll")], [-hi, -lo])


@pytest.mark.parametrize("field,value,match", [
    ("total_mass", -1.0, r"total_mass=-1.0 is out of range; allowed \[1, 500\]"),
    ("com_height", 5.0, "com_height"),
    ("ankle_to_toe", 0.5, "ankle_to_toe"),
    ("knee_bend", 2.0, "knee_bend"),
    ("joints", {"wrist": JointSpec((0, 1), 1.0)}, "unknown kinds"),
])
def test_invalid_parameters_name_the_field(field, value, match):
    with pytest.raises(ConfigError, match=match):
        HumanoidParams(**{field: value})


def test_joint_spec_validation_and_read_only_table():
    with pytest.raises(ConfigError, match="lo < hi"):
        JointSpec((1.0, 0.0), 10.0)
    with pytest.raises(ConfigError, match="torque_limit"):
        JointSpec((0.0, 1.0), 0.0)
    with pytest.raises(TypeError, match="read-only"):
        PRIMUS.joints["knee"] = JointSpec((0.0, 1.0), 1.0)


def test_resolve_params_errors():
    assert resolve_params("thesis72") is THESIS72
    with pytest.raises(ConfigError, match="not a preset"):
        resolve_params("atlas")
    with pytest.raises(ConfigError, match="unknown fields"):
        resolve_params({"mass": 3})


def _pinocchio_model(xml: str) -> pin.Model:
    fd, path = tempfile.mkstemp(suffix=".xml")
    with os.fdopen(fd, "w") as f:
        f.write(xml)
    try:
        return pin.buildModelFromMJCF(path)
    finally:
        os.unlink(path)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_pinocchio_agrees_with_mujoco(name):
    """Mass, COM, mass matrix and gravity torques at random configurations, to 1e-8 relative.

    Pinocchio's free flyer has linear and angular velocity in the body frame; MuJoCo's free joint has the
    linear part in the world frame. With v_pin = T v_mj, T = diag(Rᵀ, I, I): M_mj = Tᵀ M_pin T, g_mj = Tᵀ g_pin.
    Joints are matched by velocity index (a body with several hinges is one composite joint in Pinocchio).
    """
    d = describe(PRESETS[name])
    m = d.make_model()
    data = mujoco.MjData(m)
    pm = _pinocchio_model(d.xml)
    pd = pm.createData()
    assert (pm.nq, pm.nv) == (m.nq, m.nv)
    assert sum(pm.inertias[i].mass for i in range(pm.njoints)) == pytest.approx(d.total_mass, rel=1e-12)
    rng = np.random.default_rng(7)
    lo, hi = d.joint_ranges[:, 0], d.joint_ranges[:, 1]
    for _ in range(5):
        q = d.home_qpos.copy()
        q[:3] += rng.normal(0, 0.5, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        q[7:] = rng.uniform(lo, hi)
        data.qpos[:] = q
        data.qvel[:] = 0
        mujoco.mj_forward(m, data)
        q_pin = q.copy()
        q_pin[3:7] = [q[4], q[5], q[6], q[3]]  # wxyz -> xyzw
        M_pin = pin.crba(pm, pd, q_pin)
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
        M_mj = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, data, M_mj)
        T = np.eye(m.nv)
        T[:3, :3] = data.xmat[m.body("pelvis").id].reshape(3, 3).T
        np.testing.assert_allclose(T.T @ M_pin @ T, M_mj, rtol=0, atol=1e-8 * np.abs(M_mj).max())
        g_pin = pin.computeGeneralizedGravity(pm, pd, q_pin)
        np.testing.assert_allclose(T.T @ g_pin, data.qfrc_bias, rtol=0, atol=1e-8 * np.abs(data.qfrc_bias).max())
        com = pin.centerOfMass(pm, pd, q_pin)
        np.testing.assert_allclose(com, data.subtree_com[m.body("pelvis").id], rtol=0, atol=1e-8 * np.abs(com).max())


def test_sensors_match_the_robot():
    d = describe(PRIMUS)
    m = d.make_model()
    types = {m.sensor(i).name: m.sensor_type[i] for i in range(m.nsensor)}
    S = mujoco.mjtSensor
    assert types["l_ft_force"] == S.mjSENS_FORCE and types["r_ft_torque"] == S.mjSENS_TORQUE
    assert types["imu_gyro"] == S.mjSENS_GYRO and types["imu_accel"] == S.mjSENS_ACCELEROMETER
    assert types["imu_quat"] == S.mjSENS_FRAMEQUAT
    assert sum(t == S.mjSENS_JOINTACTFRC for t in types.values()) == 21
    # The F/T site sits on the foot body, at the ankle (between shin and foot).
    assert m.site_bodyid[m.site("l_ft").id] == m.body("l_foot").id

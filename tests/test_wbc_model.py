"""Whole-body control model (thesis 5.3): Pinocchio quantities against MuJoCo and finite differences."""

import gymnasium as gym
import mujoco
import numpy as np
import pinocchio as pin
import pytest

import humanoid_push_envs  # noqa: F401
from hpe_baselines.robot_model import mujoco_to_pin_q
from hpe_baselines.wbc.dynamics import ModelMismatch, RobotDynamics, mujoco_velocity_to_pin
from humanoid_push_envs.core.errors import ConfigError


@pytest.fixture(scope="module")
def moving_state():
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(40):
        env.step(rng.uniform(-0.3, 0.3, env.action_space.shape))
    u = env.unwrapped
    yield u, u.data.qpos.copy(), u.data.qvel.copy()
    env.close()


def test_mass_matrix_and_bias_match_mujoco(moving_state):
    u, qpos, qvel = moving_state
    dyn = RobotDynamics(u.desc).update_mujoco(qpos, qvel)
    Mm = np.zeros((u.model.nv, u.model.nv))
    mujoco.mj_fullM(u.model, u.data, Mm)
    w, x, y, z = qpos[3:7]
    R = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
    T = np.eye(u.model.nv)
    T[:3, :3] = R  # v_mujoco = T v_pinocchio
    np.testing.assert_allclose(T.T @ Mm @ T, dyn.M, atol=1e-9)
    # N_pin = Tᵀ (N_mj + M_mj Ṫ v) + damping·v (MuJoCo's qfrc_bias has no damping; Ṫ v = R (ω × v_lin))
    Tdv = np.zeros(u.model.nv)
    Tdv[:3] = R @ np.cross(dyn.v[3:6], dyn.v[:3])
    np.testing.assert_allclose(T.T @ (u.data.qfrc_bias + Mm @ Tdv) + dyn.damping * dyn.v, dyn.N, atol=1e-8)
    np.testing.assert_allclose(dyn.com, u.data.subtree_com[1], atol=1e-10)
    assert dyn.mass == pytest.approx(u.total_mass)


EPS = 1e-6


def _at_state(moving_state):
    """Dynamics updated at the recorded state; also returns (q, v) and the state advanced by EPS along v."""
    u, qpos, qvel = moving_state
    dyn = RobotDynamics(u.desc)
    q, v = mujoco_to_pin_q(qpos), mujoco_velocity_to_pin(qpos, qvel)
    dyn.update(q, v)
    return dyn, q, v, pin.integrate(dyn.model, q, v * EPS)


def test_foot_jacobian_and_classical_drift_by_finite_differences(moving_state):
    dyn, q, v, q_next = _at_state(moving_state)
    eps = EPS
    J0, Jdv, p0 = [j.copy() for j in dyn.J_feet], [a.copy() for a in dyn.Jdv_feet], dyn.foot_pos.copy()
    R0 = dyn.foot_rot.copy()
    dyn.update(q_next, v)
    for i in range(2):
        vel = J0[i] @ v
        np.testing.assert_allclose((dyn.foot_pos[i] - p0[i]) / eps, vel[:3], atol=1e-4)  # linear rows: ṗ
        omega = pin.log3(R0[i].T @ dyn.foot_rot[i]) / eps
        np.testing.assert_allclose(R0[i] @ omega, vel[3:], atol=1e-4)  # angular rows: ω (world)
        # J̇v: derivative of the world velocity of the sole centre at q̈ = 0 (LOCAL_WORLD_ALIGNED, classical)
        np.testing.assert_allclose((dyn.J_feet[i] @ v - vel) / eps, Jdv[i], atol=2e-3)
    # the LOCAL spatial drift is not the classical acceleration: they differ by ω × v
    dyn.update(q, v)
    a_loc = pin.getFrameAcceleration(dyn.model, dyn.data, dyn.sole[0], pin.ReferenceFrame.LOCAL)
    v_loc = pin.getFrameVelocity(dyn.model, dyn.data, dyn.sole[0], pin.ReferenceFrame.LOCAL)
    classical = dyn.foot_rot[0] @ (a_loc.linear + np.cross(v_loc.angular, v_loc.linear))
    np.testing.assert_allclose(classical, dyn.Jdv_feet[0][:3], atol=1e-9)
    assert np.linalg.norm(dyn.foot_rot[0] @ a_loc.linear - dyn.Jdv_feet[0][:3]) > 1e-6


def test_com_jacobian_drift_and_momentum(moving_state):
    dyn, q, v, q_next = _at_state(moving_state)
    eps = EPS
    c0, Jc, drift, h = dyn.com.copy(), dyn.J_com.copy(), dyn.com_drift.copy(), dyn.h.copy()
    np.testing.assert_allclose(Jc @ v, dyn.com_vel, atol=1e-10)
    np.testing.assert_allclose(h[:3], dyn.mass * dyn.com_vel, atol=1e-9)  # linear momentum = m ċ
    np.testing.assert_allclose(dyn.Ag @ v, h, atol=1e-9)
    dyn.update(q_next, v)
    np.testing.assert_allclose((dyn.com - c0) / eps, Jc @ v, atol=1e-4)
    np.testing.assert_allclose((dyn.J_com @ v - Jc @ v) / eps, drift, atol=2e-3)


def test_model_mismatch_is_seeded_and_validated():
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    desc = env.unwrapped.desc
    a = RobotDynamics(desc, ModelMismatch(mass_scale_std=0.1, com_offset_std=0.01, seed=5))
    b = RobotDynamics(desc, ModelMismatch(mass_scale_std=0.1, com_offset_std=0.01, seed=5))
    exact = RobotDynamics(desc)
    assert a.mass == b.mass != pytest.approx(exact.mass, rel=1e-6)
    with pytest.raises(ConfigError, match="mass_scale_std"):
        ModelMismatch(mass_scale_std=0.9)
    env.close()

"""Contact forces (5.2), DBFC (5.4-5.5), weighted-objective ID (7.3), IK (7.2) and swing trajectories."""

import gymnasium as gym
import numpy as np
import pytest

import humanoid_push_envs  # noqa: F401
from hpe_baselines.robot_model import mujoco_to_pin_q
from hpe_baselines.wbc.contact_forces import ContactForceConfig, ContactForceSolver, ContactSolve
from hpe_baselines.wbc.dbfc import DBFC, CopIntegral, lift_task, task_com_wrench, torso_posture
from hpe_baselines.wbc.ik import FeatureTarget, InverseKinematics
from hpe_baselines.wbc.swing import SwingTrajectory
from hpe_baselines.wbc.weighted_id import WeightedInverseDynamics
from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import ConfigError
from tests.helpers.dynamics import constrained_forward


@pytest.fixture(scope="module")
def standing(thesis72_standing):
    return thesis72_standing


def _cop(F, feet):
    fz = F[:, 2].sum()
    return np.array([(feet[:, 0] * F[:, 2] - F[:, 4]).sum(), (feet[:, 1] * F[:, 2] + F[:, 3]).sum()]) / fz


def test_contact_qp_meets_the_wrench_and_the_constraints(standing):
    _, dyn = standing
    cs = ContactForceSolver()
    u = np.r_[dyn.mass * np.array([0.6, -0.3, 0.2]) + [0, 0, dyn.mass * GRAVITY], [0.0, 0.0, 1.0]]
    res = cs.solve(u, dyn.foot_pos, dyn.foot_rot, dyn.com)
    assert res.solve is ContactSolve.QP and res.residual < 1e-6
    np.testing.assert_allclose(ContactForceSolver.matrix(dyn.foot_pos, dyn.com) @ res.F.ravel(), u, atol=1e-6)
    B, c = cs.inequalities(dyn.foot_rot)
    assert np.all(B @ res.F.ravel() <= c + 1e-7)
    for F in res.F:  # per-foot COP inside the sole (5.6-5.7), friction pyramid (5.9-5.10)
        assert abs(F[3] / F[2]) <= 0.05 + 1e-9 and abs(F[4] / F[2]) <= 0.1 + 1e-9
        assert max(abs(F[0]), abs(F[1])) <= 0.8 / np.sqrt(2) * F[2] + 1e-9


def test_contact_infeasible_request_falls_back_to_least_squares(standing):
    _, dyn = standing
    cs = ContactForceSolver()
    # 3 m/s² forward with Ḣ = 0 puts the COP 0.3 m ahead: beyond the toes
    u = np.r_[dyn.mass * np.array([-3.0, 0, 0]) + [0, 0, dyn.mass * GRAVITY], np.zeros(3)]
    res = cs.solve(u, dyn.foot_pos, dyn.foot_rot, dyn.com)
    assert res.solve is ContactSolve.LEAST_SQUARES and res.residual > 1.0
    B, c = cs.inequalities(dyn.foot_rot)
    assert np.all(B @ res.F.ravel() <= c + 1e-7) and np.all(np.isfinite(res.F))
    assert _cop(res.F, dyn.foot_pos)[0] == pytest.approx(dyn.foot_pos[:, 0].max() + 0.1, abs=2e-3)  # at the toe
    single = cs.solve(np.r_[0, 0, dyn.mass * GRAVITY, 0, 0, 0], dyn.foot_pos[:1], dyn.foot_rot[:1], dyn.com)
    assert single.solve in (ContactSolve.DIRECT, ContactSolve.LEAST_SQUARES)
    with pytest.raises(ConfigError, match="u"):
        cs.solve(np.full(6, np.nan), dyn.foot_pos, dyn.foot_rot, dyn.com)
    with pytest.raises(ConfigError, match="friction"):
        ContactForceConfig(friction=0.0)


def test_dbfc_torques_produce_the_desired_com_acceleration(standing):
    _, dyn = standing
    acc = np.array([0.5, 0.2, -0.1])
    u = np.r_[dyn.mass * acc + [0, 0, dyn.mass * GRAVITY], np.zeros(3)]
    cf = ContactForceSolver().solve(u, dyn.foot_pos, dyn.foot_rot, dyn.com)
    tau, qdd = DBFC(dyn).solve([0, 1], cf.F)
    qdd_fd, lam = constrained_forward(dyn, tau, [0, 1])  # the model's own forward dynamics
    np.testing.assert_allclose(dyn.J_com @ qdd_fd + dyn.com_drift, acc, atol=1e-3)
    np.testing.assert_allclose(lam, cf.F, atol=0.05)
    np.testing.assert_allclose(qdd_fd, qdd, atol=1e-3)


def test_dbfc_swing_foot_follows_its_acceleration(standing):
    _, dyn = standing
    u = np.r_[0, 0, dyn.mass * GRAVITY, 0, 0, 0]
    cf = ContactForceSolver().solve(u, dyn.foot_pos[:1], dyn.foot_rot[:1], dyn.com)
    want = np.array([0.5, 0.0, 1.0, 0, 0, 0])
    tau, qdd = DBFC(dyn).solve([0], cf.F, swing=(1, want))  # Eq. (5.34)
    qdd_fd, _ = constrained_forward(dyn, tau, [0])
    np.testing.assert_allclose(dyn.J_feet[1] @ qdd_fd + dyn.Jdv_feet[1], want, atol=1e-3)


def test_dbfc_joint_rows_give_the_feed_forward_of_a_posture_motion(standing):
    """DBFC's joint-acceleration rows: the torques it returns, simulated forward with both feet constrained,
    give the asked elbow and shoulder accelerations (the upper body following motion capture)."""
    u, dyn = standing
    w = np.r_[0, 0, dyn.mass * GRAVITY, 0, 0, 0]
    cf = ContactForceSolver().solve(w, dyn.foot_pos, dyn.foot_rot, dyn.com)
    names = list(u.joint_names)
    idx = np.array([names.index("l_elbow"), names.index("r_shoulder_roll")])
    want = np.array([4.0, -3.0])
    tau, qdd = DBFC(dyn).solve([0, 1], cf.F, joints=(idx, want, 10.0))
    np.testing.assert_allclose(qdd[6 + idx], want, rtol=1e-3)
    qdd_fd, _ = constrained_forward(dyn, tau, [0, 1])
    np.testing.assert_allclose(qdd_fd[6 + idx], want, rtol=0.05)


def test_vmc_tasks(standing):
    _, dyn = standing
    t = torso_posture(dyn)
    R = dyn.frame_pose(dyn.torso).rotation
    tilt_axis = np.cross(R[:, 2], [0, 0, 1.0])  # rotating about this brings the torso upright
    if np.linalg.norm(tilt_axis) > 1e-6:
        assert t.moment @ tilt_axis > 0
    lift = lift_task(dyn, dyn.hands[0], dyn.frame_pose(dyn.hands[0]).translation + [0, 0, 0.1], kop=500.0,
                     object_mass=4.5)
    np.testing.assert_allclose(lift.force, [0, 0, 50.0 + 4.5 * 9.81], atol=1e-9)  # Eq. (5.28) + m g
    w = task_com_wrench(dyn, [lift])
    np.testing.assert_allclose(w[3:], np.cross(lift.point(dyn) - dyn.com, lift.force), atol=1e-9)  # (5.29)
    ci = CopIntegral(ki=1.0, t0=1.0)
    off = [ci.update([0, 0], [0.02, 0], 0.1) for _ in range(3)]
    np.testing.assert_allclose(off[-1], [-0.006, 0.0], atol=1e-12)  # K_i/T0 ∫(COP_des − COP) dt, Eq. (5.31)


def test_weighted_id_is_consistent_and_respects_limits(standing):
    u, dyn = standing
    wid = WeightedInverseDynamics(dyn, u.desc.torque_limits)
    cop_des = dyn.foot_pos[:, :2].mean(axis=0) + [0.03, 0.0]
    res = wid.solve(np.array([-0.3, 0.0, 0.0]), np.zeros(3), cop_des, np.zeros(3))
    assert res.ok
    assert np.all(np.abs(res.tau) <= u.desc.torque_limits + 1e-6)
    qdd_fd, lam = constrained_forward(dyn, res.tau, [0, 1])  # DYN and CON are equalities
    np.testing.assert_allclose(lam, res.F, atol=1e-3)
    np.testing.assert_allclose(qdd_fd, res.qdd, atol=1e-5)
    assert _cop(res.F, dyn.foot_pos) == pytest.approx(cop_des, abs=5e-3)  # the COP objective (7.11)


def test_ik_tracks_a_swing_and_a_com_shift_within_joint_limits():
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    desc = env.unwrapped.desc
    ik = InverseKinematics(desc, mujoco_to_pin_q(desc.home_qpos))
    f0 = ik.features()
    left, right = f0["left"], f0["right"]
    swing = SwingTrajectory(right.translation, right.translation + [0.15, -0.05, 0.0], 0.0, 0.4)
    err = []
    for k in range(200):
        p, v, _ = swing.at(k * 0.0025)
        com = f0["com"] + np.array([0.04, 0.06, 0.0]) * min(k / 80, 1.0)
        ik.step(0.0025, FeatureTarget(left.translation, None, left.rotation), FeatureTarget(p, v, right.rotation),
                FeatureTarget(com), FeatureTarget(rotation=np.eye(3)))
        err.append(np.linalg.norm(ik.features()["right"].translation - p))
    f = ik.features()
    assert max(err) < 0.01
    assert np.linalg.norm(f["left"].translation - left.translation) < 2e-3  # the stance foot stays
    np.testing.assert_allclose(f["com"][:2], (f0["com"] + [0.04, 0.06, 0.0])[:2], atol=5e-3)
    lo, hi = np.asarray(desc.joint_ranges).T
    assert np.all(ik.q[7:] >= lo - 1e-9) and np.all(ik.q[7:] <= hi + 1e-9)
    # an unreachable COM target drives joints onto their limits, never past them (Eq. 7.8)
    for _ in range(300):
        ik.step(0.01, FeatureTarget(left.translation, None, left.rotation),
                FeatureTarget(right.translation, None, right.rotation), FeatureTarget(f0["com"] + [0, 0, -0.8]))
    assert np.all(ik.q[7:] >= lo - 1e-9) and np.all(ik.q[7:] <= hi + 1e-9)
    assert np.any(np.isclose(ik.q[7:], lo, atol=1e-6) | np.isclose(ik.q[7:], hi, atol=1e-6))
    env.close()


@pytest.mark.parametrize("kind", ["quintic", "minimum_jerk"])
def test_swing_trajectory_boundaries_clearance_and_derivatives(kind):
    s = SwingTrajectory([0, -0.12, 0], [0.25, -0.15, 0.02], 1.0, 0.4, clearance=0.05, kind=kind)
    for t in (1.0, 1.4):
        p, v, a = s.at(t)
        np.testing.assert_allclose(v, 0, atol=1e-12)
        np.testing.assert_allclose(a, 0, atol=1e-9)
    np.testing.assert_allclose(s.at(1.0)[0], [0, -0.12, 0])
    np.testing.assert_allclose(s.at(1.4)[0], [0.25, -0.15, 0.02])
    assert s.at(1.2)[0][2] == pytest.approx(0.01 + 0.05)  # apex: 5 cm over the mid-point
    h = 1e-6
    for t in (1.05, 1.13, 1.31):
        p0, v0, a0 = s.at(t)
        p1, v1, _ = s.at(t + h)
        np.testing.assert_allclose((p1 - p0) / h, v0, atol=1e-4)
        np.testing.assert_allclose((v1 - v0) / h, a0, atol=1e-2)
    with pytest.raises(ConfigError, match="kind"):
        SwingTrajectory([0, 0, 0], [1, 0, 0], 0, 1, kind="cubic")


def test_weighted_id_soft_dynamics_rows_agree_with_hard(standing):
    from hpe_baselines.wbc.weighted_id import WeightedIDConfig

    u, dyn = standing
    args = (np.array([-0.2, 0.1, 0.0]), np.zeros(3), dyn.foot_pos[:, :2].mean(axis=0) + [0.02, 0.0], np.zeros(3))
    hard = WeightedInverseDynamics(dyn, u.desc.torque_limits).solve(*args)
    soft = WeightedInverseDynamics(dyn, u.desc.torque_limits, WeightedIDConfig(hard=False)).solve(*args)
    assert hard.ok and soft.ok
    # weight 1 on DYN/CON against ≤ 1e-2 elsewhere: the printed weighted form nearly satisfies the dynamics
    resid = dyn.M @ soft.qdd - dyn.S @ soft.tau - np.vstack(dyn.J_feet).T @ soft.F.ravel() + dyn.N
    assert np.abs(resid).max() < 1.0
    np.testing.assert_allclose(soft.F[:, 2], hard.F[:, 2], rtol=0.05)


@pytest.mark.parametrize("corner", [2.0, 1.7, 1.0])
def test_contact_cop_corner_cut(standing, corner):
    """``corner``: the COP of each foot stays in |x|/d_x + |y|/d_y ≤ corner (sole frame). A request that drives the
    COP beyond the front-left corner of one foot gets the corner itself with 2 (no cut) and the cut's edge below 2,
    every other constraint still met."""
    _, dyn = standing
    cs = ContactForceSolver(ContactForceConfig(corner=corner))
    u = np.r_[dyn.mass * np.array([-4.0, -4.0, 0.0]) + [0, 0, dyn.mass * GRAVITY], np.zeros(3)]
    res = cs.solve(u, dyn.foot_pos[:1], dyn.foot_rot[:1], dyn.com)
    assert res.solve is ContactSolve.LEAST_SQUARES
    B, c = cs.inequalities(dyn.foot_rot[:1])
    assert np.all(B @ res.F.ravel() <= c + 1e-7)
    R = dyn.foot_rot[0]
    yaw = np.arctan2(R[1, 0], R[0, 0])
    cop = np.array([[np.cos(yaw), np.sin(yaw)], [-np.sin(yaw), np.cos(yaw)]]) @ (_cop(res.F, dyn.foot_pos[:1])
                                                                                 - dyn.foot_pos[0, :2])
    x, y = cop / [0.1, 0.05]
    assert x > 0 and y > 0  # toward the front-left corner
    assert x + y == pytest.approx(corner, abs=1e-3)  # on the cut (or the corner), not inside it
    with pytest.raises(ConfigError, match="corner"):
        ContactForceConfig(corner=2.5)


def test_contact_matrices_against_their_closed_forms():
    """K of Eq. (5.2) = [I … ; [P_i − C]× I …] and the wrench inequalities of a foot turned by yaw ψ (and tilted,
    which only the yaw enters) = the sole-frame rows times blockdiag(R_z(ψ)ᵀ, R_z(ψ)ᵀ), per foot."""
    rng = np.random.default_rng(3)
    cs = ContactForceSolver(ContactForceConfig())
    local, _ = cs.inequalities(np.eye(3)[None])  # an unturned foot: the sole-frame rows themselves
    k = local.shape[0]
    feet, com = rng.normal(size=(2, 3)), rng.normal(size=3)
    yaws = rng.uniform(-np.pi, np.pi, 2)
    rots = []
    for psi in yaws:
        tilt = np.array([[1, 0, 0], [0, np.cos(0.1), -np.sin(0.1)], [0, np.sin(0.1), np.cos(0.1)]])
        rots.append(np.array([[np.cos(psi), -np.sin(psi), 0], [np.sin(psi), np.cos(psi), 0], [0, 0, 1]]) @ tilt)
    B, c = cs.inequalities(np.array(rots))
    K = ContactForceSolver.matrix(feet, com)
    for i, psi in enumerate(yaws):
        RzT = np.array([[np.cos(psi), np.sin(psi), 0], [-np.sin(psi), np.cos(psi), 0], [0, 0, 1]])
        block = np.zeros((6, 6))
        block[:3, :3] = block[3:, 3:] = RzT
        np.testing.assert_allclose(B[k * i:k * i + k, 6 * i:6 * i + 6], local @ block, atol=1e-12)
        np.testing.assert_array_equal(B[k * i:k * i + k, 6 * (1 - i):6 * (1 - i) + 6], 0.0)
        r = feet[i] - com
        np.testing.assert_array_equal(K[:3, 6 * i:6 * i + 6], np.eye(3, 6))
        np.testing.assert_allclose(K[3:, 6 * i:6 * i + 3] @ np.array([1.0, 2.0, 3.0]), np.cross(r, [1.0, 2.0, 3.0]),
                                   atol=1e-12)
        np.testing.assert_array_equal(K[3:, 6 * i + 3:6 * i + 6], np.eye(3))
    assert c.shape == (2 * k,)

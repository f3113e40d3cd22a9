"""One robot description: simple-model parameters, PR-MPC foot sizes and gravity all derived from it."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from hpe_baselines.mpc import PRMPC, PRMPCConfig
from humanoid_push_envs.core import GRAVITY, capture_point, lipm_omega
from humanoid_push_envs.models import PRIMUS, THESIS72, SimpleModelParams, describe, simple_params


def test_thesis72_simple_model_is_table_4_1():
    """Table 4.1: 72 kg, COM 1.0 m, 0.1 m ankle to toe, I = 4 kg·m², τ_max = 40 N·m, θ_max = 0.5 rad;
    feet 0.2 x 0.1 m, 0.25 m apart (Fig. 4.9)."""
    p = simple_params("thesis72")
    assert p == SimpleModelParams(mass=72.0, com_height=1.0, foot_front=0.1, foot_back=-0.1, foot_width=0.1,
                                  stance_width=0.25, flywheel_inertia=4.0, tau_max=40.0, theta_max=0.5,
                                  gravity=GRAVITY)
    assert p.omega == pytest.approx(np.sqrt(9.81))


def test_simple_model_follows_the_robot_params():
    p = simple_params(PRIMUS)
    assert (p.mass, p.com_height) == (95.0, 0.95)
    assert p.foot_front == pytest.approx(PRIMUS.ankle_to_toe)
    assert p.foot_back == pytest.approx(-PRIMUS.ankle_to_heel)
    tweaked = simple_params({"total_mass": 80.0, "flywheel_torque_limit": 30.0})
    assert tweaked.mass == 80.0 and tweaked.tau_max == 30.0
    explicit = simple_params("thesis72").replace(mass=50.0)
    assert simple_params(explicit) is explicit


def test_generated_model_gravity_is_the_core_constant():
    model = describe(THESIS72).make_model()
    np.testing.assert_array_equal(model.opt.gravity, [0.0, 0.0, -GRAVITY])
    assert describe(THESIS72).gravity == GRAVITY


def test_the_same_model_keyword_selects_the_robot_in_every_env():
    for env_id in ("HumanoidPush/Stand-v0", "HumanoidPush/LIPM-v0", "HumanoidPush/LIPMStep-v0"):
        heavy = gym.make(env_id, model="primus").unwrapped.total_mass
        light = gym.make(env_id, model="thesis72").unwrapped.total_mass
        assert light == pytest.approx(72.0, rel=1e-9) and heavy == pytest.approx(95.0, rel=1e-9)
    default_lipm, default_stand = gym.make("HumanoidPush/LIPM-v0"), gym.make("HumanoidPush/Stand-v0")
    assert default_lipm.unwrapped.total_mass == pytest.approx(default_stand.unwrapped.total_mass)  # same default


def test_prmpc_foot_sizes_come_from_the_robot_unless_set():
    mpc = PRMPC(PRMPCConfig(), params="thesis72")
    assert (mpc.cfg.foot_half_length, mpc.cfg.foot_half_width, mpc.cfg.nominal_step_width) == (0.1, 0.05, 0.25)
    primus = PRMPC(PRMPCConfig(), params="primus").cfg
    assert primus.foot_half_length == pytest.approx(min(PRIMUS.ankle_to_toe, PRIMUS.ankle_to_heel))
    assert primus.foot_half_width == pytest.approx(PRIMUS.foot_width / 2)
    smaller = PRMPC(PRMPCConfig(foot_half_length=0.05), params="thesis72").cfg
    assert smaller.foot_half_length == 0.05  # "smaller-than-actual-size feet" (4.3.2) stay possible


def test_capture_point_one_formula_two_uses():
    com, vel = np.array([0.1, -0.2, 0.9]), np.array([0.3, 0.1, 0.0])
    w = np.sqrt(GRAVITY / 0.9)
    np.testing.assert_allclose(capture_point(com, vel), com[:2] + vel[:2] / w, rtol=1e-15)
    assert capture_point(0.1, 0.3, 2.0) == pytest.approx(0.25)
    np.testing.assert_allclose(capture_point(np.zeros(4), np.ones(4), 4.0), 0.25)
    batch = capture_point(np.stack([com, com]), np.stack([vel, vel]))
    assert batch.shape == (2, 2)
    assert lipm_omega(-1.0) == pytest.approx(np.sqrt(GRAVITY / 0.05))  # clamped, never NaN


def test_soft_qp_retry_goes_through_the_qp_layer():
    from hpe_baselines.qp import DaqpSolver, QPProblem, QPStatus

    # x ≥ 1 and x ≤ -1 cannot both hold: hard, infeasible; soft, a compromise near 0.
    p = QPProblem(np.eye(1), np.zeros(1), np.array([[1.0], [1.0]]), np.array([1.0, -np.inf]), np.array([np.inf, -1.0]))
    assert DaqpSolver().solve(p).status is QPStatus.PRIMAL_INFEASIBLE
    soft = DaqpSolver(soft_inequalities=True).solve(p)
    assert soft.status is QPStatus.SOLVED and abs(soft.x[0]) < 1e-3

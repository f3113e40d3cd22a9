"""The stepping policy's angular-momentum option (``momentum_in_plan``): one momentum-adjusted COM velocity for
the trigger, PR-MPC's start and the plan's tracking, checked against MuJoCo's own centroidal momentum."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from hpe_baselines.stepping.config import SteppingConfig
from hpe_baselines.stepping.policy import SteppingPolicy
from humanoid_push_envs.core.capture import capture_point, lipm_omega
from humanoid_push_envs.core.errors import ConfigError
from tests.helpers.rollouts import assert_same_actions, pushed_stand_env


def _until_trigger(env, pol, seed=0):
    """Run until the first ``shift`` tick; returns MuJoCo's COM velocity (m/s), centroidal angular momentum
    (N·m·s, about the COM, world frame) and COM height above the soles at the state the policy saw then."""
    obs, _ = env.reset(seed=seed)
    m, d = env.unwrapped.model, env.unwrapped.data
    for _ in range(800):
        mujoco.mj_subtreeVel(m, d)
        seen = d.subtree_linvel[1].copy(), d.subtree_angmom[1].copy(), d.subtree_com[1][2]
        a, _ = pol.predict(obs)
        if pol.last["phase"] == "shift":
            return seen
        obs, *_ = env.step(a)
    raise AssertionError("no step was planned")


@pytest.mark.parametrize("gain", [1.0, 0.5])
def test_the_plan_starts_from_the_momentum_adjusted_velocity_and_tracks_it(gain):
    """40 N·s diagonal (a push 0.25 m above the COM: L ≈ 8 N·m·s): PR-MPC starts from ċ + κ (L_y, −L_x)/(m z),
    with L from MuJoCo (not the policy's Pinocchio model), and the capture point the COM tracking regulates is
    the plan's own at the start: no tracking error from a velocity the robot does not have (the bug of the
    first version, which tracked the plan with the plain velocity and pushed the COM toward the virtual one)."""
    env = pushed_stand_env(40.0, 45.0)
    pol = SteppingPolicy(env, SteppingConfig(momentum_in_plan=True, momentum_gain=gain))
    vel, L, _ = _until_trigger(env, pol)
    assert np.hypot(L[0], L[1]) > 3.0  # the push gave the body real angular momentum
    feet_z = pol.stand.dyn.foot_pos[:, 2].mean()
    z = pol.stand.dyn.com[2] - feet_z
    expected = vel[:2] + gain * np.array([L[1], -L[0]]) / (pol.stand.dyn.mass * z)
    p, v, _ = pol.plan_.com_at(0.0)
    np.testing.assert_allclose(v, expected, atol=2e-3)  # Pinocchio vs MuJoCo momentum, ~1e-4 m/s apart
    np.testing.assert_allclose(pol.last["capture_point"], capture_point(p, v, lipm_omega(z)), atol=1e-9)


def test_gain_zero_is_the_policy_without_the_adjustment():
    e1, e2 = pushed_stand_env(35.0, 45.0), pushed_stand_env(35.0, 45.0)
    p1 = SteppingPolicy(e1, SteppingConfig(momentum_in_plan=True, momentum_gain=0.0))
    p2 = SteppingPolicy(e2, SteppingConfig(momentum_in_plan=False))
    assert_same_actions((e1, e2), (p1, p2), seed=1, ticks=700)
    assert p1.steps == p2.steps >= 1


@pytest.mark.slow
def test_a_diagonal_push_the_inconsistent_version_lost_is_recovered():
    """33 N·s at 45°, seed 0: the first version of the option fell here (two steps, the second 0.42 m long);
    with the consistent velocity one step recovers it."""
    env = pushed_stand_env(33.0, 45.0)
    pol = SteppingPolicy(env, SteppingConfig(momentum_in_plan=True))
    obs, _ = env.reset(seed=0)
    for _ in range(1600):
        a, _ = pol.predict(obs)
        obs, _, term, trunc, _ = env.step(a)
        assert not term
        if trunc:
            break
    assert pol.steps >= 1 and float(np.hypot(*pol.stand.dyn.com_vel[:2])) < 0.1


def test_momentum_gain_range_is_checked():
    with pytest.raises(ConfigError, match="momentum_gain"):
        SteppingConfig(momentum_gain=1.5)


def test_the_adjusted_velocity_is_the_stepping_default_and_the_walker_keeps_the_plain_one():
    """The stepping default reads the momentum-adjusted velocity; ``prmpc_dbfc_damping_only`` and the walker (its
    tables were measured so) the plain one, with the Ḣ damping kept."""
    from hpe_baselines.stepping.policy import prmpc_dbfc_damping_only
    from hpe_baselines.walking.config import WalkingConfig

    env = pushed_stand_env(1.0, 0.0)
    assert SteppingConfig().momentum_in_plan and SteppingPolicy(env).cfg.momentum_in_plan
    for cfg in (prmpc_dbfc_damping_only(env).cfg, WalkingConfig().stepping):
        assert not cfg.momentum_in_plan and cfg.momentum_damping == SteppingConfig().momentum_damping > 0

"""The standing reference policy in closed loop (thesis 5.6.1): quiet standing, small pushes, estimator, NaN."""

import gymnasium as gym
import numpy as np
import pytest

import humanoid_push_envs  # noqa: F401
from hpe_baselines.wbc.dynamics import ModelMismatch
from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig
from humanoid_push_envs.core.errors import ConfigError


def _run(cfg: StandingConfig, impulse: float = 0.0, seconds: float = 3.0, direction: float = 0.0, seed: int = 0):
    push = dict(impulse_range=(impulse, impulse), direction_deg=direction, duration=0.1, first_time=0.5,
                max_pushes=1, body="torso") if impulse else {"enabled": False}
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", push=push, episode_length_s=seconds)
    pol = StandingBalancePolicy(env, cfg)
    obs, info = env.reset(seed=seed)
    steps, fell = int(seconds / env.unwrapped.control_dt), False
    for _ in range(steps):
        a, _ = pol.predict(obs)
        assert a.shape == env.action_space.shape and np.all(np.isfinite(a)) and np.all(np.abs(a) <= 1.0)
        obs, _, term, trunc, info = env.step(a)
        if term:
            fell = True
            break
    env.close()
    return fell, info, pol


@pytest.mark.parametrize("strategy", ["ankle", "hip"])
def test_quiet_standing_holds(strategy):
    fell, info, pol = _run(StandingConfig(strategy=strategy, joint_kp_scale=0.1 if strategy == "ankle" else 0.02),
                           seconds=3.0)
    assert not fell
    assert np.hypot(*info["com_vel"][:2]) < 1e-3
    assert info["torso_tilt"] < 0.05
    for key in ("com_acc_des", "cop_des", "contact_forces", "wrench_des", "wrench_solved", "contact_solve", "tau",
                "timing"):
        assert key in pol.last
    F = pol.last["contact_forces"]
    assert F[:, 2].sum() == pytest.approx(72.0 * 9.81, rel=0.02)  # the feet carry the weight


@pytest.mark.parametrize("strategy,direction", [("ankle", 0.0), ("ankle", 90.0), ("hip", 0.0)])
def test_small_push_is_recovered(strategy, direction):
    cfg = StandingConfig(strategy=strategy, joint_kp_scale=0.1 if strategy == "ankle" else 0.02)
    fell, info, _ = _run(cfg, impulse=12.0, seconds=3.0, direction=direction)
    assert not fell
    assert np.hypot(*info["com_vel"][:2]) < 0.05


def test_estimated_state_and_model_mismatch_stand_and_recover():
    fell, info, pol = _run(StandingConfig(state="estimated"), impulse=8.0, seconds=2.5)
    assert not fell and pol.source.name == "estimated"
    fell, info, _ = _run(StandingConfig(mismatch=ModelMismatch(mass_scale_std=0.05, com_offset_std=0.005, seed=1)),
                         impulse=8.0, seconds=2.5)
    assert not fell


def test_errors_and_nan_guard(monkeypatch):
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", action_mode="pd")
    with pytest.raises(ConfigError, match="torque"):
        StandingBalancePolicy(env)
    env.close()
    with pytest.raises(ConfigError, match="strategy"):
        StandingConfig(strategy="knee")
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    pol = StandingBalancePolicy(env)
    obs, _ = env.reset(seed=0)
    monkeypatch.setattr(pol.dbfc, "solve", lambda *a, **k: (np.full(21, np.nan), np.zeros(27)))
    a, _ = pol.predict(obs)
    assert np.all(np.isfinite(a)) and pol.last.get("nan_fallback")
    env.close()


def test_cli_quiet_standing_report():
    from humanoid_push_envs.apps.wbc import stand

    r = stand("ankle", 2.0, "privileged")
    assert not r["fell"] and r["seconds"] == pytest.approx(2.0)
    assert r["max_com_speed_mps"] < 0.01 and r["max_torso_tilt_rad"] < 0.05

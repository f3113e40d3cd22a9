"""Hydraulic actuator model and action adapter (thesis 7.4-7.5)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from humanoid_push_envs.adapter import HydraulicActionWrapper, HydraulicAdapter
from humanoid_push_envs.apps.hydraulic_rig import bias_error, phase_lag, rise_time
from humanoid_push_envs.core.errors import ActionError, ConfigError
from humanoid_push_envs.hydraulics import HydraulicParams, ValveModel
from tests.conftest import strict_warnings


def test_torque_tracking_with_velocity_compensation():
    assert rise_time(velocity_compensation=True) <= 0.015  # 90 % of a 50 N·m step within 15 ms
    lag, gain = phase_lag(velocity_compensation=True)
    assert 5 < lag < 30 and 0.9 < gain < 1.05
    # Without K_v Ψ(θ̇) the moving joint bleeds load: the step stalls below 90 %, and the 10 Hz gain drops.
    assert rise_time(velocity_compensation=False) > 0.1
    assert phase_lag(velocity_compensation=False)[1] < 0.9


def test_integrator_removes_a_valve_bias():
    assert bias_error(0.05, duration=1.0) < 0.01
    assert bias_error(0.05, duration=1.0, integrator_gain=0.0) > 0.05


def test_valve_model_substeps_at_5_khz_and_limits_the_load():
    vm = ValveModel(np.array([100.0]), np.array([[-1.0, 1.0]]), np.zeros(1), HydraulicParams(kp=0.0, kd=0.0))
    tau = vm.integrate(np.array([1.0]), np.zeros(1), np.zeros(1), 0.00125)
    # 7 valve steps of 0.18 ms at full opening (the local load feedback closes the valve a little).
    assert 0 < vm.u[0] <= vm.G[0] * 0.00125 and tau[0] == pytest.approx(vm.arm(np.zeros(1))[0] * vm.u[0])
    for _ in range(200):
        vm.integrate(np.array([50.0]), np.zeros(1), np.zeros(1), 0.00125)
    assert vm.u[0] == pytest.approx(vm.u_max[0])


def test_adapter_errors_and_clipping_flags():
    env = gym.make("HumanoidPush/Stand-v0", action_mode="hydraulic")
    ad = HydraulicAdapter(env.unwrapped.desc)
    n = 21
    with pytest.raises(ActionError, match="NaN"):
        ad.command(np.full(n, np.nan), np.zeros(n), np.zeros(n), np.zeros(n))
    with pytest.raises(ActionError, match="shape"):
        ad.command(np.zeros(3), np.zeros(n), np.zeros(n), np.zeros(n))
    cmd = ad.command(np.full(n, 1e5), np.zeros(n), np.zeros(n), np.zeros(n))
    assert cmd.clipped.all() and np.all(np.abs(cmd.valve) <= 1.0)
    assert cmd.limits == (-1.0, 1.0) and cmd.timestamp == pytest.approx(0.0025)
    with pytest.raises(ConfigError, match="valve_bias"):
        HydraulicParams(valve_bias=0.9)


def test_hydraulic_env_passes_the_checkers_and_stands_through_the_adapter():
    from gymnasium.utils.env_checker import check_env

    from hpe_baselines.pd_hold import JointPDHoldPolicy

    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", action_mode="hydraulic", push={"enabled": False})
    with strict_warnings():
        check_env(env.unwrapped, skip_render_check=True)
    wrapped = HydraulicActionWrapper(env)
    policy = JointPDHoldPolicy.from_env(gym.make("HumanoidPush/Stand-v0", model="thesis72"))
    obs, _ = wrapped.reset(seed=0)
    for _ in range(1200):
        obs, _, term, _, info = wrapped.step(policy.predict(obs)[0])
        assert not term
    err = obs[env.unwrapped.obs_layout["joint_torque"]] - info["valve_command"].desired_torque
    assert np.abs(err).max() < 0.5  # N·m: the loads track the adapter's torques
    assert "load" in info["actuator"]
    with pytest.raises(ConfigError, match="action_mode='hydraulic'"):
        HydraulicActionWrapper(gym.make("HumanoidPush/Stand-v0"))


def test_parameters_per_joint():
    n = 21
    arms = tuple(0.04 + 0.001 * i for i in range(n))
    env = gym.make("HumanoidPush/Stand-v0", action_mode="hydraulic",
                   actuator_options={"params": {"moment_arm": arms, "valve_bias": 0.01}})
    vm = env.unwrapped.actuator.valve
    np.testing.assert_allclose(vm.r0, arms)
    np.testing.assert_allclose(vm.bias, 0.01)
    with pytest.raises(ConfigError, match="expected 1 or 21"):
        gym.make("HumanoidPush/Stand-v0", action_mode="hydraulic", actuator_options={"params": {"kp": (0.1, 0.2)}})
    with pytest.raises(ConfigError, match="hydraulic.moment_arm"):
        HydraulicParams(moment_arm=(0.05, -1.0))


def _hydraulic_run(valve_loop: str, steps: int, seed: int = 3) -> np.ndarray:
    """Random valve commands under large random pushes (saturating loads and valves): qpos, torques, loads."""
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", action_mode="hydraulic",
                   actuator_options={"valve_loop": valve_loop, "params": {"valve_bias": 0.02}},
                   push={"impulse_range": (20.0, 60.0), "first_time": 0.1, "interval_range": (0.3, 0.6)})
    assert env.unwrapped.actuator.valve_loop == valve_loop
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(steps):
        _, _, term, trunc, info = env.step(rng.uniform(-1.0, 1.0, env.action_space.shape))
        d = env.unwrapped.data
        rows.append(np.concatenate([d.qpos, d.ctrl, info["actuator"]["load"]]))
        if term or trunc:
            env.reset(seed=int(rng.integers(1000)))
    env.close()
    return np.array(rows)


def test_compiled_valve_loop_equals_the_numpy_reference():
    pytest.importorskip("numba")
    ref, fast = _hydraulic_run("numpy", 1000), _hydraulic_run("numba", 1000)
    assert np.isfinite(ref).all() and np.abs(ref[:, -21:]).max() > 1.0  # the loads moved (not a trivial run)
    np.testing.assert_allclose(fast, ref, rtol=0.0, atol=1e-12)


def test_valve_loop_choice_is_checked(monkeypatch):
    with pytest.raises(ConfigError, match=r"valve_loop='fortran'.*'auto', 'numpy', 'numba'"):
        gym.make("HumanoidPush/Stand-v0", action_mode="hydraulic", actuator_options={"valve_loop": "fortran"})
    import humanoid_push_envs.valve_loop as vl

    monkeypatch.setattr(vl, "kernel", lambda: None)  # as without numba
    with pytest.raises(ConfigError, match=r"needs numba.*\[fast\]"):
        gym.make("HumanoidPush/Stand-v0", action_mode="hydraulic", actuator_options={"valve_loop": "numba"})
    env = gym.make("HumanoidPush/Stand-v0", action_mode="hydraulic")  # auto falls back to numpy
    assert env.unwrapped.actuator.valve_loop == "numpy"

"""``info_level="lean"``: the same physics, observations, rewards and terminations as ``"full"``, a small info."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from humanoid_push_envs.core.errors import ConfigError

PUSH = {"impulse_range": (20.0, 60.0), "first_time": 0.1, "interval_range": (0.3, 0.8)}


def _rollout(env_id: str, level: str, steps: int, mode: str = "torque") -> tuple[list, list]:
    env = gym.make(env_id, model="thesis72", info_level=level, push=PUSH, action_mode=mode)
    rng = np.random.default_rng(7)
    obs, info = env.reset(seed=11)
    rows, infos = [], [info]
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(rng.uniform(-1.2, 1.2, env.action_space.shape))
        rows.append((obs.copy(), r, term, trunc, env.unwrapped.data.qpos.copy(), info.get("termination")))
        infos.append(info)
        if term or trunc:
            obs, info = env.reset(seed=int(rng.integers(100)))
    env.close()
    return rows, infos


@pytest.mark.parametrize("env_id,mode", [("HumanoidPush/Stand-v0", "torque"), ("HumanoidPush/Walk-v0", "torque"),
                                         ("HumanoidPush/Stand-v0", "hydraulic")])
def test_lean_info_changes_nothing_but_the_info(env_id, mode):
    full, full_infos = _rollout(env_id, "full", 1500, mode)
    lean, lean_infos = _rollout(env_id, "lean", 1500, mode)
    assert sum(r[2] for r in full) >= 1  # falls happened: terminations are compared too
    for f, ln in zip(full, lean):
        np.testing.assert_array_equal(f[0], ln[0])
        np.testing.assert_array_equal(f[4], ln[4])
        assert f[1:4] == ln[1:4] and f[5] == ln[5]
    assert any("push_finished" in i for i in lean_infos)
    for fi, li in zip(full_infos, lean_infos):
        assert set(li) <= {"time", "physics_diverged", "action_clipped", "termination", "push_finished"}
        assert all(np.array_equal(li[k], fi[k]) for k in li)  # the lean entries are the full ones


def test_info_level_is_checked():
    with pytest.raises(ConfigError, match=r"info_level='tiny'.*'full', 'lean'"):
        gym.make("HumanoidPush/Stand-v0", info_level="tiny")


@pytest.mark.parametrize("env_id", ["HumanoidPush/LIPM-v0", "HumanoidPush/LIPMFlywheel-v0",
                                    "HumanoidPush/LIPMStep-v0"])
def test_simple_model_envs_lean_info_changes_nothing_but_the_info(env_id):
    def rollout(level):
        env = gym.make(env_id, info_level=level, action_mode="target", push=PUSH)
        rng = np.random.default_rng(3)
        obs, _ = env.reset(seed=5)
        out = []
        for _ in range(3000):
            obs, r, term, trunc, info = env.step(rng.uniform(-1.1, 1.1, env.action_space.shape))
            out.append((obs.tolist(), r, term, trunc, info.get("termination"), "push_finished" in info))
            if term or trunc:
                obs, _ = env.reset(seed=int(rng.integers(100)))
        return out

    full, lean = rollout("full"), rollout("lean")
    assert full == lean and any(row[2] for row in full)


def _trace(env, steps: int, action_seed: int, reset_seed: int, amplitude: float, extra) -> list[tuple]:
    """Random actions ±amplitude; per step (obs, reward, terminated, sensordata, qpos, *extra(data, info))."""
    rng = np.random.default_rng(action_seed)
    env.reset(seed=reset_seed)
    out = []
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(rng.uniform(-amplitude, amplitude, env.action_space.shape))
        d = env.unwrapped.data
        out.append((obs.copy(), r, term, d.sensordata.copy(), d.qpos.copy(), *extra(d, info)))
        if term or trunc:
            env.reset(seed=int(rng.integers(100)))
    return out


@pytest.mark.parametrize("mode", ["torque", "pd", "hydraulic"])
def test_skipping_substep_sensors_changes_nothing(monkeypatch, mode):
    """Sensors are evaluated in the last physics step of a control step only: the same trajectory, sensor data,
    observations and info as evaluating them in every physics step."""
    from humanoid_push_envs.envs.base import HumanoidPushEnv

    def rollout():
        env = gym.make("HumanoidPush/Stand-v0", model="thesis72", push=PUSH, action_mode=mode,
                       sensor_noise={"joint_pos": 1e-3, "ft_force": 1.0})
        return _trace(env, 600, 2, 4, 0.5, lambda d, info: (d.cfrc_ext.copy(), info["cop"].copy(),
                                                            info["foot_contact"].copy()))

    assert HumanoidPushEnv.SKIP_SUBSTEP_SENSORS
    skipped = rollout()
    monkeypatch.setattr(HumanoidPushEnv, "SKIP_SUBSTEP_SENSORS", False)
    every = rollout()
    for a, b in zip(skipped, every):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)


def test_a_quiet_control_step_equals_the_substep_loop():
    """With no push starting or acting and torques set once per control step, the env runs the physics steps
    without the per-substep push and actuator checks; forcing that loop (as pushes and per-substep actuators do)
    gives the same trajectory, sensor data, observations and rewards, bitwise, through pushes and falls."""
    def rollout(loop: bool):
        env = gym.make("HumanoidPush/Stand-v0", model="thesis72", push=PUSH, info_level="lean")
        if loop:
            env.unwrapped._actuator.per_substep = True  # the torque actuator re-applies the same ctrl: no change
        return _trace(env, 800, 5, 3, 0.6, lambda d, info: (info.get("termination"),))

    quiet, loop = rollout(False), rollout(True)
    assert any(row[2] for row in quiet) and not gym.make("HumanoidPush/Stand-v0").unwrapped._actuator.per_substep
    for a, b in zip(quiet, loop):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)


def test_the_step_states_contact_flags_are_the_snapshots():
    """The rewards' contact flags (F_z only) equal the privileged snapshot's (the full COP computation)."""
    env = gym.make("HumanoidPush/Walk-v0", model="thesis72", push=PUSH)
    rng = np.random.default_rng(2)
    env.reset(seed=3)
    seen = set()
    for _ in range(800):
        _, _, term, trunc, info = env.step(rng.uniform(-1.0, 1.0, env.action_space.shape))
        flags = env.unwrapped.physics.contact_flags()
        assert flags == info["foot_contact"].tolist() == env.unwrapped.physics.step_state().foot_contact
        seen.add(tuple(flags))
        if term or trunc:
            env.reset(seed=int(rng.integers(100)))
    assert len(seen) >= 3  # both, one and no foot loaded all occurred

"""Env behaviour: bad input, divergence, observation layout, rewards, falls, action modes, rendering."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from hpe_baselines.pd_hold import JointPDHoldPolicy
from humanoid_push_envs.actuators import PDActuator, action_modes
from humanoid_push_envs.core.errors import ActionError, ConfigError, PhysicsDivergedError
from humanoid_push_envs.envs import StandEnv, WalkEnv


@pytest.fixture
def env():
    e = StandEnv(push={"enabled": False})
    e.reset(seed=0)
    return e


def test_wrong_action_shape_raises_value_error(env):
    with pytest.raises(ValueError, match=r"shape \(20,\); expected \(21,\)"):
        env.step(np.zeros(20))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_action_raises_clear_error(env, bad):
    a = np.zeros(21)
    a[env.joint_names.index("l_hip_pitch")] = bad
    before = env.data.qpos.copy()
    with pytest.raises(ActionError, match=r"NaN or inf for joints \['l_hip_pitch'\]"):
        env.step(a)
    assert np.array_equal(env.data.qpos, before)  # nothing was stepped


def test_out_of_range_actions_are_clipped(env):
    a = np.full(21, 5.0)
    _, _, _, _, info = env.step(a)
    assert info["action_clipped"]
    np.testing.assert_allclose(env.data.ctrl, env.desc.torque_limits)
    _, _, _, _, info = env.step(np.full(21, 0.5))
    assert not info["action_clipped"]
    np.testing.assert_allclose(env.data.ctrl, 0.5 * env.desc.torque_limits)


@pytest.mark.parametrize("kwargs,match", [
    ({"control_dt": 0.0}, r"control_dt=0.0 is out of range; allowed \[0.0001, 0.1\]"),
    ({"physics_dt": 0.001}, "whole multiple of physics_dt"),
    ({"action_mode": "velocity"}, r"action_mode='velocity' is not available; choose one of"),
    ({"action_mode": "hydraulic", "actuator_options": {"params": {"bandwidth": -1}}}, r"hydraulic.bandwidth"),
    ({"sensor_noise": {"lidar": 1.0}}, "unknown fields"),
    ({"sensor_noise": {"imu_gyro": -1.0}}, r"sensor_noise.imu_gyro=-1.0 is out of range"),
    ({"reset_noise_scale": 2.0}, r"reset_noise_scale=2.0 is out of range; allowed \[0, 0.5\]"),
    ({"max_tilt": 3.0}, "max_tilt"),
    ({"fall_height_fraction": 1.0}, "fall_height_fraction"),
    ({"reward_weights": {"speed": 1.0}}, "unknown term 'speed'"),
    ({"render_mode": "ascii"}, "render_mode"),
    ({"joint_velocity_sensing": "yes"}, "joint_velocity_sensing"),
    ({"model": "atlas"}, "not a preset"),
    ({"actuator_options": {"kp": -1.0}, "action_mode": "pd"}, "kp must be"),
    ({"actuator_options": {"gain": 1.0}}, "takes no actuator options"),
])
def test_invalid_keywords_name_the_field_and_range(kwargs, match):
    with pytest.raises(ConfigError, match=match):
        StandEnv(**kwargs)


def test_invalid_keywords_through_gym_make():
    with pytest.raises(ConfigError, match="episode_length_s"):
        gym.make("HumanoidPush/Stand-v0", episode_length_s=-1)
    with pytest.raises(ConfigError, match=r"unknown keys \['gravity'\]; allowed \['action_mode'"):
        gym.make("HumanoidPush/Stand-v0", gravity=3)
    with pytest.raises(ConfigError, match=r"command_speed_range\[1\]"):
        gym.make("HumanoidPush/Walk-v0", command_speed_range=(0.5, 0.1))


@pytest.mark.parametrize("field,value", [("qvel", np.nan), ("qvel", 1e12), ("qpos", np.nan)])
def test_divergence_terminates_explicitly(env, field, value):
    for _ in range(5):
        env.step(np.zeros(21))
    last_obs = env._last_obs.copy()
    getattr(env.data, field)[8] = value
    obs, reward, terminated, truncated, info = env.step(np.zeros(21))
    assert terminated and not truncated
    assert info["physics_diverged"] is True and info["termination"] == "physics_diverged"
    assert info["mujoco_warnings"]
    assert np.all(np.isfinite(obs)) and np.array_equal(obs, last_obs)
    assert reward == 0.0 and sum(info["reward_terms"].values()) == 0.0
    with pytest.raises(PhysicsDivergedError):
        env.step(np.zeros(21))
    obs, info = env.reset(seed=0)
    assert np.all(np.isfinite(obs)) and not info["physics_diverged"]
    obs, _, terminated, _, info = env.step(np.zeros(21))
    assert not terminated and not info["physics_diverged"]


def test_observation_layout_names_the_channels(env):
    layout = env.obs_layout
    assert layout.names == ("joint_pos", "joint_vel", "joint_torque", "imu_quat", "imu_gyro", "imu_accel", "ft_l",
                            "ft_r")
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(layout.get(obs, "joint_pos"), env.data.qpos[7:], atol=1e-6)
    np.testing.assert_allclose(layout.get(obs, "imu_quat"), env.data.xquat[1], atol=1e-6)
    # At rest the accelerometer reads +g up, in the (nearly level) pelvis frame.
    for _ in range(200):
        obs, *_ = env.step(JointPDHoldPolicy.from_env(env).predict(obs)[0])
    assert layout.get(obs, "imu_accel")[2] == pytest.approx(9.81, abs=0.3)
    # Both F/T sensors together carry about the weight below the ankles' mass.
    fz = layout.get(obs, "ft_l")[2] + layout.get(obs, "ft_r")[2]
    feet = 2 * env.model.body("l_foot").mass[0]
    assert -fz == pytest.approx((env.desc.total_mass - feet) * 9.81, rel=0.05)
    with pytest.raises(KeyError, match="no observation group 'lidar'"):
        layout["lidar"]


def test_observation_never_aliases_simulator_memory(env):
    obs, info = env.reset(seed=0)
    saved_obs, saved_com = obs.copy(), info["com_pos"].copy()
    env.step(np.full(21, 0.3))
    assert np.array_equal(obs, saved_obs) and np.array_equal(info["com_pos"], saved_com)


def test_joint_velocity_sensing_off_removes_the_channel():
    e = StandEnv(joint_velocity_sensing=False)
    assert "joint_vel" not in e.obs_layout
    assert e.observation_space.shape[0] == StandEnv().observation_space.shape[0] - 21


def test_sensor_noise_is_seeded_and_has_the_right_size():
    e = StandEnv(sensor_noise={"joint_pos": 0.01}, reset_noise_scale=0.0, push={"enabled": False})
    o1, _ = e.reset(seed=3)
    clean = e.data.qpos[7:].copy()
    o2, _ = e.reset(seed=3)
    assert np.array_equal(o1, o2)
    err = e.obs_layout.get(o1, "joint_pos") - clean
    assert 0.003 < err.std() < 0.03
    assert np.array_equal(e.obs_layout.get(o1, "imu_gyro"), e.obs_layout.get(o2, "imu_gyro"))


def test_privileged_truth_in_info_not_in_observation(env):
    _, info = env.reset(seed=0)
    for key in ("com_pos", "com_vel", "cop", "capture_point", "foot_pos", "foot_quat", "foot_contact"):
        assert key in info
    assert info["foot_contact"].tolist() == [True, True]
    com, vel = info["com_pos"], info["com_vel"]
    omega = math.sqrt(9.81 / com[2])
    np.testing.assert_allclose(info["capture_point"], com[:2] + vel[:2] / omega, atol=1e-12)
    # Quiet stance under the PD hold: the COP sits under the COM and between the feet.
    policy = JointPDHoldPolicy.from_env(env)
    obs = env._last_obs
    for _ in range(600):
        obs, _, _, _, info = env.step(policy.predict(obs)[0])
    assert np.linalg.norm(info["cop"] - info["com_pos"][:2]) < 0.01
    assert info["foot_pos"][1, 1] < info["cop"][1] < info["foot_pos"][0, 1]


def test_reward_terms_sum_to_reward(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(50):
        _, r, term, _, info = env.step(rng.uniform(-0.2, 0.2, env.action_space.shape))
        assert r == pytest.approx(sum(info["reward_terms"].values()), abs=1e-12)
        assert set(info["reward_terms"]) == set(env.unwrapped.DEFAULT_REWARD_WEIGHTS)
        if term:
            break


def test_stand_rest_and_joint_velocity_terms_match_their_closed_forms_and_are_off_by_default():
    """rest = w exp(-(|v_xy| / 0.1 m/s)²), joint_velocity = -w mean(q̇_j²); both 0 with the default weights."""
    on = gym.make("HumanoidPush/Stand-v0", reward_weights={"rest": 2.0, "joint_velocity": 0.5},
                  push={"first_time": 0.05, "impulse_range": (30.0, 30.0)})
    off = gym.make("HumanoidPush/Stand-v0", push={"first_time": 0.05, "impulse_range": (30.0, 30.0)})
    on.reset(seed=4)
    off.reset(seed=4)
    rng = np.random.default_rng(1)
    for _ in range(120):  # pushed: the COM and the joints move
        a = rng.uniform(-0.1, 0.1, on.action_space.shape)
        _, r_on, *_, info = on.step(a)
        _, r_off, *_, info_off = off.step(a)
        t = info["reward_terms"]
        v = info["com_vel"][:2]
        qd = on.unwrapped.data.qvel[6:]
        assert t["rest"] == pytest.approx(2.0 * math.exp(-float(v @ v) / 0.1 ** 2), rel=1e-12)
        assert t["joint_velocity"] == pytest.approx(-0.5 * float(qd @ qd) / 21, rel=1e-12)
        assert info_off["reward_terms"]["rest"] == info_off["reward_terms"]["joint_velocity"] == 0.0
        assert r_on == pytest.approx(r_off + t["rest"] + t["joint_velocity"], abs=1e-12)  # same physics
    assert float(v @ v) > 0.01 and t["rest"] < 1.0 and t["joint_velocity"] < 0.0


def test_stand_action_rate_term_matches_its_closed_form_and_restarts_at_reset():
    """action_rate = -w mean((a - a_prev)²) of the clipped action, a_prev = 0 at an episode's first step; off (0)
    by default, and on or off the physics is the same."""
    on = gym.make("HumanoidPush/Stand-v0", action_mode="pd", reward_weights={"action_rate": 0.3})
    off = gym.make("HumanoidPush/Stand-v0", action_mode="pd")
    rng = np.random.default_rng(5)
    for episode in range(2):
        obs_on, _ = on.reset(seed=episode)
        obs_off, _ = off.reset(seed=episode)
        prev = np.zeros(21)
        for _ in range(30):
            a = rng.uniform(-1.3, 1.3, 21)  # beyond the bounds: the term sees the clipped action
            obs_on, r_on, *_, info = on.step(a)
            obs_off, r_off, *_, info_off = off.step(a)
            clipped = np.clip(a, -1.0, 1.0)
            expected = -0.3 * float(np.mean((clipped - prev) ** 2))
            assert info["reward_terms"]["action_rate"] == pytest.approx(expected, rel=1e-12)
            assert info_off["reward_terms"]["action_rate"] == 0.0
            assert r_on == pytest.approx(r_off + expected, abs=1e-12)
            np.testing.assert_array_equal(obs_on, obs_off)
            prev = clipped
        assert expected < -0.05


def test_fall_terminates_with_a_reason_and_truncation_by_time_limit():
    env = gym.make("HumanoidPush/Stand-v0", action_mode="pd",
                   push={"first_time": 0.1, "impulse_range": (150.0, 150.0), "direction_deg": 0.0})
    env.reset(seed=0)
    for _ in range(2000):
        _, _, term, trunc, info = env.step(np.zeros(21))
        if term or trunc:
            break
    assert term and not trunc
    assert info["termination"] in ("pelvis_low", "torso_tilt", "ground_contact")
    short = gym.make("HumanoidPush/Stand-v0", action_mode="pd", episode_length_s=0.05, push={"enabled": False})
    short.reset(seed=0)
    results = [short.step(np.zeros(21)) for _ in range(20)]
    assert [r[3] for r in results] == [False] * 19 + [True]
    assert not any(r[2] for r in results)


def test_pd_mode_holds_home_pose_and_tracks_targets():
    e = StandEnv(action_mode="pd", push={"enabled": False}, reset_noise_scale=0.0)
    e.reset(seed=0)
    for _ in range(800):
        _, _, term, _, info = e.step(np.zeros(21))
    assert not term
    err = e.data.qpos[7:] - e.desc.home_qpos[7:]
    assert np.abs(err).max() < 0.05
    assert isinstance(e.actuator, PDActuator)
    target = np.zeros(21)
    i = e.joint_names.index("l_elbow")
    target[i] = -1.0  # elbow to home - 0.5 rad
    for _ in range(400):
        _, _, _, _, info = e.step(target)
    assert e.data.qpos[7 + i] == pytest.approx(e.desc.home_qpos[7 + i] - 0.5, abs=0.02)
    assert "q_des" in info["actuator"]
    assert set(action_modes()) >= {"torque", "pd"}
    StandEnv(action_mode="hydraulic")
    assert "hydraulic" in action_modes()


def test_walk_command_is_sampled_observed_and_settable():
    e = WalkEnv(command_speed_range=(0.2, 0.4))
    speeds = {float(e.reset(seed=s)[0][e.obs_layout["command"]][0]) for s in range(5)}
    assert len(speeds) == 5 and all(0.2 <= v <= 0.4 for v in speeds)
    obs, info = e.reset(seed=0, options={"command_speed": 0.7})
    assert obs[e.obs_layout["command"]][0] == pytest.approx(0.7) and info["command_speed"] == 0.7


def test_walk_reward_terms_match_their_closed_forms():
    """velocity_tracking = w exp(-((v_fwd - v_cmd)/σ)²), lateral_velocity = -w v_lat², along and across the pelvis
    heading; foot_slip = -w Σ |Δp_xy / dt|² over the soles loaded at this step and the one before (0 at the first)."""
    e = WalkEnv(push={"first_time": 0.05, "impulse_range": (40.0, 40.0), "direction_deg": 30.0})
    _, info = e.reset(seed=3, options={"command_speed": 0.4})
    w, rng, slipped = e.reward_weights, np.random.default_rng(2), 0
    for k in range(150):
        prev_pos, prev_on = info["foot_pos"], info["foot_contact"] & (k > 0)
        _, _, term, _, info = e.step(rng.uniform(-0.3, 0.3, 21))
        t, h = info["reward_terms"], e.physics.heading()
        vx, vy = info["com_vel"][:2]
        v_fwd, v_lat = math.cos(h) * vx + math.sin(h) * vy, -math.sin(h) * vx + math.cos(h) * vy
        assert t["velocity_tracking"] == pytest.approx(math.exp(-((v_fwd - 0.4) / 0.25) ** 2), rel=1e-12)
        assert t["lateral_velocity"] == pytest.approx(-w["lateral_velocity"] * v_lat ** 2, rel=1e-12, abs=1e-15)
        both = info["foot_contact"] & prev_on
        speed2 = (((info["foot_pos"][:, :2] - prev_pos[:, :2]) / e.control_dt) ** 2).sum(axis=1)
        assert t["foot_slip"] == pytest.approx(-w["foot_slip"] * float(speed2[both].sum()), rel=1e-9, abs=1e-12)
        slipped += t["foot_slip"] < -1e-6
        if term:
            break
    assert slipped > 10  # pushed hard, the loaded soles slide: the term was exercised


def _gl_backend_works() -> bool:
    """Probe offscreen GL in a subprocess, so that a missing backend cannot leave a broken context here."""
    code = "import mujoco; c = mujoco.GLContext(16, 16); c.make_current(); c.free()"
    return subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=60).returncode == 0


@pytest.mark.render
def test_rgb_array_rendering_or_clean_skip():
    if not _gl_backend_works():
        pytest.skip(f"no offscreen OpenGL backend (MUJOCO_GL={os.environ.get('MUJOCO_GL')!r})")
    e = StandEnv(render_mode="rgb_array", width=96, height=64)
    e.reset(seed=0)
    frame = e.render()
    e.close()
    assert frame.shape == (64, 96, 3) and frame.dtype == np.uint8 and frame.std() > 5


def test_render_without_mode_warns_and_returns_none(env):
    with pytest.warns(UserWarning, match="render_mode=None"):
        assert env.render() is None


def test_model_body_names_unique_and_ctrl_limits(env):
    names = [env.model.body(i).name for i in range(env.model.nbody)]
    assert len(names) == len(set(names))
    assert env.model.nu == 21 and np.all(env.model.actuator_ctrllimited == 1)
    assert env.model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


def test_model_error_com_offset_hose_force_and_latency():
    from humanoid_push_envs.model_error import ModelErrorConfig

    nominal = StandEnv(push={"enabled": False}, reset_noise_scale=0.0)
    _, i0 = nominal.reset(seed=0)
    off = StandEnv(push={"enabled": False}, reset_noise_scale=0.0, model_error={"com_offset": (0.02, -0.01, 0.0)})
    _, i1 = off.reset(seed=0)
    np.testing.assert_allclose(i1["com_pos"] - i0["com_pos"], [0.02, -0.01, 0.0], atol=1e-9)
    assert i1["model_error"]["com_offset"] == (0.02, -0.01, 0.0)
    assert i1["model_error"]["sensor_noise"]["joint_pos"] == 0.0 and i1["model_error"]["latency"] == 0
    # A constant hose force shows up as a steady horizontal ground reaction of the opposite sign.
    hose = StandEnv(action_mode="pd", push={"enabled": False}, model_error={"hose_force": (10.0, 0.0, 0.0)})
    hose.reset(seed=0)
    fx = []
    for k in range(2000):
        _, _, term, _, info = hose.step(np.zeros(21))
        assert not term
        if k >= 1600:
            fx.append(info["foot_force"][:, 0].sum())
    assert np.mean(fx) == pytest.approx(-10.0, abs=0.5)
    # Latency: the observation is the one of k steps ago.
    k = 3
    lag = StandEnv(push={"enabled": False}, model_error={"latency": k})
    ref = StandEnv(push={"enabled": False})
    o_lag, _ = lag.reset(seed=1)
    o_ref, _ = ref.reset(seed=1)
    refs, lags = [o_ref], [o_lag]
    rng = np.random.default_rng(0)
    for _ in range(6):
        a = rng.uniform(-0.1, 0.1, 21)
        lags.append(lag.step(a)[0])
        refs.append(ref.step(a)[0])
    for t in range(k, 7):
        assert np.array_equal(lags[t], refs[t - k])
    assert np.array_equal(lags[1], refs[0])
    with pytest.raises(ConfigError, match="latency"):
        ModelErrorConfig(latency=-1)
    with pytest.raises(ConfigError, match="com_offset"):
        StandEnv(model_error={"com_offset": (0.5, 0, 0)})


def test_stand_reward_never_makes_falling_pay():
    """Every non-terminal step's reward is positive with the default weights, even far off balance."""
    env = StandEnv(action_mode="pd", push={"first_time": 0.2, "impulse_range": (60.0, 60.0), "direction_deg": 0.0})
    env.reset(seed=0)
    rewards = []
    for _ in range(2000):
        _, r, term, _, info = env.step(np.zeros(21))
        if term:
            break
        rewards.append(r)
    assert term and min(rewards) > 0.3
    assert info["reward_terms"]["capture_point"] < 0.1  # off balance before the fall

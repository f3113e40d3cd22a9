"""Regression tests of the hardening issue, environment side: each fails on the code before the fix."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from humanoid_push_envs.core.errors import ActionError, ConfigError, ResetNeededError
from humanoid_push_envs.envs.actions import validate_action


def test_divergence_in_the_first_substep_is_detected():
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    env.reset(seed=0)
    env.unwrapped.data.qfrc_applied[8] = 1e30  # a huge acceleration: MuJoCo resets its data in the first substep
    obs, reward, terminated, _, info = env.step(np.zeros(21))
    assert terminated and info["physics_diverged"] and reward == 0.0  # was: not detected, reward 1.5
    assert info["mujoco_warnings"] == ["mjWARN_BADQACC"]
    with pytest.raises(ResetNeededError):
        env.step(np.zeros(21))


def test_diverged_info_keeps_every_key_and_is_finite():
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    env.reset(seed=0)
    _, _, _, _, normal = env.step(np.zeros(21))
    env.unwrapped.data.qvel[8] = np.nan
    _, _, _, _, info = env.step(np.zeros(21))
    assert info["physics_diverged"] and set(normal) - {"push_finished"} <= set(info)
    assert np.isfinite(info["time"]) and np.all(np.isfinite(info["com_pos"]))
    assert info["push"] is not normal["push"]  # no container shared with the step before


def test_absurd_torque_limits_are_refused():
    with pytest.raises(ConfigError, match=r"torque_limit=1000000000.0 is out of range; allowed \(0, 2000\]"):
        gym.make("HumanoidPush/Stand-v0", model={"joints": {"knee": {"torque_limit": 1e9}}})


def test_a_control_mujoco_would_zero_ends_the_episode():
    from humanoid_push_envs.actuators import TorqueActuator, register_action_mode

    class NanActuator(TorqueActuator):
        def apply(self, model, data):
            data.ctrl[:] = np.nan

    register_action_mode("nan_test", NanActuator, overwrite=True)
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", action_mode="nan_test")
    env.reset(seed=0)
    _, _, terminated, _, info = env.step(np.zeros(21))
    assert terminated and info["physics_diverged"] and "mjWARN_BADCTRL" in info["mujoco_warnings"]


@pytest.mark.parametrize("env_id", ["HumanoidPush/Stand-v0", "HumanoidPush/LIPM-v0"])
def test_complex_and_tensor_actions_follow_one_rule(env_id):
    import torch

    env = gym.make(env_id)
    env.reset(seed=0)
    n = env.action_space.shape[0]
    with pytest.raises(ActionError, match="complex"):
        env.step(np.zeros(n) + 0.1j)
    env.step(torch.zeros(n))  # no DeprecationWarning (the suite turns warnings into errors)
    with pytest.raises(ActionError, match="shape"):
        env.step(0.3)


def test_validate_action_never_aliases_or_changes_the_input():
    a = np.array([0.5, 2.0])
    out, clipped = validate_action(a, (2,))
    assert clipped and out.tolist() == [0.5, 1.0] and a.tolist() == [0.5, 2.0]


@pytest.mark.parametrize("action,match", [(np.full(21, np.inf), "NaN or inf"), (0.3, "shape"),
                                          (np.zeros(22), "shape"), (np.zeros(21) * 1j, "complex")])
def test_residual_env_validates_its_action(action, match):
    env = gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0",
                   base_policy="hpe_baselines.policies:pd_hold", action_mode="pd")
    env.reset(seed=0)
    with pytest.raises(ActionError, match=match):
        env.step(action)


@pytest.mark.parametrize("state,match", [((np.nan, 0, 0, 0), "finite"), ((np.inf, 0, 0, 0), "finite"),
                                         ((1e300, 0, 0, 0), "out of range"), ((0, 0, 0), "4 finite")])
def test_lipm_reset_state_is_validated(state, match):
    env = gym.make("HumanoidPush/LIPM-v0")
    with pytest.raises(ConfigError, match=match):
        env.reset(seed=0, options={"state": state})


def test_misspelt_reset_options_are_refused():
    with pytest.raises(ConfigError, match=r"unknown keys \['comand_speed'\]; allowed \['command_speed'\]"):
        gym.make("HumanoidPush/Walk-v0").reset(seed=0, options={"comand_speed": 0.3})
    with pytest.raises(ConfigError, match="unknown keys"):
        gym.make("HumanoidPush/LIPM-v0").reset(seed=0, options={"sate": (0, 0, 0, 0)})


def test_lipm_env_refuses_steps_after_a_fall_and_before_reset():
    env = gym.make("HumanoidPush/LIPM-v0").unwrapped
    with pytest.raises(ResetNeededError):
        env.step(np.zeros(2))
    env.reset(seed=0, options={"state": (0.0, 0.0, 3.0, 0.0)})  # far beyond the capture region
    _, _, terminated, _, _ = env.step(np.zeros(2))
    assert terminated
    with pytest.raises(ResetNeededError, match="reset"):
        env.step(np.zeros(2))


def test_dm_env_adapter_exposes_the_residual_base_action():
    pytest.importorskip("dm_env")
    from humanoid_push_envs.dm_env_adapter import DmEnvAdapter

    env = gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0",
                   base_policy="hpe_baselines.policies:pd_hold", action_mode="pd")
    ts = DmEnvAdapter(env, seed=0).reset()
    assert sum(v.size for v in ts.observation.values()) == env.observation_space.shape[0] == 106
    assert ts.observation["base_action"].shape == (21,)


@pytest.mark.parametrize("kwargs,match", [
    ({"model": {"segment_lengths": {"shank": 0.4}}}, "missing the required fields"),
    ({"push": {"enabled": "no"}}, r"push.enabled='no' must be true or false"),
    ({"model_error": {"com_offset": 0.02}}, r"model_error.com_offset=0.02 must be 3 finite numbers"),
    ({"model": {"joints": {"knee": {"torque_limt": 1.0}}}}, r"unknown keys \['torque_limt'\]"),
    ({"gravity": 3.0}, r"unknown keys \['gravity'\]"),
])
def test_plain_json_forms_are_accepted_or_named(kwargs, match):
    with pytest.raises(ConfigError, match=match):
        gym.make("HumanoidPush/Stand-v0", **kwargs)


def test_plain_json_forms_build_the_model():
    import dataclasses

    from humanoid_push_envs.models import segments_for_height

    seg = dataclasses.asdict(segments_for_height(1.7))
    env = gym.make("HumanoidPush/Stand-v0", model={"com_height": None, "segment_lengths": seg,
                                                   "joints": {"knee": {"torque_limit": 150.0, "range": [0.0, 2.0]}}})
    u = env.unwrapped
    knee = [i for i, n in enumerate(u.joint_names) if n.endswith("knee")]
    assert np.all(u.torque_limits[knee] == 150.0)
    gym.make("HumanoidPush/Stand-v0", model_error={"com_offset": [0.02, 0.0, 0.0]}, push={"enabled": False})

"""The robot's left-right mirror: the maps against the model's joint axes, and the simulation is mirror symmetric
(a mirrored start, push and action sequence give the mirrored trajectory, to rounding)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import humanoid_push_envs  # noqa: F401
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models.params import MIRRORED_KINDS
from humanoid_push_envs.symmetry import (
    SignedPermutation,
    env_joint_mirror,
    joint_mirror,
    layout_mirror,
    observation_mirror,
    state_mirror,
)


def _env(model="thesis72", direction=None, env_id="HumanoidPush/Stand-v0", **kwargs):
    push = {"enabled": False} if direction is None else {"direction_deg": direction, "impulse_range": [18.0, 18.0],
                                                         "first_time": 0.2}
    return gym.make(env_id, model=model, reset_noise_scale=0.0, push=push, **kwargs)


@pytest.mark.parametrize("model", ["thesis72", "primus"])
def test_joint_mirror_pairs_left_and_right_with_the_signs_of_the_joint_axes(model):
    env = _env(model)
    names = env.unwrapped.joint_names
    m = env_joint_mirror(env)
    for i, name in enumerate(names):
        partner = names[m.index[i]]
        side, kind = (name[:2], name[2:]) if name[:2] in ("l_", "r_") else ("", name)
        assert partner == ({"l_": "r_", "r_": "l_"}[side] + kind if side else name)
        # A roll or yaw axis (x, z) mirrors to minus itself; a pitch axis (y) to itself. The builder gives both sides
        # the same axes and mirrors roll and yaw ranges (MIRRORED_KINDS): the same fact, read from the model.
        flips = kind in MIRRORED_KINDS or kind in ("torso_yaw", "torso_roll")
        assert m.sign[i] == (-1.0 if flips else 1.0), name
    x = np.arange(1.0, len(names) + 1)
    np.testing.assert_array_equal(m(m(x)), x)


@pytest.mark.parametrize("model", ["thesis72", "primus"])
def test_the_home_pose_is_its_own_mirror_image(model):
    env = _env(model)
    desc = env.unwrapped.desc
    qp, qv = state_mirror(env_joint_mirror(env), desc.home_qpos, np.zeros(env.unwrapped.model.nv))
    np.testing.assert_allclose(qp, desc.home_qpos, atol=1e-12)
    np.testing.assert_array_equal(qv, 0.0)


@pytest.mark.parametrize("model, action_mode", [("thesis72", "torque"), ("primus", "torque"), ("thesis72", "pd")])
def test_a_mirrored_push_and_action_sequence_give_the_mirrored_trajectory(model, action_mode):
    # pd: the action is a PD target offset from the home pose, which is its own mirror image, so it mirrors per joint
    a, b = _env(model, 60.0, action_mode=action_mode), _env(model, -60.0, action_mode=action_mode)
    joints, obs_m = env_joint_mirror(a), observation_mirror(a)
    oa, _ = a.reset(seed=0)
    ob, _ = b.reset(seed=1)
    np.testing.assert_allclose(obs_m(oa), ob, rtol=0, atol=1e-12)  # the settled home pose, to rounding
    rng = np.random.default_rng(3)
    asym = err = 0.0
    for t in range(300):  # 0.75 s: the 18 N·s push at 0.2 s and the torques' effect on both feet's contacts
        act = 0.05 * rng.standard_normal(len(a.unwrapped.joint_names))
        oa, ra, ta, _, ia = a.step(act)
        ob, rb, tb, _, ib = b.step(joints(act))
        err = max(err, float(np.abs(obs_m(oa) - ob).max()))
        assert ra == pytest.approx(rb, abs=1e-9) and ta == tb
        asym = max(asym, float(np.abs(obs_m(oa) - oa).max()))
        if ta:
            break
    assert err < 1e-6  # loads of up to hundreds of N·m and N: the mirror holds to float32 rounding
    assert asym > 1.0  # the trajectory itself is far from symmetric: the test compares two different ones
    ua, ub = a.unwrapped, b.unwrapped
    qp, qv = state_mirror(joints, ua.data.qpos, ua.data.qvel)
    np.testing.assert_allclose(qp, ub.data.qpos, rtol=0, atol=1e-9)
    np.testing.assert_allclose(qv, ub.data.qvel, rtol=0, atol=1e-9)
    # the push's world direction follows the torso's heading at the push: mirrored to rounding
    dy_a, dy_b = ua.push_history[0].force_dir_world[1], ub.push_history[0].force_dir_world[1]
    assert dy_a == pytest.approx(-dy_b, abs=1e-12) and abs(dy_a) > 0.5


def test_walk_observation_mirror_keeps_the_command():
    env = _env(env_id="HumanoidPush/Walk-v0")
    m = observation_mirror(env)
    layout = env.unwrapped.obs_layout
    assert m.size == layout.size
    c = layout["command"].start
    assert m.index[c] == c and m.sign[c] == 1.0


def test_an_env_without_a_humanoid_is_refused():
    with pytest.raises(ConfigError, match="LIPMEnv has no generated humanoid"):
        observation_mirror(gym.make("HumanoidPush/LIPM-v0"))


def test_an_asymmetric_model_is_refused_naming_the_joint():
    env = _env()
    u = env.unwrapped
    model = u.desc.make_model()
    model.jnt_axis[model.joint("r_knee").id] = (0.0, 0.6, 0.8)
    with pytest.raises(ConfigError, match="r_knee.*not left-right symmetric"):
        joint_mirror(model, u.joint_names, u.desc.home_qpos)
    with pytest.raises(ConfigError, match="'l_knee' has no mirror partner 'r_knee'"):
        joint_mirror(model, ("l_knee",), u.desc.home_qpos)


@pytest.mark.parametrize("index,sign,match", [
    ((0, 0), (1.0, 1.0), "permutation"),
    ((1, 0), (1.0, -1.0), "its own inverse"),
    ((1, 2, 0), (1.0, 1.0, 1.0), "its own inverse"),
    ((0, 1), (1.0, 0.5), r"\+1 or -1"),
])
def test_bad_mirror_maps_are_refused(index, sign, match):
    with pytest.raises(ConfigError, match=match):
        SignedPermutation(index, sign)


def test_layout_mirror_rules():
    j = SignedPermutation((1, 0), (-1.0, -1.0))
    m = layout_mirror([("imu_gyro", 3), ("joint_pos", 2), ("ft_l", 6), ("ft_r", 6)], j)
    x = np.arange(17.0)
    y = m(x)
    np.testing.assert_array_equal(y[:3], [-0.0, 1.0, -2.0])  # a pseudovector: (-x, y, -z)
    np.testing.assert_array_equal(y[3:5], [-4.0, -3.0])
    np.testing.assert_array_equal(y[5:11], [11.0, -12.0, 13.0, -14.0, 15.0, -16.0])  # ft_l <- mirrored ft_r
    np.testing.assert_array_equal(y[11:], [5.0, -6.0, 7.0, -8.0, 9.0, -10.0])
    with pytest.raises(ConfigError, match="no mirror rule for observation group 'lidar'"):
        layout_mirror([("lidar", 4)], j)
    with pytest.raises(ConfigError, match="'joint_pos' has 3 entries; its mirror rule has 2"):
        layout_mirror([("joint_pos", 3)], j)


def test_torch_and_numpy_give_the_same_mirror():
    torch = pytest.importorskip("torch")
    m = SignedPermutation((2, 1, 0), (-1.0, 1.0, -1.0))
    x = np.random.default_rng(0).standard_normal((4, 3)).astype(np.float32)
    np.testing.assert_array_equal(m(torch.as_tensor(x)).numpy(), m(x))

"""Gymnasium contract of every registered MuJoCo env: checkers, determinism, pickling, vector envs."""

from __future__ import annotations

import pickle
import subprocess
import sys

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env as gym_check_env

from tests.conftest import MUJOCO_IDS, rollout, strict_warnings


def _actions(env, n, seed=0):
    rng = np.random.default_rng(seed)
    return [rng.uniform(-0.3, 0.3, env.action_space.shape).astype(np.float32) for _ in range(n)]


def test_gymnasium_check_env(env_id):
    env = gym.make(env_id)
    with strict_warnings():
        gym_check_env(env.unwrapped, skip_render_check=True)


def test_sb3_check_env(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(env_id)
    with strict_warnings():
        sb3_check_env(env.unwrapped, warn=True)


def test_seeded_determinism_bitwise_over_1000_steps(env_id):
    kwargs = dict(push={"first_time": 0.2, "interval_range": (0.3, 0.5), "impulse_range": (5.0, 30.0)},
                  episode_length_s=1.5)
    if env_id in MUJOCO_IDS:
        kwargs["sensor_noise"] = {"joint_pos": 1e-3, "imu_gyro": 1e-2}
    else:
        kwargs["reset_noise_scale"] = 0.01
    a, b = gym.make(env_id, **kwargs), gym.make(env_id, **kwargs)
    actions = _actions(a, 1000)
    obs_a, rew_a, push_a = rollout(a, actions, seed=123)
    obs_b, rew_b, push_b = rollout(b, actions, seed=123)
    assert np.array_equal(obs_a, obs_b) and np.array_equal(rew_a, rew_b)
    assert push_a == push_b
    assert len({p for p in push_a if p[0] >= 0}) > 3  # several distinct pushes were drawn
    obs_c, _, _ = rollout(b, actions[:50], seed=124)
    assert not np.array_equal(obs_a[:51], obs_c)


def test_reset_after_episode_equals_fresh_reset(env_id):
    used = gym.make(env_id, episode_length_s=0.25)
    used.reset(seed=5)
    for a in _actions(used, 150):  # 100 steps per episode: crosses one truncation
        *_, term, trunc, _ = used.step(a)
        if term or trunc:
            used.reset()
    fresh = gym.make(env_id, episode_length_s=0.25)
    o1, i1 = used.reset(seed=9)
    o2, i2 = fresh.reset(seed=9)
    assert np.array_equal(o1, o2)
    for k in ("com_pos", "com_vel", "cop", "capture_point"):
        assert np.array_equal(i1[k], i2[k])
    acts = _actions(used, 100, seed=3)
    r1 = rollout(used, acts, seed=9)
    r2 = rollout(fresh, acts, seed=9)
    assert np.array_equal(r1[0], r2[0]) and np.array_equal(r1[1], r2[1])


def test_pickle_round_trip_continues_bitwise(env_id):
    env = gym.make(env_id, push={"first_time": 0.1, "interval_range": (0.2, 0.3)})
    env.reset(seed=4)
    acts = _actions(env, 200, seed=1)
    for a in acts[:100]:
        if env.step(a)[2]:
            env.reset(seed=5)
    clone = pickle.loads(pickle.dumps(env))
    for a in acts[100:]:
        o1, r1, t1, _, i1 = env.step(a)
        o2, r2, t2, _, i2 = clone.step(a)
        assert np.array_equal(o1, o2) and r1 == r2 and t1 == t2
        assert i1["push"]["index"] == i2["push"]["index"]
        if t1:  # a fall ends the episode for both (the simple-model envs then refuse further steps)
            break
    assert [p.as_dict() for p in env.unwrapped.push_history] == [p.as_dict() for p in clone.unwrapped.push_history]


def test_sync_and_async_vector_envs_agree(env_id):
    fns = [lambda: gym.make(env_id, episode_length_s=0.2) for _ in range(2)]
    sync = gym.vector.SyncVectorEnv(fns)
    asyn = gym.vector.AsyncVectorEnv(fns)
    try:
        o1, _ = sync.reset(seed=[1, 2])
        o2, _ = asyn.reset(seed=[1, 2])
        assert np.array_equal(o1, o2)
        rng = np.random.default_rng(0)
        for _ in range(120):  # crosses an autoreset at 80 steps
            a = rng.uniform(-0.2, 0.2, sync.action_space.shape).astype(np.float32)
            s1 = sync.step(a)
            s2 = asyn.step(a)
            for x, y in zip(s1[:4], s2[:4]):
                assert np.array_equal(x, y)
    finally:
        sync.close()
        asyn.close()


def test_make_from_clean_interpreter():
    code = ("import gymnasium as gym; e = gym.make('humanoid_push_envs:HumanoidPush/Stand-v0'); "
            "o, _ = e.reset(seed=0); print(o.shape[0])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout.strip()) == gym.make("HumanoidPush/Stand-v0").observation_space.shape[0]

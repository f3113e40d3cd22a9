"""The mirror-equivariant PPO policy (hpe_agents.symmetry): equivariance for any weights, symmetric normalization,
the residual envs' mirrors, config errors."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
import torch as th
from stable_baselines3 import PPO

from hpe_agents.config import load_config
from hpe_agents.symmetry import MirrorPolicy, MirrorRunningMeanStd, env_mirrors
from hpe_baselines.wbc.task_residual import MIRROR_SIGNS
from humanoid_push_envs.core.config_files import find_config
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.symmetry import SignedPermutation, env_joint_mirror


def _residual(space):
    return gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0", model="thesis72",
                    base_policy="hpe_baselines.wbc.standing:ankle", residual_space=space, residual_period=8)


def test_residual_env_mirrors():
    env = _residual("task")
    obs_m, act_m = env_mirrors(env)
    assert act_m == SignedPermutation.signs(MIRROR_SIGNS) and act_m.sign == (1.0, -1.0, -1.0, 1.0, -1.0)
    assert obs_m.size == env.observation_space.shape[0]
    joints = env_joint_mirror(env)
    base = env.get_wrapper_attr("obs_layout")["base_action"]
    x = np.arange(obs_m.size, dtype=float)
    np.testing.assert_array_equal(obs_m(x)[base], joints(x[base]))  # the observed base action is per joint
    env.close()
    env = _residual("torque")
    assert env_mirrors(env)[1] == joints
    env.close()


def _policy(obs_m, act_m, seed=0):
    th.manual_seed(seed)
    n, k = obs_m.size, act_m.size
    return MirrorPolicy(gym.spaces.Box(-np.inf, np.inf, (n,), np.float32), gym.spaces.Box(-1, 1, (k,), np.float32),
                        lambda _: 1e-3, obs_mirror=obs_m, action_mirror=act_m, net_arch=[32, 32])


def test_policy_is_equivariant_for_any_weights():
    obs_m = SignedPermutation((2, 1, 0, 3, 5, 4), (1.0, -1.0, 1.0, -1.0, -1.0, -1.0))
    act_m = SignedPermutation((1, 0, 2), (1.0, 1.0, -1.0))
    for seed in range(3):
        pol = _policy(obs_m, act_m, seed)
        with th.no_grad():
            pol.log_std.copy_(th.tensor([-1.0, -2.0, 0.5]))  # an asymmetric parameter: symmetrized in use
            o = th.randn(16, 6)
            d, dm = pol.get_distribution(o).distribution, pol.get_distribution(obs_m(o)).distribution
            th.testing.assert_close(dm.mean, act_m(d.mean), atol=1e-6, rtol=0)
            th.testing.assert_close(dm.stddev, d.stddev[:, list(act_m.index)], atol=1e-7, rtol=0)
            th.testing.assert_close(pol.predict_values(obs_m(o)), pol.predict_values(o), atol=1e-6, rtol=0)
            values, logp, _ = pol.evaluate_actions(o, d.mean)
            values_m, logp_m, _ = pol.evaluate_actions(obs_m(o), act_m(d.mean))
            th.testing.assert_close(logp_m, logp, atol=1e-5, rtol=0)  # mirrored actions are as likely
            th.testing.assert_close(values_m, values, atol=1e-6, rtol=0)
            a, _ = pol.predict(o.numpy(), deterministic=True)
            am, _ = pol.predict(obs_m(o).numpy(), deterministic=True)
            np.testing.assert_allclose(am, np.clip(act_m(d.mean).numpy(), -1, 1), atol=1e-6)
            np.testing.assert_allclose(am, act_m(a), atol=1e-6)
        assert not th.allclose(d.mean[:, 2], th.zeros(16))  # not equivariant by being trivially zero


def test_symmetric_statistics_commute_with_the_mirror():
    m = SignedPermutation((1, 0, 2), (-1.0, -1.0, -1.0))
    rms = MirrorRunningMeanStd(m, shape=(3,))
    x = np.random.default_rng(0).normal([1.0, 3.0, 2.0], [0.5, 2.0, 1.0], (200, 3))
    rms.update(x)
    rms.update(x[:50] * 2.0)
    norm = lambda v: (v - rms.mean) / np.sqrt(rms.var + 1e-8)
    np.testing.assert_allclose(norm(m(x)), m(norm(x)), atol=1e-12)
    assert abs(rms.mean[2]) < 1e-12 and rms.var[0] == pytest.approx(rms.var[1], rel=1e-12)
    with pytest.raises(ConfigError, match="observation mirror has 3 entries"):
        MirrorRunningMeanStd(m, shape=(4,))


def test_mismatched_mirrors_and_configs_are_refused():
    m3 = SignedPermutation.signs((1.0, -1.0, 1.0))
    with pytest.raises(ConfigError, match="action mirror has 3 entries; the action space has shape"):
        MirrorPolicy(gym.spaces.Box(-1, 1, (3,)), gym.spaces.Box(-1, 1, (2,)), lambda _: 1e-3, obs_mirror=m3,
                     action_mirror=m3)
    with pytest.raises(ConfigError, match="symmetric: true is for algo PPO"):
        load_config(find_config("sac_residual_ankle", "agents"), {"symmetric": True})


def test_the_shipped_symmetric_config_trains_a_mirror_policy(tmp_path):
    from hpe_agents.train import _model, env_mirrors_of, make_vec_env

    cfg = load_config(find_config("ppo_residual_ankle_task_sym", "agents"),
                      {"n_envs": 1, "vec_env": "dummy", "hyperparameters": {"n_steps": 64, "batch_size": 64}})
    assert cfg.symmetric
    mirrors = env_mirrors_of(cfg)
    venv = make_vec_env(cfg, 1, 0, None)
    model = _model(cfg, venv, tmp_path / "tb", mirrors)
    assert isinstance(model.policy, MirrorPolicy) and model.policy.action_mirror.sign == MIRROR_SIGNS
    path = tmp_path / "m.zip"
    model.save(path)
    loaded = PPO.load(path, device="cpu")
    o = th.randn(4, mirrors[0].size)
    with th.no_grad():
        th.testing.assert_close(loaded.policy.get_distribution(o).distribution.mean,
                                model.policy.get_distribution(o).distribution.mean)
    venv.close()


@pytest.mark.slow
def test_a_symmetric_run_from_scratch_resumes_symmetric(tmp_path):
    import pickle

    from hpe_agents.train import resume, train

    cfg = load_config(find_config("ppo_residual_ankle_task_sym", "agents"),
                      {"residual": None, "curriculum": None, "total_timesteps": 128, "n_envs": 1, "vec_env": "dummy",
                       "hyperparameters": {"n_steps": 64, "batch_size": 64, "n_epochs": 1},
                       "policy_kwargs": {"net_arch": [16]}, "eval": {"freq": 10_000, "n_episodes": 1},
                       "checkpoint_freq": 10_000})
    run = tmp_path / "run"
    train(cfg, run, progress_bar=False)  # the plain env: a per-joint action mirror
    m = resume(run, 64, progress_bar=False)
    assert m["timesteps"] >= 192
    model = PPO.load(run / "model.zip", device="cpu")
    assert isinstance(model.policy, MirrorPolicy) and model.policy.action_mirror.size == 21
    with open(run / "vecnormalize.pkl", "rb") as f:
        assert isinstance(pickle.load(f).obs_rms, MirrorRunningMeanStd)

"""RL agents: config validation, a tiny training run with save/load/evaluate, residual RL."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3")

from hpe_agents.config import load_config
from hpe_agents.residual import ResidualActionWrapper
from hpe_agents.train import resume, train
from humanoid_push_envs.apps.agents import main as agents_main
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation import PushScenario, evaluate

TINY = {"algo": "PPO", "env": {"id": "HumanoidPush/LIPM-v0", "kwargs": {"action_mode": "target"}},
        "total_timesteps": 256, "n_envs": 2, "hyperparameters": {"n_steps": 64, "batch_size": 64, "n_epochs": 1},
        "policy_kwargs": {"net_arch": [16]}, "eval": {"freq": 128, "n_episodes": 1}, "checkpoint_freq": 128}


def _write(tmp_path, data, name="c.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("patch,match", [
    ({"algo": "DQN"}, "algo='DQN'"),
    ({"learning_rate": 1e-3}, r"unknown key\(s\) \['learning_rate'\]"),
    ({"eval": {"freq": "often"}}, r"eval.freq must be int, got str"),
    ({"n_envs": 2.5}, "n_envs must be int"),
    ({"hyperparameters": {"n_stepz": 8}}, r"hyperparameters has unknown keys \['n_stepz'\]"),
    ({"normalize": {"observations": 1}}, "normalize.observations must be bool"),
    ({"residual": {"scale": 0.1}}, r"missing key\(s\) \['base_policy'\] in residual"),
    ({"torch_threads": 0}, r"torch_threads=0 must be an integer in \[1, 1024\]"),
    ({"torch_threads": 1.5}, "torch_threads must be int"),
])
def test_config_errors_name_the_key(tmp_path, patch, match):
    data = {**TINY, **patch}
    with pytest.raises(ConfigError, match=match):
        load_config(_write(tmp_path, data))


def test_missing_and_invalid_files(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "none.yaml")
    (tmp_path / "bad.yaml").write_text("algo: [PPO\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_config(tmp_path / "bad.yaml")


def test_shipped_configs_are_valid():
    from pathlib import Path

    configs = sorted(Path(__file__).parents[1].joinpath("configs", "agents").glob("*.yaml"))
    assert len(configs) >= 3
    for c in configs:
        load_config(c)


def test_tiny_training_save_load_evaluate_resume(tmp_path):
    import torch

    cfg = load_config(_write(tmp_path, {**TINY, "torch_threads": 1}))
    run = tmp_path / "run"
    before = torch.get_num_threads()
    try:
        torch.set_num_threads(2)
        m = train(cfg, run, progress_bar=False)
        assert torch.get_num_threads() == 1  # the learner's threads, as configured
    finally:
        torch.set_num_threads(before)
    assert m["timesteps"] >= 256 and m["env_steps_per_s"] > 0
    for f in ("model.zip", "vecnormalize.pkl", "config.yaml", "metrics.json", "eval/evaluations.npz"):
        assert (run / f).exists(), f
    assert list((run / "checkpoints").glob("*.zip")) and list((run / "tb").iterdir())
    with pytest.raises(ConfigError, match="already holds a trained model"):
        train(cfg, run, progress_bar=False)
    sc = PushScenario(env_id="HumanoidPush/LIPM-v0", env_kwargs={"action_mode": "target"}, settle_time=0.2)
    kw = dict(impulses=[5.0, 30.0], directions=[0.0], seeds=[0, 1], bisect=False, workers=1)
    r1 = evaluate(str(run), sc, **kw)
    r2 = evaluate(str(run / "model.zip"), sc, **kw)
    assert r1.records == r2.records  # deterministic for fixed seeds, by folder or by file
    assert len(r1.records) == 4 and not r1.records[-1].success  # 30 N·s is beyond any ankle strategy
    # A checkpoint is a policy too, with that checkpoint's own normalization statistics.
    import pickle

    from hpe_agents.policy import load_run, run_dir_of, saved_files

    ckpt = sorted((run / "checkpoints").glob("model_*_steps.zip"))[0]
    model_file, vec_file = saved_files(ckpt)
    assert run_dir_of(ckpt) == run and model_file == ckpt
    assert vec_file == ckpt.with_name(ckpt.name.replace("model_", "model_vecnormalize_")).with_suffix(".pkl")
    agent = load_run(ckpt)(None)
    np.testing.assert_array_equal(agent.obs_rms.mean, pickle.loads(vec_file.read_bytes()).obs_rms.mean)
    assert not np.array_equal(agent.obs_rms.mean, pickle.loads((run / "vecnormalize.pkl").read_bytes()).obs_rms.mean)
    assert len(evaluate(str(ckpt), sc, **kw).records) == 4
    m2 = resume(run, 128, progress_bar=False)
    assert m2["timesteps"] >= m["timesteps"] + 128 and len(m2["runs"]) == 2


def test_cli_train_and_evaluate(tmp_path, capsys):
    cfg = _write(tmp_path, TINY)
    assert agents_main(["train", str(cfg), "--out", str(tmp_path / "r"), "--no-progress"]) == 0
    assert "env steps/s with 2 envs" in capsys.readouterr().out
    rc = agents_main(["evaluate", str(tmp_path / "r"), "--directions", "0", "--seeds", "0", "--no-bisect",
                      "--impulses", "5", "--workers", "1", "--quiet", "--settle-time", "0.2"])
    assert rc == 0 and "success rate by impulse" in capsys.readouterr().out
    assert agents_main(["train", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "x")]) == 2


class ConstantBase:
    def __init__(self, value):
        self.value = value

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return np.full(2, self.value), state


def test_residual_applies_exactly_base_plus_scaled_residual():
    inner = gym.make("HumanoidPush/LIPM-v0", action_mode="target", push={"enabled": False})
    env = ResidualActionWrapper(inner, ConstantBase(0.25), scale=0.5, clip=0.6, base_in_obs=True)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (8,) and np.allclose(obs[6:], 0.25)
    for residual in ([0.2, -0.4], [1.0, -1.0]):
        r32 = np.array(residual, np.float32)
        _, _, _, _, info = env.step(r32)
        expected = 0.25 + 0.5 * np.clip(r32.astype(np.float64), -0.6, 0.6)
        np.testing.assert_array_equal(info["applied_action"], expected)
        np.testing.assert_array_equal(info["base_action"], [0.25, 0.25])
    # Same trajectory as applying the sum directly to a plain env.
    plain = gym.make("HumanoidPush/LIPM-v0", action_mode="target", push={"enabled": False})
    plain.reset(seed=0)
    env.reset(seed=0)
    for residual in ([0.2, -0.4], [0.1, 0.3]):
        r32 = np.array(residual, np.float32)
        o1, *_ = env.step(r32)
        o2, *_ = plain.step(0.25 + 0.5 * np.clip(r32.astype(np.float64), -0.6, 0.6))
        np.testing.assert_array_equal(o1[:6], o2)


def test_residual_env_through_gym_make_with_a_reference_policy():
    env = gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0",
                   base_policy="hpe_baselines.policies:pd_hold", residual_scale=0.1, action_mode="torque",
                   push={"enabled": False})
    obs, _ = env.reset(seed=0)
    assert obs.shape[0] == gym.make("HumanoidPush/Stand-v0").observation_space.shape[0] + 21
    for _ in range(100):  # zero residual: the PD hold alone stands
        obs, _, term, _, info = env.step(np.zeros(21, np.float32))
        assert not term
    np.testing.assert_allclose(info["applied_action"], info["base_action"])
    with pytest.raises(ConfigError, match="env_id"):
        gym.make("HumanoidPush/Residual-v0", env_id="CartPole-v1")


def test_tiny_sac_run(tmp_path):
    data = {**TINY, "algo": "SAC", "hyperparameters": {"learning_starts": 64, "batch_size": 32, "buffer_size": 1000}}
    cfg = load_config(_write(tmp_path, data))
    m = train(cfg, tmp_path / "sac", progress_bar=False)
    assert m["timesteps"] >= 256 and (tmp_path / "sac" / "model.zip").exists()
    sc = PushScenario(env_id="HumanoidPush/LIPM-v0", env_kwargs={"action_mode": "target"}, settle_time=0.2)
    r = evaluate(str(tmp_path / "sac"), sc, impulses=[5.0], directions=[0.0], seeds=[0], bisect=False, workers=1)
    assert len(r.records) == 1


def test_vec_envs_are_closed_when_learning_raises(tmp_path, monkeypatch):
    """Regression: a failing learn() used to leak the (subprocess) training envs."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    import hpe_agents.train as train_mod

    closed = []
    real_close = DummyVecEnv.close
    monkeypatch.setattr(DummyVecEnv, "close", lambda self: (closed.append(self), real_close(self))[1])

    def boom(*args, **kwargs):
        raise RuntimeError("learning failed")

    monkeypatch.setattr(train_mod, "_model", lambda *a, **k: type("M", (), {"num_timesteps": 0, "learn": boom})())
    cfg = load_config(_write(tmp_path, {**TINY, "vec_env": "dummy"}))
    with pytest.raises(RuntimeError, match="learning failed"):
        train_mod.train(cfg, tmp_path / "run", progress_bar=False)
    assert len(closed) >= 2  # the training and the evaluation envs


@pytest.mark.parametrize("algo,hyper", [("PPO", {"n_steps": 64, "batch_size": 64}),
                                        ("SAC", {"learning_starts": 64, "batch_size": 32, "buffer_size": 1000})])
def test_zero_init_starts_at_action_zero_with_the_configured_std(tmp_path, algo, hyper):
    """``zero_init``: the deterministic action is exactly 0 for any observation (a residual agent starts as its
    base), and the exploration std is exp(log_std_init) — for SAC, whose plain log-std head SB3 starts at random
    weights whatever ``log_std_init`` says, the head is flattened to it."""
    import torch
    from stable_baselines3.common.vec_env import DummyVecEnv

    from hpe_agents.train import _model

    cfg = load_config(_write(tmp_path, {**TINY, "algo": algo, "hyperparameters": hyper, "zero_init": True,
                                        "policy_kwargs": {"net_arch": [16], "log_std_init": -2.5}}))
    venv = DummyVecEnv([lambda: gym.make("HumanoidPush/LIPM-v0", action_mode="target")])
    try:
        model = _model(cfg, venv, tmp_path / "tb")
        obs = np.random.default_rng(0).normal(size=(5, *venv.observation_space.shape)).astype(np.float32) * 3
        action, _ = model.predict(obs, deterministic=True)
        assert np.array_equal(action, np.zeros_like(action))
        with torch.no_grad():
            t = torch.as_tensor(obs)
            if algo == "SAC":
                _, log_std, _ = model.actor.get_action_dist_params(t)
            else:
                log_std = model.policy.log_std.expand(5, -1)
        np.testing.assert_allclose(log_std.detach().numpy(), -2.5, atol=1e-7)
    finally:
        venv.close()


def test_sac_log_std_init_without_zero_init_is_refused(tmp_path):
    """SB3 ignores ``log_std_init`` for SAC without gSDE; a config relying on it is refused when a model is built."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    from hpe_agents.train import _model

    cfg = load_config(_write(tmp_path, {**TINY, "algo": "SAC", "hyperparameters": {"learning_starts": 64},
                                        "policy_kwargs": {"net_arch": [16], "log_std_init": -3.0}}))
    venv = DummyVecEnv([lambda: gym.make("HumanoidPush/LIPM-v0", action_mode="target")])
    try:
        with pytest.raises(ConfigError, match=r"policy_kwargs.log_std_init has no effect for SAC.*zero_init"):
            _model(cfg, venv, tmp_path / "tb")
    finally:
        venv.close()

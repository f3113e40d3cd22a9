"""Residual RL on the model-based bases (DBFC-VMC ankle, PR-MPC + DBFC stepping): a zero residual reproduces
each base exactly; the push-impulse curriculum; the shipped residual configs train, save, load and evaluate."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from hpe_agents.config import CurriculumSpec, load_config
from hpe_agents.curriculum import ImpulseCurriculum, impulse_range_at
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation.policies import policy_factory
from tests.helpers.symmetry import assert_mirror_symmetric_run

PUSH = {"impulse_range": (24.0, 24.0), "first_time": 0.3, "max_pushes": 1, "direction_deg": 0.0}


@pytest.mark.slow
@pytest.mark.parametrize("base", ["hpe_baselines.wbc.standing:ankle", "hpe_baselines.stepping.policy:prmpc_dbfc"])
def test_a_zero_residual_reproduces_the_base_exactly(base):
    """A 24 N·s push (the stepping base steps): the same torques and states, step for step."""
    plain = gym.make("HumanoidPush/Stand-v0", model="thesis72", push=PUSH)
    policy = policy_factory(base)(plain)
    res = gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0", base_policy=base,
                   residual_scale=0.1, model="thesis72", push=PUSH)
    obs, _ = plain.reset(seed=5)
    res.reset(seed=5)
    zero = np.zeros(21, np.float32)
    for _ in range(800):
        action, _ = policy.predict(obs)
        obs, _, term, _, _ = plain.step(action)
        _, _, term_r, _, info = res.step(zero)
        np.testing.assert_array_equal(info["applied_action"], np.clip(np.asarray(action, np.float64), -1, 1))
        np.testing.assert_array_equal(res.unwrapped.data.qpos, plain.unwrapped.data.qpos)
        assert term == term_r
        if term:
            break


def test_curriculum_moves_the_impulse_range_linearly_then_holds():
    spec = CurriculumSpec(impulse_start=[10.0, 20.0], impulse_end=[15.0, 30.0], fraction=0.5, every=100)
    assert impulse_range_at(spec, 0, 1000) == (10.0, 20.0)
    assert impulse_range_at(spec, 250, 1000) == (12.5, 25.0)
    assert impulse_range_at(spec, 500, 1000) == impulse_range_at(spec, 1000, 1000) == (15.0, 30.0)
    with pytest.raises(ConfigError, match=r"curriculum.impulse_start must be \[low, high\]"):
        CurriculumSpec(impulse_start=[20.0, 10.0])
    with pytest.raises(ConfigError, match="curriculum.fraction"):
        CurriculumSpec(fraction=0.0)


def test_curriculum_callback_sets_the_training_envs_push_range():
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    venv = DummyVecEnv([lambda: gym.make("HumanoidPush/LIPM-v0", action_mode="target")] * 2)
    spec = CurriculumSpec(impulse_start=[1.0, 2.0], impulse_end=[5.0, 10.0], fraction=1.0, every=64)
    cb = ImpulseCurriculum(spec, total_timesteps=512)
    PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=1, seed=0).learn(256, callback=cb)
    expected = impulse_range_at(spec, cb._last, 512)
    assert 0 < cb._last <= 256 and cb.current == expected
    assert all(c.impulse_range == expected for c in venv.get_attr("push_config"))
    with pytest.raises(ConfigError, match="push.impulse_range"):
        venv.envs[0].unwrapped.set_push_impulse_range((5.0, 1.0))


@pytest.mark.parametrize("name", ["ppo_residual_ankle", "sac_residual_ankle", "ppo_residual_stepping",
                                  "ppo_residual_ankle_50hz", "ppo_residual_stepping_50hz", "ppo_residual_ankle_task",
                                  "ppo_residual_ankle_task_dir", "ppo_residual_ankle_task_sym",
                                  "ppo_residual_stepping_task_sym", "ppo_residual_ankle_task_sym_p5"])
def test_shipped_residual_configs_name_model_based_bases(name):
    from humanoid_push_envs.core.config_files import find_config

    cfg = load_config(find_config(name, "agents"))
    assert cfg.residual is not None and cfg.residual.base_policy.startswith("hpe_baselines.")
    assert cfg.curriculum is not None and cfg.env.id == "HumanoidPush/Stand-v0"
    assert cfg.residual.period == (8 if "_50hz" in name or "_task" in name else 1)  # 50 Hz agents, 400 Hz env
    assert cfg.residual.space == ("task" if "_task" in name else "torque")
    policy_factory(cfg.residual.base_policy)  # the base resolves


_TINY_HYPERPARAMETERS = {"PPO": {"n_steps": 128, "batch_size": 64, "n_epochs": 1},
                         "SAC": {"learning_starts": 64, "batch_size": 32, "buffer_size": 1000}}


@pytest.mark.slow
@pytest.mark.parametrize("name,algo", [("ppo_residual_ankle", "PPO"), ("sac_residual_ankle", "SAC"),
                                       ("ppo_residual_stepping", "PPO"), ("ppo_residual_ankle_50hz", "PPO"),
                                       ("ppo_residual_ankle_task", "PPO"), ("ppo_residual_ankle_task_dir", "PPO"),
                                       ("ppo_residual_ankle_task_sym", "PPO"),
                                       ("ppo_residual_stepping_task_sym", "PPO")])
def test_tiny_residual_run_saves_loads_and_evaluates_deterministically(tmp_path, name, algo):
    from hpe_agents.train import train
    from humanoid_push_envs.core.config_files import find_config
    from humanoid_push_envs.evaluation import PushScenario, evaluate

    cfg = load_config(find_config(name, "agents"),
                      {"total_timesteps": 256, "n_envs": 1, "vec_env": "dummy",
                       "hyperparameters": _TINY_HYPERPARAMETERS[algo],
                       "eval": {"freq": 128, "n_episodes": 1}, "checkpoint_freq": 128,
                       "curriculum": {"impulse_start": [10.0, 20.0], "impulse_end": [15.0, 30.0], "every": 64}})
    assert cfg.algo == algo
    m = train(cfg, tmp_path / "run", progress_bar=False)
    assert m["period"] == cfg.residual.period  # an agent step of a 50 Hz residual is 8 env steps
    assert m["env_steps_per_s"] == pytest.approx(m["agent_steps_per_s"] * cfg.residual.period)
    if cfg.symmetric:  # mirror-symmetric statistics and closed loop (hpe_agents.symmetry)
        assert_mirror_symmetric_run(tmp_path / "run")
    sc = PushScenario(env_kwargs={"model": "thesis72"}, settle_time=0.3)
    kw = dict(impulses=[10.0], directions=[0.0], seeds=[0], bisect=False, workers=1)
    a, b = evaluate(str(tmp_path / "run"), sc, **kw), evaluate(str(tmp_path / "run"), sc, **kw)
    assert a.records == b.records and a.records[0].end_time > 0

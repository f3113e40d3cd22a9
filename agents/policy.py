"""Saved agents as policies: a training run folder (or its ``model.zip``) -> ``factory(env) -> policy``.

The policy normalizes observations with the run's saved VecNormalize statistics and acts
deterministically. For a residual run it rebuilds the base policy on the evaluation env and returns the
combined action, so a residual agent is evaluated on the plain env id like any other policy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hpe_agents.config import algorithm, load_config
from hpe_agents.residual import task_scales, task_seam
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.core.policy import as_policy, reset_policy
from humanoid_push_envs.evaluation.policies import policy_factory

MODEL_FILE, VECNORM_FILE, CONFIG_FILE = "model.zip", "vecnormalize.pkl", "config.yaml"


def run_dir_of(path: str | Path) -> Path:
    """The training run folder of ``path``: the folder itself, its ``model.zip``, or one of its checkpoints
    (``checkpoints/model_<N>_steps.zip``)."""
    p = Path(path)
    if p.is_dir() and (p / MODEL_FILE).exists():
        return p
    if p.suffix == ".zip" and p.exists():
        return p.parent.parent if p.parent.name == "checkpoints" else p.parent
    raise ConfigError(f"{path}: not a training run folder (with {MODEL_FILE}), a saved model .zip nor a checkpoint")


def saved_files(path: str | Path) -> tuple[Path, Path | None]:
    """(model file, its observation-normalization file or None) of a run folder, model or checkpoint."""
    p, run = Path(path), run_dir_of(path)
    if p.suffix == ".zip" and p.parent.name == "checkpoints":  # model_<N>_steps.zip: the same step's statistics
        vec = p.with_name(p.name.replace("model_", "model_vecnormalize_", 1)).with_suffix(".pkl")
        return p, vec if vec.exists() else None
    model = p if p.suffix == ".zip" else run / MODEL_FILE
    return model, (run / VECNORM_FILE) if (run / VECNORM_FILE).exists() else None


class SB3Policy:
    """A loaded SB3 model with its observation normalization; ``predict`` as in SB3."""

    def __init__(self, model, obs_rms=None, clip_obs: float = 10.0, epsilon: float = 1e-8):
        self.model, self.obs_rms, self.clip_obs, self.epsilon = model, obs_rms, clip_obs, epsilon

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        if self.obs_rms is None:
            return obs
        return np.clip((obs - self.obs_rms.mean) / np.sqrt(self.obs_rms.var + self.epsilon), -self.clip_obs,
                       self.clip_obs).astype(np.float32)

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        action, _ = self.model.predict(self.normalize(np.asarray(observation, dtype=np.float32)),
                                       deterministic=deterministic)
        return action, state


class ResidualPolicy:
    """base + scale · clip(agent residual) on the base env's observation (see hpe_agents.residual); the agent's
    residual is recomputed every ``period`` calls (from the episode's first) and held in between, as in training.
    With ``space="task"`` the residual goes to the base's task-space seam and the base's action is returned; the
    agent then observes the base's previous action (zeros at the episode's start), as in training."""

    def __init__(self, base, agent: SB3Policy, scale: float, clip: float, base_in_obs: bool, period: int = 1,
                 space: str = "torque", task_scale=None, action_shape: tuple = ()):
        self.base, self.agent, self.scale, self.clip, self.base_in_obs = as_policy(base), agent, scale, clip, \
            base_in_obs
        self.period, self.action_shape = period, action_shape  # the env's action shape (space "task")
        self.task = task_seam(self.base, space, task_scale)
        self.task_scale = task_scales(task_scale) if self.task is not None else None
        self._tick, self._residual, self._last = 0, None, None

    def reset(self) -> None:
        reset_policy(self.base)
        self._tick, self._residual, self._last = 0, None, None
        if self.task is not None:
            self.task.clear()

    def _agent(self, obs: np.ndarray, b: np.ndarray | None, deterministic: bool) -> np.ndarray:
        agent_obs = np.concatenate([obs, b]).astype(np.float32) if self.base_in_obs else obs
        r, _ = self.agent.predict(agent_obs, deterministic=deterministic)
        return np.clip(np.asarray(r, np.float64), -self.clip, self.clip)  # as the wrapper: float64, then clipped

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation, dtype=np.float32)
        if episode_start is not None and np.any(episode_start):
            self._tick, self._last = 0, None
        acts = self._tick % self.period == 0  # the episode's first tick included (reset and episode_start)
        self._tick += 1
        if self.task is not None:
            if acts:
                last = self._last if self._last is not None else np.zeros(self.action_shape)
                self.task.set(self.task_scale * self._agent(obs, last, deterministic))
            b, _ = self.base.predict(obs, episode_start=episode_start)
            self._last = np.asarray(b, dtype=np.float64)
            return b, state
        b, _ = self.base.predict(obs, episode_start=episode_start)
        b = np.asarray(b, dtype=np.float64)
        if acts:
            self._residual = self.scale * self._agent(obs, b, deterministic)
        return b + self._residual, state


def load_run(path: str | Path):
    """``factory(env) -> policy`` for a run folder, model file or checkpoint (with that checkpoint's
    normalization statistics)."""
    import torch

    # Inference of a small MLP: one thread; evaluation workers run side by side on the cores.
    torch.set_num_threads(1)
    cfg = load_config(run_dir_of(path) / CONFIG_FILE)
    model_file, vec_file = saved_files(path)
    model = algorithm(cfg.algo).load(model_file, device="cpu")
    obs_rms = None
    if vec_file is not None and cfg.normalize.observations:
        import pickle

        with open(vec_file, "rb") as f:
            obs_rms = pickle.load(f).obs_rms
    agent = SB3Policy(model, obs_rms, cfg.normalize.clip_obs)
    if cfg.residual is None:
        return lambda env: agent

    def factory(env):
        r = cfg.residual
        return ResidualPolicy(policy_factory(r.base_policy)(env), agent, r.scale, r.clip, r.base_in_obs, r.period,
                              r.space, r.task_scale, env.action_space.shape)

    return factory


def saved_run_source(spec: str):
    """Policy source (entry point ``humanoid_push_envs.policy_sources: sb3_run``): an existing run folder, saved
    ``.zip`` or checkpoint becomes :func:`load_run`'s factory; any other string is not ours (``None``)."""
    p = Path(spec)
    if p.exists() and (p.is_dir() or p.suffix == ".zip"):
        return load_run(p)
    return None

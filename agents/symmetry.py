"""A left-right mirror-equivariant PPO policy: exactly symmetric agents on the (exactly symmetric) humanoid.

The suite's humanoid and its physics are mirror symmetric to rounding (``tests/test_symmetry.py``: mirroring the
start, a push and every action mirrors the whole trajectory, qpos and qvel to 1e-12 after 0.75 s). An
unconstrained MLP policy is not, and PPO's run-to-run spread shows up as a policy that is, say, +11 % at 90° and
-10 % at 270°. With M_o, M_a the observation and action mirrors (:mod:`humanoid_push_envs.symmetry`, involutions)
and f the network,

    mean(o) = (f(o) + M_a f(M_o o)) / 2,    V(o) = (v(o) + v(M_o o)) / 2,    log_std_i = (log_std_i + log_std_i') / 2

(i' the action entry i mirrors onto), so mean(M_o o) = M_a mean(o) and V(M_o o) = V(o) for every parameter
value: the policy is equivariant by construction, where a mirror loss (Yu, Turk & Liu 2018, "Learning Symmetric and
Low-Energy Locomotion") or mirrored data augmentation (Mittal et al. 2024, "Symmetry Considerations for Learning
Task Symmetric Robot Policies") only push it towards that; and every sample teaches both sides.
The observation normalization must commute with M_o for this to hold on the raw observation:
:class:`MirrorRunningMeanStd` updates its statistics with each batch and its mirror, so the means of sign-flipped
entries are zero and the variances of mirrored pairs equal, and then normalize(M_o o) = M_o normalize(o).

Training config: ``symmetric: true`` (PPO with ``MlpPolicy``; :mod:`hpe_agents.train`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.distributions import DiagGaussianDistribution, Distribution
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.type_aliases import PyTorchObs

from hpe_agents.residual import ResidualActionWrapper
from hpe_baselines.wbc.task_residual import MIRROR_SIGNS
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.symmetry import SignedPermutation, env_joint_mirror, observation_mirror


def env_mirrors(env: Any) -> tuple[SignedPermutation, SignedPermutation]:
    """(observation mirror, action mirror) of a suite env, plain or wrapped for residual RL (a task-space
    residual mirrors as C̈_xy a vector and Ḣ a pseudovector; every other action is per joint)."""
    obs = observation_mirror(env)
    e = env
    while e is not None and not isinstance(e, ResidualActionWrapper):
        e = getattr(e, "env", None)
    if e is not None and e.task is not None:
        return obs, SignedPermutation.signs(MIRROR_SIGNS)
    return obs, env_joint_mirror(env)


class MirrorRunningMeanStd(RunningMeanStd):
    """VecNormalize's running statistics, updated with every batch and its mirror (symmetric by construction)."""

    def __init__(self, mirror: SignedPermutation, epsilon: float = 1e-4, shape: tuple[int, ...] = ()):
        super().__init__(epsilon, shape)
        if shape != (mirror.size,):
            raise ConfigError(f"the observation mirror has {mirror.size} entries; the observation shape is {shape}")
        self.mirror = mirror

    def update(self, arr: np.ndarray) -> None:
        super().update(np.concatenate([arr, self.mirror(arr)], axis=0))


class MirrorPolicy(ActorCriticPolicy):
    """SB3's MLP actor-critic made mirror-equivariant (module docstring); ``obs_mirror`` and ``action_mirror``
    are the env's :class:`SignedPermutation` maps (:func:`env_mirrors`). Box actions with a diagonal Gaussian
    (no gSDE) only."""

    _obs_index: th.Tensor
    _obs_sign: th.Tensor
    _act_index: th.Tensor
    _act_sign: th.Tensor

    def __init__(self, observation_space, action_space, lr_schedule, obs_mirror: SignedPermutation,
                 action_mirror: SignedPermutation, **kwargs):
        super().__init__(observation_space, action_space, lr_schedule, **kwargs)
        if not isinstance(self.action_dist, DiagGaussianDistribution):
            raise ConfigError("symmetric policies need Box actions with a diagonal Gaussian (no use_sde)")
        for name, m, space in (("observation", obs_mirror, observation_space), ("action", action_mirror,
                                                                                action_space)):
            if space.shape != (m.size,):
                raise ConfigError(f"the {name} mirror has {m.size} entries; the {name} space has shape {space.shape}")
        self.obs_mirror, self.action_mirror = obs_mirror, action_mirror
        self.register_buffer("_obs_index", th.as_tensor(obs_mirror.index, dtype=th.long))
        self.register_buffer("_obs_sign", th.as_tensor(obs_mirror.sign, dtype=th.float32))
        self.register_buffer("_act_index", th.as_tensor(action_mirror.index, dtype=th.long))
        self.register_buffer("_act_sign", th.as_tensor(action_mirror.sign, dtype=th.float32))

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "obs_mirror": self.obs_mirror,
                "action_mirror": self.action_mirror}

    def _both(self, obs: PyTorchObs) -> th.Tensor:
        """The batch and its mirror, stacked (2n, ...): what :meth:`_distribution` and :meth:`_values` take."""
        if not isinstance(obs, th.Tensor):
            raise ConfigError("symmetric policies need a flat Box observation, not a dict")
        obs = obs.float()
        return th.cat([obs, obs[:, self._obs_index] * self._obs_sign], dim=0)

    def _distribution(self, both: th.Tensor) -> Distribution:
        n = both.shape[0] // 2
        features = super().extract_features(both, self.pi_features_extractor)
        f = self.action_net(self.mlp_extractor.forward_actor(features))  # type: ignore[arg-type]
        mean = 0.5 * (f[:n] + f[n:][:, self._act_index] * self._act_sign)
        log_std = 0.5 * (self.log_std + self.log_std[self._act_index])
        return self.action_dist.proba_distribution(mean, log_std)

    def _values(self, both: th.Tensor) -> th.Tensor:
        n = both.shape[0] // 2
        features = super().extract_features(both, self.vf_features_extractor)
        v = self.value_net(self.mlp_extractor.forward_critic(features))  # type: ignore[arg-type]
        return 0.5 * (v[:n] + v[n:])

    def forward(self, obs: th.Tensor, deterministic: bool = False) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        both = self._both(obs)
        distribution = self._distribution(both)
        actions = distribution.get_actions(deterministic=deterministic)
        log_prob = distribution.log_prob(actions)
        return actions.reshape((-1, *self.action_space.shape)), self._values(both), log_prob  # type: ignore[misc]

    def evaluate_actions(self, obs: PyTorchObs, actions: th.Tensor) -> tuple[th.Tensor, th.Tensor, th.Tensor | None]:
        both = self._both(obs)
        distribution = self._distribution(both)
        return self._values(both), distribution.log_prob(actions), distribution.entropy()

    def get_distribution(self, obs: PyTorchObs) -> Distribution:
        return self._distribution(self._both(obs))

    def predict_values(self, obs: PyTorchObs) -> th.Tensor:
        return self._values(self._both(obs))

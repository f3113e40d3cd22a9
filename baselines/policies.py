"""Reference policies by name, as factories ``f(env) -> policy`` for the evaluation protocol.

    hpe-eval --policy baselines.policies:pd_hold ...
    hpe-eval --policy baselines.policies:zero_torque ...
"""

from __future__ import annotations

import numpy as np

from baselines.pd_hold import JointPDHoldPolicy


class ZeroPolicy:
    """Always the zero action: zero torque in ``"torque"`` mode (the floor of every comparison)."""

    def __init__(self, shape: tuple[int, ...]):
        self.shape = shape

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation)
        shape = self.shape if obs.ndim == 1 else (obs.shape[0], *self.shape)
        return np.zeros(shape, np.float32), state


def zero_torque(env) -> ZeroPolicy:
    return ZeroPolicy(env.action_space.shape)


def pd_hold(env) -> JointPDHoldPolicy:
    return JointPDHoldPolicy.from_env(env)


def capture_point(env):
    """The analytic ankle-strategy controller of the LIPM envs (capture-point COP feedback)."""
    from baselines.simple_models.policies import CapturePointPolicy

    return CapturePointPolicy.from_env(env)


class AdaptedPolicy:
    """A torque-space policy driving a ``action_mode="hydraulic"`` env through the action adapter.

    ``torque_policy`` outputs torque-mode actions (a ∈ [-1, 1]^n, τ = a τ_max); ``predict`` returns valve commands.
    """

    def __init__(self, env, torque_policy):
        from humanoid_push_envs.adapter import HydraulicAdapter

        u = env.unwrapped
        self.policy, self.layout, self.limits = torque_policy, u.obs_layout, u.desc.torque_limits
        self.adapter = HydraulicAdapter(u.desc, getattr(u.actuator, "params", None), dt=u.control_dt)

    def reset(self):
        self.adapter.reset()
        if hasattr(self.policy, "reset"):
            self.policy.reset()

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        a, state = self.policy.predict(observation, state, episode_start, deterministic)
        cmd = self.adapter.command_from_observation(np.clip(a, -1, 1) * self.limits, observation, self.layout)
        return cmd.valve.astype(np.float32), state


def pd_hold_hydraulic(env) -> AdaptedPolicy:
    """The joint-PD hold (torque mode) through the hydraulic action adapter."""
    from baselines.pd_hold import JointPDHoldPolicy

    u = env.unwrapped
    torque_view = JointPDHoldPolicy(u.desc.home_qpos[7:], u.desc.torque_limits, u.obs_layout["joint_pos"],
                                    u.obs_layout["joint_vel"], u.control_dt)
    return AdaptedPolicy(env, torque_view)

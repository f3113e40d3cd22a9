"""Joint-PD hold: the simplest standing policy, and the floor every controller is compared with.

τ = Kp (q_home - q) - Kd q̇, clipped to the torque limits and returned as a normalized ``"torque"``-mode
action (a = τ / τ_max). Joint velocities come from the observation when the env senses them, else from a
backward difference of joint angles over one control period (the robot had no velocity sensors).
In ``"pd"`` mode the same hold is simply the zero action (the env's servo tracks the home pose).
"""

from __future__ import annotations

import numpy as np

from humanoid_push_envs.core.errors import ConfigError


class JointPDHoldPolicy:
    """Hold the home pose with joint PD. ``predict`` has the stable-baselines3 signature.

    Args:
        home: home joint angles (n,), rad.
        torque_limits: τ_max per joint (n,), N·m.
        joint_pos: observation slice of the joint angles; joint_vel: slice of the joint speeds or None.
        control_dt: control period (s), for the finite-difference speed.
        kp: stiffness (n,) N·m/rad or scalar; default τ_max / 0.15 rad.
        kd: damping (n,) N·m·s/rad or scalar; default kp / 25 s⁻¹.
        action_mode: ``"torque"`` (default) or ``"pd"`` (returns zeros).
    """

    def __init__(self, home, torque_limits, joint_pos: slice, joint_vel: slice | None, control_dt: float,
                 kp=None, kd=None, action_mode: str = "torque"):
        self.home = np.asarray(home, dtype=float)
        self.limits = np.asarray(torque_limits, dtype=float)
        n = self.home.shape[0]
        if self.limits.shape != (n,):
            raise ConfigError(f"torque_limits must have shape ({n},), got {self.limits.shape}")
        self.kp = self.limits / 0.15 if kp is None else np.broadcast_to(np.asarray(kp, float), (n,)).copy()
        self.kd = self.kp / 25.0 if kd is None else np.broadcast_to(np.asarray(kd, float), (n,)).copy()
        if action_mode not in ("torque", "pd"):
            raise ConfigError(f"action_mode={action_mode!r}; JointPDHoldPolicy supports 'torque' and 'pd'")
        self.action_mode = action_mode
        self.joint_pos, self.joint_vel, self.dt = joint_pos, joint_vel, float(control_dt)
        self._prev_q: np.ndarray | None = None

    @classmethod
    def from_env(cls, env, **kwargs) -> JointPDHoldPolicy:
        """Build from a (possibly wrapped) HumanoidPush MuJoCo env."""
        u = env.unwrapped
        layout = u.obs_layout
        vel = layout["joint_vel"] if "joint_vel" in layout else None
        return cls(u.desc.home_qpos[7:], u.desc.torque_limits, layout["joint_pos"], vel, u.control_dt,
                   action_mode=u.action_mode, **kwargs)

    def reset(self) -> None:
        self._prev_q = None

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        """Return ``(action, state)`` for one observation (n_obs,) or a batch (b, n_obs)."""
        obs = np.asarray(observation, dtype=float)
        if episode_start is not None and np.any(episode_start):
            self._prev_q = None
        q = obs[..., self.joint_pos]
        if self.action_mode == "pd":
            return np.zeros(q.shape, dtype=np.float32), state
        if self.joint_vel is not None:
            qd = obs[..., self.joint_vel]
        else:
            qd = np.zeros_like(q) if self._prev_q is None or self._prev_q.shape != q.shape else \
                (q - self._prev_q) / self.dt
            self._prev_q = q.copy()
        tau = self.kp * (self.home - q) - self.kd * qd
        return np.clip(tau / self.limits, -1.0, 1.0).astype(np.float32), state

    __call__ = lambda self, obs: self.predict(obs)[0]

"""Analytic policies for the simple-model envs."""

from __future__ import annotations

import numpy as np

from humanoid_push_envs.core.capture import capture_point
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.envs.lipm_base import SimpleModelPushEnv


class CapturePointPolicy:
    """Ankle strategy on ``HumanoidPush/LIPM-v0``: COP x_c = clip(c + k (ξ − c)) over the support box, ξ the
    capture point, c the support centre (recovers every state inside Eq. 3.15 for k > 1 and an unlimited COP
    rate). Works in both action modes; ``predict`` has the SB3 signature."""

    def __init__(self, omega: float, lim: tuple, action_mode: str, max_cop_rate: float, dt: float,
                 gain: float = 3.0, n_action: int = 2):
        if gain <= 1:
            raise ConfigError(f"gain={gain} must be > 1")
        self.omega, self.lim, self.mode = omega, lim, action_mode
        self.rate, self.dt, self.gain, self.n = max_cop_rate, dt, gain, n_action

    @classmethod
    def from_env(cls, env, gain: float = 3.0) -> CapturePointPolicy:
        u = env.unwrapped
        if not isinstance(u, SimpleModelPushEnv):
            raise ConfigError(f"CapturePointPolicy needs a HumanoidPush LIPM env, got {type(u).__name__}")
        return cls(u.omega, u.support_limits, u.action_mode, u.max_cop_rate, u.control_dt, gain,
                   int(np.prod(u.action_space.shape or (2,))))

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        o = np.asarray(observation, dtype=float)
        a = np.zeros(self.n, np.float32)
        for i in (0, 1):
            lo, hi = self.lim[i]
            c = 0.5 * (lo + hi)
            xi = capture_point(float(o[i]), float(o[2 + i]), self.omega)
            target = min(hi, max(lo, c + self.gain * (xi - c)))
            if self.mode == "target":
                a[i] = 2 * (target - lo) / (hi - lo) - 1
            else:
                a[i] = np.clip((target - o[4 + i]) / self.dt / self.rate, -1, 1)
        return a, state

"""A batched ``HumanoidPush/LIPM-v0``: N point-mass envs stepped together in numpy (a Gymnasium ``VectorEnv``).

Same dynamics, pushes, rewards, fall rule and random draws as N copies of :class:`LIPMEnv` in a
``SyncVectorEnv`` (sub-env i seeded with seed + i, next-step autoreset, truncation after
``episode_length_s``): trajectories agree to rounding (tested). Each env owns its generator; pushes start and
end rarely, so only those events loop over envs.

    envs = LIPMVectorEnv(num_envs=1024, action_mode="target")
    obs, info = envs.reset(seed=0)
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv

from humanoid_push_envs.core.capture import capture_point
from humanoid_push_envs.core.errors import ActionError, check_range
from humanoid_push_envs.envs.lipm_envs import LIPMEnv


class LIPMVectorEnv(VectorEnv):
    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 64, episode_length_s: float = 5.0, **kwargs):
        self.num_envs = int(check_range("num_envs", num_envs, 1, 1e7))
        self.single = LIPMEnv(**kwargs)  # validates the kwargs and holds the discrete model
        e = self.single
        self.max_steps = max(1, int(round(check_range("episode_length_s", episode_length_s, 0.0, 1e5,
                                                      lo_open=True) / e.control_dt)))
        self.single_observation_space, self.single_action_space = e.observation_space, e.action_space
        self.observation_space = gym.vector.utils.batch_space(e.observation_space, self.num_envs)
        self.action_space = gym.vector.utils.batch_space(e.action_space, self.num_envs)
        n = self.num_envs
        self._lo = np.array([lim[0] for lim in e.support_limits])
        self._hi = np.array([lim[1] for lim in e.support_limits])
        self._x = np.zeros((n, 2))
        self._v = np.zeros((n, 2))
        self._c = np.zeros((n, 2))
        self._t = np.zeros(n)
        self._steps = np.zeros(n, dtype=int)
        self._done = np.zeros(n, dtype=bool)
        cfg = e.push_config
        self._next = np.full(n, math.inf)
        self._active = np.zeros(n, dtype=bool)
        self._start = np.zeros(n)
        self._J = np.zeros(n)
        self._dir = np.zeros((n, 2))
        self._count = np.zeros(n, dtype=int)
        self._cfg = cfg
        self._rngs = [seeding.np_random(None)[0] for _ in range(n)]

    # --- per-env pieces -----------------------------------------------------------------------------
    def _reset_envs(self, idx: np.ndarray, seed: int | None) -> None:
        s, cfg = self.single.reset_noise_scale, self._cfg
        for i in idx:
            if seed is not None:
                self._rngs[i] = seeding.np_random(seed + int(i))[0]
            rng = self._rngs[i]
            if s > 0:
                self._x[i] = rng.uniform(-s, s, 2)
                self._v[i] = s * rng.standard_normal(2)
            else:
                self._x[i] = self._v[i] = 0.0
        self._c[idx] = 0.0
        self._t[idx] = 0.0
        self._steps[idx] = 0
        self._active[idx] = False
        self._count[idx] = 0
        self._next[idx] = cfg.first_time if cfg.enabled and (cfg.max_pushes is None or cfg.max_pushes > 0) \
            else math.inf

    def _push_accel(self, live: np.ndarray) -> np.ndarray:
        """Mean push acceleration over this step (N, 2) for the ``live`` envs, with LIPMEnv's order of draws."""
        cfg, dt, t = self._cfg, self.single.control_dt, self._t
        acc = np.zeros((self.num_envs, 2))
        begin = live & ~self._active & (t + dt > self._next)
        for i in np.flatnonzero(begin):
            rng = self._rngs[i]
            self._J[i] = rng.uniform(*cfg.impulse_range)
            ang = math.radians(rng.uniform(0.0, 360.0) if cfg.direction_deg is None else cfg.direction_deg)
            self._dir[i] = (math.cos(ang), math.sin(ang))
            self._start[i], self._active[i] = self._next[i], True
            self._count[i] += 1
        act = np.flatnonzero(self._active & live)
        if act.size == 0:
            return acc
        D = cfg.duration
        a = np.clip(t[act] - self._start[act], 0.0, D)
        b = np.clip(t[act] + dt - self._start[act], 0.0, D)
        J = self._J[act]
        if cfg.shape == "rect":
            j = J * (b - a) / D
        else:
            w = math.pi / D
            j = 0.5 * J * (np.cos(w * a) - np.cos(w * b))
        acc[act] = self._dir[act] * (j / dt / self.single.params.mass)[:, None]
        for k, i in enumerate(act):
            if t[i] + dt >= self._start[i] + D - 1e-12:
                self._active[i] = False
                gap = self._rngs[i].uniform(*cfg.interval_range)
                more = cfg.max_pushes is None or self._count[i] < cfg.max_pushes
                self._next[i] = self._start[i] + D + gap if more else math.inf
        return acc

    # --- VectorEnv API ---------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._reset_envs(np.arange(self.num_envs), seed)
        self._done[:] = False
        return self._obs(), {}

    def step(self, actions):
        a = np.array(actions, dtype=np.float64)
        if a.shape != (self.num_envs, 2):
            raise ActionError(f"actions have shape {a.shape}; expected ({self.num_envs}, 2)")
        if not np.all(np.isfinite(a)):
            raise ActionError("actions contain NaN or inf")
        np.clip(a, -1.0, 1.0, out=a)
        e, dt = self.single, self.single.control_dt
        restart = np.flatnonzero(self._done)
        live = ~self._done  # next-step autoreset: envs that ended are reset and not stepped
        if restart.size:
            self._reset_envs(restart, None)
        r, lo, hi = e.max_cop_rate, self._lo, self._hi
        if e.action_mode == "rate":
            u = a * r
        else:
            u = np.clip((lo + (a + 1.0) * 0.5 * (hi - lo) - self._c) / dt, -r, r)
        u = np.minimum((hi - self._c) / dt, np.maximum((lo - self._c) / dt, u))
        acc = self._push_accel(live)
        x, v, c = self._x, self._v, self._c
        keep = live[:, None]
        self._x = np.where(keep, e._a00 * x + e._a01 * v + e._a02 * c + e._b00 * u + e._b01 * acc, x)
        self._v = np.where(keep, e._a10 * x + e._a11 * v + e._a12 * c + e._b10 * u + e._b11 * acc, v)
        self._c = np.where(keep, np.minimum(hi, np.maximum(lo, c + u * dt)), c)
        self._t += dt * live
        self._steps += live
        xi = capture_point(self._x, self._v, e.omega)
        w = e.reward_weights
        reward = w["alive"] - w["capture_point"] * np.sum(xi * xi, axis=1) - w["effort"] * np.mean(a * a, axis=1)
        terminated = np.any((xi <= lo) | (xi >= hi), axis=1)
        truncated = self._steps >= self.max_steps  # as TimeLimit: also on a terminating last step
        obs = self._obs()
        if restart.size:  # next-step autoreset: the step after an episode end returns the reset observation
            reward[restart], terminated[restart], truncated[restart] = 0.0, False, False
        self._done = terminated | truncated
        return obs, reward, terminated, truncated, {"capture_point": xi}

    def _obs(self) -> np.ndarray:
        return np.concatenate([self._x, self._v, self._c], axis=1).astype(np.float32)

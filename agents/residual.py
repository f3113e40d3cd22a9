"""Residual RL: the applied action is base_action + scale · clip(residual, ±clip).

With ``period`` k > 1 the agent acts every k env steps (its residual held over them) while the base acts at every
env step: the agent's step runs k env steps, its reward is their sum, its observation the last one's, and it ends
at the first env step that ends the episode (``info["env_steps"]`` says how many ran). A residual at the env's
400 Hz gives an agent with γ = 0.99 a 0.25 s horizon, shorter than a push recovery; k = 8 gives 2 s at 50 Hz.

The base is any policy with the stable-baselines3 ``predict`` signature (the model-based reference policies,
the joint-PD hold, the analytic LIPM controller), given as an object or as ``"module:attribute"`` resolved
by the evaluation's policy rules. The env still clips the sum to its action bounds (and says so in
``info["action_clipped"]``). Reachable from ``gym.make``::

    gym.make("HumanoidPush/Residual-v0", env_id="HumanoidPush/Stand-v0",
             base_policy="hpe_baselines.policies:pd_hold", residual_scale=0.2, action_mode="pd")

``space="task"``: the residual is not added to the action but to the base's desired centroidal motion
(:mod:`hpe_baselines.wbc.task_residual`: C̈_des,xy and Ḣ_des, SI units), ``task_scale · clip(residual)``, for any
base with a ``task_residual`` (the DBFC policies); the applied action is the base's. The base then has to act
after the residual is known, so it runs once per env step inside :meth:`step`, and the observed base action
(``base_in_obs``) is the one applied at the previous env step (zeros after a reset).
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from hpe_agents.config import RESIDUAL_SPACES, check_period
from hpe_baselines.wbc.task_residual import DEFAULT_SCALE, LIMITS, NAMES
from humanoid_push_envs.core.errors import ConfigError, PolicyError, check_choice, check_range
from humanoid_push_envs.core.policy import as_policy, reset_policy
from humanoid_push_envs.envs.actions import validate_action
from humanoid_push_envs.evaluation.policies import policy_factory


class ResidualActionWrapper(gym.Wrapper):
    """Wrap ``env`` so that the agent outputs a residual on top of ``base_policy``.

    Args:
        env: the env the combined action is applied to.
        base_policy: an object with SB3 ``predict``, a callable obs -> action, or ``"module:attribute"``.
        scale: residual scale (action units per unit residual).
        clip: the residual is clipped to ±clip before scaling.
        base_in_obs: append the base action to the observation.
        period: env steps per agent step (the residual is held over them; the base acts at every one).
        space: ``"torque"`` (added to the action) or ``"task"`` (added to the base's C̈_des and Ḣ_des).
        task_scale: with ``space="task"``, SI units per unit residual, (5,); None: ``task_residual.DEFAULT_SCALE``.
        penalty: w ≥ 0; every env step's reward loses w · mean(r²) of the clipped residual r (training only; the
            usual residual-RL regularizer: a residual that buys nothing decays to zero instead of drifting, so the
            combined policy stays the base where the base suffices).
        rate_penalty: w ≥ 0; every agent step's reward loses w · mean((r - r_prev)²), r_prev the previous agent
            step's clipped residual (zero after a reset): the legged-RL action-rate term, against a residual that
            chatters from one agent step to the next (training only). ``info["residual_penalty"]``: the agent
            step's two penalties together.
        penalty_gate: None, or s > 0 (m): the ``penalty`` of each env step is weighted by exp(-(|ξ - c| / s)²), ξ the
            capture point and c the midpoint of the soles after that step (the Stand reward's balance term, from the
            simulation's state: training only), so that a residual costs its full price where the base already
            balances and nothing once a push has moved ξ away: the price against an offset at rest without one
            against the large residual a large push needs. MuJoCo humanoid envs only.
    """

    def __init__(self, env: gym.Env, base_policy, scale: float = 0.2, clip: float = 1.0, base_in_obs: bool = True,
                 period: int = 1, space: str = "torque", task_scale=None, penalty: float = 0.0,
                 rate_penalty: float = 0.0, penalty_gate: float | None = None):
        super().__init__(env)
        self.penalty = check_range("residual_penalty", penalty, 0.0, 100.0)
        self.penalty_gate = check_gate(env, penalty_gate)
        self.rate_penalty = check_range("residual_rate_penalty", rate_penalty, 0.0, 100.0)
        self.period = check_period(period)
        self.space = check_choice("residual_space", space, RESIDUAL_SPACES)
        self.base = as_policy(policy_factory(base_policy)(env))
        self.task = task_seam(self.base, space, task_scale)
        self.task_scale = task_scales(task_scale) if self.task is not None else None
        self.scale = check_range("residual_scale", scale, 0.0, 10.0)
        self.clip = check_range("residual_clip", clip, 0.0, 10.0, lo_open=True)
        if not isinstance(base_in_obs, bool):
            raise ConfigError(f"base_in_obs must be True or False, got {base_in_obs!r}")
        self.base_in_obs = base_in_obs
        acts = env.action_space
        if not isinstance(acts, gym.spaces.Box):
            raise ConfigError("residual RL needs a Box action space")
        shape = acts.shape if self.task is None else (self.task.size,)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape, np.float32)
        self._last_residual = np.zeros(shape)
        if base_in_obs:
            o = env.observation_space
            if not isinstance(o, gym.spaces.Box):
                raise ConfigError("residual RL with base_in_obs needs a Box observation space")
            self.observation_space = gym.spaces.Box(np.concatenate([o.low, acts.low]).astype(np.float32),
                                                    np.concatenate([o.high, acts.high]).astype(np.float32),
                                                    dtype=np.float32)
        self._base_action = np.zeros(acts.shape)
        self._raw_obs = None
        inner = env.get_wrapper_attr("obs_layout")
        #: The observation's groups: the wrapped env's, then ``base_action`` when it is observed.
        self.obs_layout = inner.extended("base_action", acts.shape[0]) if base_in_obs else inner
        self._state = None
        self._first = True

    def _base(self, obs) -> np.ndarray:
        a, self._state = self.base.predict(obs, state=self._state, episode_start=np.array([self._first]),
                                           deterministic=True)
        self._first = False
        a = np.asarray(a, dtype=np.float64)
        if a.shape != self.env.action_space.shape or not np.all(np.isfinite(a)):
            raise PolicyError(f"base policy returned an invalid action {a!r}; expected shape "
                              f"{self.env.action_space.shape}, finite")
        return a

    def _obs(self, obs):
        if self.task is None:
            self._base_action = self._base(obs)
        else:  # the base acts in step(), once the residual is known; observed: its last applied action
            self._raw_obs = obs
        if self.base_in_obs:
            return np.concatenate([obs, self._base_action]).astype(np.float32)
        return obs

    def reset(self, **kwargs):
        self._state, self._first = None, True
        self._last_residual = np.zeros_like(self._last_residual)
        reset_policy(self.base)
        if self.task is not None:
            self.task.clear()
            self._base_action = np.zeros_like(self._base_action)
        obs, info = self.env.reset(**kwargs)
        return self._obs(obs), info

    def _residual(self, residual) -> np.ndarray:
        """The residual, checked by the envs' action rule (shape, real, finite) and clipped to ±clip."""
        r, _ = validate_action(residual, self.action_space.shape or (), low=-self.clip, high=self.clip)
        return r

    def combine(self, residual) -> np.ndarray:
        """base + scale · clip(residual, ±clip), for the current base action (torque space)."""
        if self.task is not None:
            raise ConfigError("combine() is the torque-space rule; with space='task' the base applies the residual")
        return self._base_action + self.scale * self._residual(residual)

    def step(self, residual):
        r = self._residual(residual)
        if self.task is not None:
            self.task.set(self.task_scale * r)
        cost = self.penalty * float(r @ r) / r.size  # per env step: w · mean(r²) of the clipped residual
        dr = r - self._last_residual
        self._last_residual = r
        rate_cost = self.rate_penalty * float(dr @ dr) / r.size  # per agent step
        total, charged = 0.0, rate_cost
        for k in range(1, self.period + 1):
            if self.task is None:
                base = self._base_action.copy()
                applied = base + self.scale * r
            else:
                base = applied = self._base_action = self._base(self._raw_obs)
            obs, reward, terminated, truncated, info = self.env.step(applied)
            total += float(reward)
            charged += cost * self._gate(info) if cost else 0.0
            obs = self._obs(obs)
            if terminated or truncated:
                break
        info["base_action"], info["residual_action"], info["applied_action"] = base, r, applied
        info["env_steps"], info["residual_penalty"] = k, charged
        return obs, total - charged, terminated, truncated, info

    def _gate(self, info: dict) -> float:
        """exp(-(|ξ - c| / s)²) after the env step just taken (1 without ``penalty_gate``, or after a diverged
        step, whose state is not finite)."""
        if self.penalty_gate is None or info.get("physics_diverged"):
            return 1.0
        s = self.penalty_gate
        # a HumanoidPushEnv's physics (checked at construction), read each time: an env may rebuild it on reset
        physics = self.env.unwrapped.physics  # type: ignore[attr-defined]
        ex, ey = physics.step_state().capture_offset()
        return math.exp(-(ex * ex + ey * ey) / (s * s))


def check_gate(env: gym.Env, penalty_gate) -> float | None:
    """``penalty_gate`` checked: None, or 0 < s ≤ 1 m on an env with a
    :class:`~humanoid_push_envs.physics.RobotPhysics` (its capture point and soles)."""
    if penalty_gate is None:
        return None
    s = check_range("residual_penalty_gate", penalty_gate, 0.0, 1.0, lo_open=True)
    physics = getattr(env.unwrapped, "physics", None)
    if physics is None or not callable(getattr(physics, "step_state", None)):
        raise ConfigError(f"residual_penalty_gate needs a MuJoCo humanoid env (its capture point and soles); "
                          f"{type(env.unwrapped).__name__} has none")
    return s


def task_seam(base, space: str, task_scale=None):
    """The base's :class:`~hpe_baselines.wbc.task_residual.TaskResidual` for ``space="task"`` (None for torque
    space), or a ConfigError saying which bases have one."""
    if space == "torque":
        if task_scale is not None:
            raise ConfigError("residual task_scale is for space='task'; torque-space residuals use residual_scale")
        return None
    seam = getattr(base, "task_residual", None)
    if seam is None or not callable(getattr(seam, "set", None)):
        raise ConfigError(f"residual space 'task' needs a base policy with a task_residual (the DBFC policies: "
                          f"hpe_baselines.wbc.standing:ankle, stepping.policy:prmpc_dbfc, ...); "
                          f"{type(base).__name__} has none")
    return seam


def task_scales(task_scale=None) -> np.ndarray:
    """Task-space residual scales (5,) in SI units per unit residual, checked (> 0, within the seam's limits)."""
    v = np.asarray(DEFAULT_SCALE if task_scale is None else task_scale, dtype=float)
    if v.shape != (len(NAMES),):
        raise ConfigError(f"residual task_scale must be {len(NAMES)} numbers {NAMES}, got {task_scale!r}")
    for name, lim, x in zip(NAMES, LIMITS, v):
        check_range(f"residual task_scale[{name}]", float(x), 0.0, lim, lo_open=True)
    return v


def make_residual_env(env_id: str = "HumanoidPush/Stand-v0", base_policy: str = "hpe_baselines.policies:pd_hold",
                      residual_scale: float = 0.2, residual_clip: float = 1.0, base_in_obs: bool = True,
                      residual_period: int = 1, residual_space: str = "torque", task_scale=None,
                      residual_penalty: float = 0.0, residual_rate_penalty: float = 0.0,
                      residual_penalty_gate: float | None = None, **env_kwargs) -> ResidualActionWrapper:
    """Factory behind ``HumanoidPush/Residual-v0``: ``gym.make(env_id, **env_kwargs)`` wrapped for residual RL."""
    if not env_id.startswith("HumanoidPush/") or env_id == "HumanoidPush/Residual-v0":
        raise ConfigError(f"env_id={env_id!r} must be a HumanoidPush env other than Residual-v0")
    return ResidualActionWrapper(gym.make(env_id, **env_kwargs), base_policy, residual_scale, residual_clip,
                                 base_in_obs, residual_period, residual_space, task_scale, residual_penalty,
                                 residual_rate_penalty, residual_penalty_gate)

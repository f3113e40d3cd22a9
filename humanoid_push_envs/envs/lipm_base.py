"""Shared plumbing of the pure-numpy simple-model envs (no MuJoCo): LIPM, LIPM + flywheel, LIPM + stepping.

State per horizontal axis (x sagittal, y lateral): COM position and velocity, COP, and for the flywheel
env the flywheel angle and rate. The dynamics are the exactly discretized models of
:mod:`humanoid_push_envs.dynamics.lipm`, with the push entering as an external acceleration F/m averaged over
each control step (so the applied impulse is exact). Pushes use the same :class:`PushConfig` and report the
same ``info["push"]`` / ``info["push_finished"]`` records as the MuJoCo envs; the pushed "body" is the point
mass, so ``push.body`` and ``push.point`` must stay at their defaults.
"""

from __future__ import annotations

import abc
import math
import operator
from typing import Any

import gymnasium as gym
import numpy as np

from humanoid_push_envs.core.capture import capture_point
from humanoid_push_envs.core.constants import INFO_LEVELS
from humanoid_push_envs.core.errors import (
    ActionError,
    ConfigError,
    ResetNeededError,
    check_choice,
    check_keys,
    check_range,
    check_vector,
    merge_weights,
)
from humanoid_push_envs.envs.actions import validate_action
from humanoid_push_envs.models.simple import SimpleModelParams, simple_params
from humanoid_push_envs.pushes import PushConfig, PushScheduler
from humanoid_push_envs.sensors import ObservationLayout


def _com_state(value: Any) -> tuple[float, float, float, float]:
    """Validate ``reset(options={"state": ...})``: four finite numbers, |x|, |y| ≤ 10 m, |ẋ|, |ẏ| ≤ 100 m/s."""
    x, y, vx, vy = check_vector("options['state'] (x, y, ẋ, ẏ)", value, 4, "m, m, m/s, m/s")
    for name, v, bound in (("x", x, 10.0), ("y", y, 10.0), ("ẋ", vx, 100.0), ("ẏ", vy, 100.0)):
        check_range(f"options['state'].{name}", v, -bound, bound)
    return x, y, vx, vy


class SimpleModelPushEnv(gym.Env, metaclass=abc.ABCMeta):
    """Base of the simple-model envs.

    Args:
        model: the robot, as for the MuJoCo envs: a preset name (``"primus"``, ``"thesis72"``), a
            :class:`HumanoidParams` or a dict of its fields; its simple-model parameters (mass, COM height,
            feet, flywheel) are derived by :func:`humanoid_push_envs.models.simple_params`. A
            :class:`SimpleModelParams` is taken as it is.
        control_dt: step period (s).
        action_mode: ``"rate"`` (a → COP rate a·max_cop_rate) or ``"target"`` (a → COP target over the
            support; the COP moves toward it at up to max_cop_rate).
        max_cop_rate: COP speed limit (m/s).
        push: :class:`PushConfig` or dict (impulses on the point mass).
        reset_noise_scale: initial COM position noise, uniform ±scale (m), and speed noise N(0, scale²) m/s.
        reward_weights: overrides of the named reward terms.
        info_level: ``"full"`` (default: COM, COP, capture point, push and reward terms in ``info``) or
            ``"lean"`` (only ``time``, ``physics_diverged``, ``action_clipped`` and, when they happen,
            ``termination`` and ``push_finished``); the dynamics, observations and rewards are identical.
    """

    metadata: dict = {"render_modes": []}
    _lim: tuple[tuple[float, float], tuple[float, float]]  # the support's COP bounds, set by each model
    DEFAULT_REWARD_WEIGHTS = {"alive": 1.0, "capture_point": 10.0, "effort": 0.01}
    ACTION_MODES = ("rate", "target")
    #: ``reset(options={"state": (x, y, ẋ, ẏ)})`` starts from that COM state (m, m/s), e.g. just after an impulse.
    RESET_OPTIONS: tuple[str, ...] = ("state",)

    def __init__(self, model: Any = "primus", control_dt: float = 0.01, action_mode: str = "rate",
                 max_cop_rate: float = 2.0, push=None, reset_noise_scale: float = 0.0,
                 reward_weights: dict | None = None, info_level: str = "full"):
        self.params: SimpleModelParams = simple_params(model)
        self.info_level = check_choice("info_level", info_level, INFO_LEVELS)
        self._full_info = info_level == "full"
        self.control_dt = check_range("control_dt", control_dt, 1e-4, 0.1)
        self.action_mode = check_choice("action_mode", action_mode, self.ACTION_MODES)
        self._rate_mode = action_mode == "rate"
        self.max_cop_rate = check_range("max_cop_rate", max_cop_rate, 0.0, 100.0, lo_open=True)
        self.push_config = PushConfig.from_value(push)
        if self.push_config.body != "torso" or self.push_config.point is not None:
            raise ConfigError("push.body and push.point do not apply to a point-mass model; leave them unset")
        self.reset_noise_scale = check_range("reset_noise_scale", reset_noise_scale, 0.0, 0.05)
        self.reward_weights = merge_weights(self.DEFAULT_REWARD_WEIGHTS, reward_weights)
        self.omega = self.params.omega
        self._push = PushScheduler(self.push_config, self.params.mass)
        self.push_history = self._push.history
        groups = self._obs_groups()
        self.obs_layout = ObservationLayout(groups)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (self.obs_layout.size,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (self._action_size(),), np.float32)
        self._action_shape = self.action_space.shape  # read every step (the space's property costs more)
        self._time = 0.0
        self._episode = False

    @property
    def total_mass(self) -> float:
        """Mass of the point mass (kg)."""
        return self.params.mass

    @property
    def support_limits(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """The COP bounds ((x_lo, x_hi), (y_lo, y_hi)) of the current support (m, world frame): the box the
        COP commands of ``action_mode="target"`` span, and the one controllers aim inside."""
        return self._lim

    def set_push_impulse_range(self, impulse_range) -> None:
        """Draw the next pushes' impulses from ``impulse_range`` (low, high) N·s (a training curriculum; checked as
        ``push.impulse_range``); the rest of the push configuration is kept."""
        self.push_config = self._push.with_impulse_range(impulse_range)

    # --- hooks --------------------------------------------------------------------------------------
    @abc.abstractmethod
    def _obs_groups(self) -> list[tuple[str, int]]: ...

    @abc.abstractmethod
    def _action_size(self) -> int: ...

    @abc.abstractmethod
    def _reset_state(self, rng: np.random.Generator, options: dict) -> None: ...

    @abc.abstractmethod
    def _advance(self, a: list, accel: tuple[float, float]) -> None:
        """Integrate one control step with the validated action (floats) and the push acceleration (m/s²)."""

    @abc.abstractmethod
    def _observation(self) -> list[float]: ...

    @abc.abstractmethod
    def _com(self) -> tuple[float, float, float, float]:
        """(x, y, ẋ, ẏ) of the COM."""

    @abc.abstractmethod
    def _cop(self) -> tuple[float, float]: ...

    @abc.abstractmethod
    def _fall_reason(self, xi: tuple[float, float]) -> str | None:
        """Why the capture point ``xi`` is beyond every support the model can still reach, or None."""

    @abc.abstractmethod
    def _support_centre(self) -> tuple[float, float]: ...

    # --- COP helpers ------------------------------------------------------------------------------------
    def _cop_rates(self, a_cop: list, cx: float, cy: float) -> tuple[float, float]:
        """COP rates (m/s) of both axes from the action, each limited so that the COP stays in the support's box
        ``_lim``. Plain floats, and conditional expressions for min/max (the builtins cost several times more on
        two floats): this runs every step."""
        r, dt = self.max_cop_rate, self.control_dt
        (xlo, xhi), (ylo, yhi) = self._lim
        if self._rate_mode:
            ux, uy = a_cop[0] * r, a_cop[1] * r
        else:  # toward the target a ∈ [-1, 1] over the box, at most at the rate limit
            ux = (xlo + (a_cop[0] + 1.0) * 0.5 * (xhi - xlo) - cx) / dt
            uy = (ylo + (a_cop[1] + 1.0) * 0.5 * (yhi - ylo) - cy) / dt
            ux = -r if not ux > -r else (ux if ux < r else r)  # = min(r, max(-r, ux))
            uy = -r if not uy > -r else (uy if uy < r else r)
        lo, hi = (xlo - cx) / dt, (xhi - cx) / dt
        ux = lo if not ux > lo else (ux if ux < hi else hi)
        lo, hi = (ylo - cy) / dt, (yhi - cy) / dt
        return ux, (lo if not uy > lo else (uy if uy < hi else hi))

    # --- gymnasium API ------------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        options = dict(options or {})
        check_keys("reset options", options, self.RESET_OPTIONS)
        if "state" in options:
            options["state"] = _com_state(options["state"])
        self._time = 0.0
        self._push.reset()
        self._reset_state(self.np_random, options)
        self._episode = True
        return self._obs(), self._info(None, {}) if self._full_info else self._lean_info()


    def _validate(self, action) -> tuple[list[float], bool]:
        """The action as Python floats clipped to [-1, 1], and whether clipping changed it; errors on bad input.

        Plain floats, not an array: on 2-6 numbers Python arithmetic is several times faster than numpy.
        """
        if type(action) is np.ndarray and action.shape == self._action_shape and action.dtype.kind == "f":
            vals = action.tolist()
        else:  # anything else goes through the project's one action rule (complex, tensors, shapes)
            a, clipped = validate_action(action, self.action_space.shape or ())
            return a.tolist(), clipped
        # A finite sum means every entry is finite (as validate_action's fast path): the common case in three calls.
        if math.isfinite(sum(vals)) and -1.0 <= min(vals) and max(vals) <= 1.0:
            return vals, False
        clipped = False
        for i, v in enumerate(vals):
            if not math.isfinite(v):
                bad = [j for j, w in enumerate(vals) if not math.isfinite(w)]
                raise ActionError(f"action contains NaN or inf at indices {bad}")
            if v > 1.0 or v < -1.0:
                vals[i] = 1.0 if v > 1.0 else -1.0
                clipped = True
        return vals, clipped

    def step(self, action):
        if not self._episode:
            raise ResetNeededError("no episode: call reset() first (after a fall, the episode has ended)")
        a, clipped = self._validate(action)
        dt, push, t = self.control_dt, self._push, self._time
        if push.active or t + dt > push.next_start:
            force, finished = push.force(t, dt, lambda: 0.0, self.np_random)
        else:
            force = finished = None
        if force is None:
            self._advance(a, (0.0, 0.0))
        else:
            m = self.params.mass
            self._advance(a, (float(force[0]) / m, float(force[1]) / m))
        self._time = t + dt
        x, y, vx, vy = self._com()
        om = self.omega
        xi = (x + vx / om, y + vy / om)  # capture_point's scalar path, Eq. (3.13), inlined: the hot line
        cx, cy = self._support_centre()
        w = self.reward_weights
        ex, ey = xi[0] - cx, xi[1] - cy
        alive, cp = w["alive"], -w["capture_point"] * (ex * ex + ey * ey)
        effort = -w["effort"] * sum(map(operator.mul, a, a)) / len(a)
        reason = self._fall_reason(xi)
        if self._full_info:
            info = self._info(force, {"alive": alive, "capture_point": cp, "effort": effort}, (x, y, vx, vy), xi)
        else:
            info = self._lean_info()
        info["action_clipped"] = clipped
        if finished is not None:
            info["push_finished"] = finished.as_dict()
        if reason is not None:
            info["termination"] = reason
            self._episode = False  # a fall ends the episode: further steps are refused until reset()
        return np.array(self._observation(), dtype=np.float32), alive + cp + effort, reason is not None, False, info

    def _lean_info(self) -> dict:
        return {"time": self._time, "physics_diverged": False}

    def _obs(self) -> np.ndarray:
        return np.array(self._observation(), dtype=np.float32)

    def _info(self, force, terms: dict, com=None, xi=None) -> dict:
        x, y, vx, vy = self._com() if com is None else com
        if xi is None:
            xi = (capture_point(x, vx, self.omega), capture_point(y, vy, self.omega))
        z = self.params.com_height
        cx, cy = self._cop()
        f = (0.0, 0.0, 0.0) if force is None else force
        # One fresh array per step holds every vector of this info, each entry a disjoint view of it: one
        # allocation instead of six (this runs every step).
        v = np.array((x, y, z, vx, vy, 0.0, cx, cy, xi[0], xi[1], x, y, z, f[0], f[1], f[2]))
        return {"time": self._time, "com_pos": v[0:3], "com_vel": v[3:6], "cop": v[6:8], "capture_point": v[8:10],
                "push": self._push.state(v[13:16], v[10:13], copy=False), "reward_terms": terms,
                "physics_diverged": False}

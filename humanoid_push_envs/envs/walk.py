"""``HumanoidPush/Walk-v0``: walk forward at a commanded speed under random pushes."""

from __future__ import annotations

import math

import numpy as np

from humanoid_push_envs.core.errors import ConfigError, check_range
from humanoid_push_envs.envs.base import HumanoidPushEnv
from humanoid_push_envs.physics import PhysicsSnapshot, StepState


class WalkEnv(HumanoidPushEnv):
    """Walking at a commanded forward speed, sampled per episode and observed as the ``command`` group.

    Args (besides :class:`HumanoidPushEnv`'s):
        command_speed_range: (low, high) of the commanded forward speed (m/s), uniform per episode, within
            [-1, 2]. ``reset(options={"command_speed": v})`` fixes it for one episode.
        tracking_sigma: width of the speed-tracking kernel (m/s).

    Reward terms (per control step; each weight w from ``reward_weights``):

    * ``alive`` = w: staying up (an episode ends at a fall, see the base env's fall rule);
    * ``velocity_tracking`` = w·exp(−((v_fwd − v_cmd)/σ)²): v_fwd the COM velocity along the pelvis heading (m/s),
      σ = ``tracking_sigma``; 1·w at the commanded speed, w/e at σ off;
    * ``lateral_velocity`` = −w·v_lat²: COM velocity across the heading (m/s), walking straight;
    * ``upright`` = −w·tilt²: torso tilt from vertical (rad);
    * ``foot_slip`` = −w·Σ |v_xy|² over the feet in contact now and at the previous step: the horizontal speed of a
      loaded sole (m/s, from its displacement over the control step; 0 at an episode's first step) — a walking gait
      plants its feet;
    * ``effort`` = −w·mean(a²): the normalized action.

    The walking reference's return on this reward is reported in the walking notes, next to which RL walkers can
    be put; all terms are bounded per step except the quadratic penalties, which stay small on a walk.
    """

    RESET_OPTIONS = ("command_speed",)
    DEFAULT_REWARD_WEIGHTS = {"alive": 0.5, "velocity_tracking": 1.0, "lateral_velocity": 0.5, "upright": 1.0,
                              "foot_slip": 1.0, "effort": 0.01}

    def __init__(self, *args, command_speed_range: tuple[float, float] = (0.0, 0.6), tracking_sigma: float = 0.25,
                 **kwargs):
        try:
            lo, hi = (float(v) for v in command_speed_range)
        except (TypeError, ValueError):
            raise ConfigError(f"command_speed_range must be a (low, high) pair, got {command_speed_range!r}") from None
        check_range("command_speed_range[0]", lo, -1.0, 2.0)
        check_range("command_speed_range[1]", hi, lo, 2.0)
        self.command_speed_range = (lo, hi)
        self.tracking_sigma = check_range("tracking_sigma", tracking_sigma, 0.0, 10.0, lo_open=True)
        self.command_speed = lo
        super().__init__(*args, **kwargs)
        self._command_index = self.obs_layout["command"].start  # written every step (a lookup costs more)
        self._kwargs.update(command_speed_range=self.command_speed_range, tracking_sigma=self.tracking_sigma)

    def set_command_speed(self, speed: float) -> None:
        """Change the commanded forward speed (m/s, in [-1, 2]) from the next observation on, within an episode
        (a start-stop protocol, a speed schedule); the next reset samples or takes it anew."""
        self.command_speed = check_range("command_speed", speed, -1.0, 2.0)

    def _task_obs_groups(self) -> list[tuple[str, int]]:
        return [("command", 1)]

    def _task_reset(self, rng: np.random.Generator, options: dict) -> None:
        if "command_speed" in options:
            lo, hi = -1.0, 2.0
            self.command_speed = check_range("options['command_speed']", options["command_speed"], lo, hi)
        else:
            self.command_speed = float(rng.uniform(*self.command_speed_range))
        self._prev_feet: tuple | None = None  # (x, y, loaded) left then right, of the last step

    def _task_obs(self, out: np.ndarray) -> None:
        out[self._command_index] = self.command_speed

    def _info(self, snap: PhysicsSnapshot, force: np.ndarray | None, terms: dict[str, float]) -> dict:
        info = super()._info(snap, force, terms)
        info["command_speed"] = self.command_speed
        return info

    def _reward_terms(self, st: StepState, action: np.ndarray) -> dict[str, float]:
        w = self.reward_weights
        h = st.heading()
        c, s = math.cos(h), math.sin(h)
        vx, vy, _ = st.com_vel
        v_fwd = c * vx + s * vy
        v_lat = -s * vx + c * vy
        err = (v_fwd - self.command_speed) / self.tracking_sigma
        (lx, ly, _), (rx, ry, _) = st.soles
        on_l, on_r = st.foot_contact
        feet = (lx, ly, on_l, rx, ry, on_r)  # (x, y, loaded) per sole, left first
        slip = 0.0
        prev = self._prev_feet
        if prev is not None:  # a sole loaded now and at the step before: its horizontal speed, squared
            for i in (0, 3):
                if feet[i + 2] and prev[i + 2]:
                    dx, dy = feet[i] - prev[i], feet[i + 1] - prev[i + 1]
                    slip += dx * dx + dy * dy
            slip /= self.control_dt ** 2
        self._prev_feet = feet
        return {
            "alive": w["alive"],
            "velocity_tracking": w["velocity_tracking"] * math.exp(-err * err),
            "lateral_velocity": -w["lateral_velocity"] * v_lat * v_lat,
            "upright": -w["upright"] * st.torso_tilt ** 2,
            "foot_slip": -w["foot_slip"] * slip,
            "effort": -w["effort"] * float(action @ action) / action.shape[0],
        }

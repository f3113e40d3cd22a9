"""``HumanoidPush/Stand-v0``: keep standing balance under random pushes."""

from __future__ import annotations

import math

import numpy as np

from humanoid_push_envs.envs.base import HumanoidPushEnv
from humanoid_push_envs.physics import StepState


class StandEnv(HumanoidPushEnv):
    """Standing balance under random pushes.

    Reward per control step, ``sum(info["reward_terms"].values())``:

    * ``alive``: ``w_alive`` (1.0) while standing;
    * ``capture_point``: ``w_capture_point · exp(-(|ξ - c| / 0.05 m)²)`` (0.5), ξ the capture point and c the
      mid-point of the soles: a bounded bonus for balance;
    * ``upright``: ``-w_upright · tilt²`` (0.5; torso tilt from vertical, rad, below ``max_tilt`` = 1 rad);
    * ``com_velocity``: ``-w_com_velocity · min(|ẋ_com,xy|², 1)`` (0.1; m/s);
    * ``effort``: ``-w_effort · mean(a²)`` (0.01) of the normalized action;
    * ``rest``: ``w_rest · exp(-(|ẋ_com,xy| / 0.1 m/s)²)`` (0: off by default): a bounded bonus for being still,
      steep where the protocol's rest test is (0.1 m/s), for agents that should come to rest after a push;
    * ``joint_velocity``: ``-w_joint_velocity · mean(q̇_j²)`` (0: off by default; rad²/s² over the actuated
      joints), the usual legged-RL damping term against jitter;
    * ``action_rate``: ``-w_action_rate · mean((a - a_prev)²)`` (0: off by default) of the normalized action
      against the previous control step's (zero before an episode's first step: the PD hold in ``"pd"`` mode),
      the legged-RL action-rate term against a policy that oscillates where it should stand still.

    With the default weights every step that does not end in a fall earns at least 1 - 0.5 - 0.1 - 0.01 > 0.3,
    so ending the episode early never pays (a quadratic capture-point penalty would reward falling after a
    large push).
    """

    DEFAULT_REWARD_WEIGHTS = {"alive": 1.0, "capture_point": 0.5, "upright": 0.5, "com_velocity": 0.1,
                              "effort": 0.01, "rest": 0.0, "joint_velocity": 0.0, "action_rate": 0.0}
    CAPTURE_POINT_SCALE = 0.05  # m
    REST_SPEED_SCALE = 0.1  # m/s, the protocol's default rest threshold (SuccessRule.speed_threshold)

    def _task_reset(self, rng: np.random.Generator, options: dict) -> None:
        self._prev_action = np.zeros(len(self.joint_names))

    def _reward_terms(self, st: StepState, action: np.ndarray) -> dict[str, float]:
        w = self.reward_weights
        wa = w["action_rate"]
        if wa:
            da = action - self._prev_action
            self._prev_action = action  # a fresh array per step (validate_action copies), never the caller's
        ex, ey = st.capture_offset()
        vx, vy, _ = st.com_vel
        v2 = vx * vx + vy * vy
        wr, wq = w["rest"], w["joint_velocity"]
        qd = self.data.qvel[6:] if wq else None  # the actuated joints (after the free joint's 6 dofs)
        return {
            "alive": w["alive"],
            "upright": -w["upright"] * st.torso_tilt ** 2,
            "capture_point": w["capture_point"] * math.exp(-(ex * ex + ey * ey) / self.CAPTURE_POINT_SCALE ** 2),
            "com_velocity": -w["com_velocity"] * min(v2, 1.0),
            "effort": -w["effort"] * float(action @ action) / action.shape[0],
            "rest": wr * math.exp(-v2 / self.REST_SPEED_SCALE ** 2) if wr else 0.0,
            "joint_velocity": -wq * float(qd @ qd) / qd.shape[0] if qd is not None else 0.0,
            "action_rate": -wa * float(da @ da) / da.shape[0] if wa else 0.0,
        }

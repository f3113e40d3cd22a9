"""``HumanoidPush/Stand-v0``: keep standing balance under random pushes."""

from __future__ import annotations

import numpy as np

from humanoid_push_envs.envs.base import HumanoidPushEnv


class StandEnv(HumanoidPushEnv):
    """Standing balance under random pushes.

    Reward per control step, ``sum(info["reward_terms"].values())``:

    * ``alive``: ``w_alive`` (1.0) while standing;
    * ``upright``: ``-w_upright · tilt²`` (tilt of the torso from vertical, rad);
    * ``capture_point``: ``-w_capture_point · |ξ - c|²``, ξ the capture point and c the mid-point of the soles (m);
    * ``com_velocity``: ``-w_com_velocity · |ẋ_com,xy|²`` (m/s);
    * ``effort``: ``-w_effort · mean(a²)`` of the normalized action.
    """

    DEFAULT_REWARD_WEIGHTS = {"alive": 1.0, "upright": 1.0, "capture_point": 10.0, "com_velocity": 1.0,
                              "effort": 0.01}

    def _reward_terms(self, ctx: dict, action: np.ndarray) -> dict[str, float]:
        w = self.reward_weights
        (lx, ly, _), (rx, ry, _) = ctx["foot_pos"].tolist()
        cx, cy = ctx["capture_point"].tolist()
        ex, ey = cx - 0.5 * (lx + rx), cy - 0.5 * (ly + ry)
        vx, vy, _ = ctx["com_vel"].tolist()
        return {
            "alive": w["alive"],
            "upright": -w["upright"] * ctx["torso_tilt"] ** 2,
            "capture_point": -w["capture_point"] * (ex * ex + ey * ey),
            "com_velocity": -w["com_velocity"] * (vx * vx + vy * vy),
            "effort": -w["effort"] * float(action @ action) / action.shape[0],
        }

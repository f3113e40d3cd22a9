"""The COM's horizontal task while stepping: the plan's capture point tracked with a clamped COP (world frame, m)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hpe_baselines.mpc.plan import MPCPlan
from hpe_baselines.stepping.config import SteppingConfig
from hpe_baselines.stepping.support import support_box
from humanoid_push_envs.core.capture import capture_point, lipm_omega


def track_capture_point(d, plan: MPCPlan | None, e: float, com: np.ndarray, com_vel: np.ndarray,
                        feet: Sequence[int], foot_half: np.ndarray, cfg: SteppingConfig
                        ) -> tuple[np.ndarray, np.ndarray]:
    """(C̈_des (2,) m/s², COP_des (2,) m): COP_des = COP_plan(e + t_lead) + (1 + k_ξ)(ξ − ξ_plan(e)), clamped to
    the ``support_scale`` rectangles of the feet ``feet`` in contact; C̈ = ω² (C − COP) (the LIPM, Eq. 4.1).
    ``e``: manoeuvre time (s) on ``plan``; ``t_lead`` = ``cfg.cop_lead``, k_ξ = ``cfg.xi_gain``; ``d``: the
    :class:`~hpe_baselines.wbc.dynamics.RobotDynamics` now; ``com``/``com_vel``: the COM state the policy reads.

    The capture-point error then decays at k_ξ ω (ξ̇ = ω (ξ − COP)). Unlike the COM PD of Eq. (5.33), which
    asks for a COP outside the foot as soon as the state leaves the plan, this is feasible by construction once
    the COP is clamped. Without a plan (``balance``): ξ_plan = COP_plan = the centre of the feet.
    """
    omega = lipm_omega(com[2] - d.feet_mid[2])
    xi = capture_point(com[:2], com_vel[:2], omega)
    if plan is None:
        ref = xi_plan = d.feet_mid[:2] if len(feet) == 2 else d.foot_pos[feet[0], :2]
    else:
        p, v, _ = plan.com_at(e)
        ref, xi_plan = plan.cop_at(e + cfg.cop_lead), capture_point(p, v, omega)
    lo, hi = support_box(d.foot_pos, feet, cfg.support_scale * foot_half)
    cop = np.minimum(np.maximum(ref + (1.0 + cfg.xi_gain) * (xi - xi_plan), lo), hi)  # np.clip, fewer calls
    return omega ** 2 * (com[:2] - cop), cop

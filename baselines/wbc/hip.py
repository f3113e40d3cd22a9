"""The hip strategy's momentum plan: the LIPM + flywheel MPC of thesis 3.2.3 / Eqs. (3.27)-(3.28), per axis.

The upper body is the flywheel: θ is the torso's pitch (sagittal) or roll (lateral) from vertical, θ̇ its rate.
The MPC returns the COP δ and the flywheel torque τ under |δ| ≤ support, |τ| ≤ τ_max, |θ| ≤ θ_max; they map
to the whole-body objectives of Eq. (7.10) as

    C̈_des = ω² (C − δ) − τ / (m z0)        (Eq. 3.10, the CMP beyond the COP)
    Ḣ_des,y = τ_x-axis,  Ḣ_des,x = −τ_y-axis   (the moment of the ground force about the COM)
    θ̈_des = τ / I                          (the torso carries the momentum)

Re-planned every ``plan_every`` control ticks (zero-order hold in between) to bound the cost per tick.
"""

from __future__ import annotations

import numpy as np

from baselines.simple_models.controllers import FlywheelMPC
from baselines.simple_models.params import SimpleModelParams
from humanoid_push_envs.errors import check_range


class HipPlanner:
    def __init__(self, mass: float, com_height: float, half_support: tuple[tuple[float, float], tuple[float, float]],
                 inertia: float = 4.0, tau_max: float = 40.0, theta_max: float = 0.5, horizon: float = 0.6,
                 dt: float = 0.04, plan_every: int = 4, Q=(1e3, 10.0, 10.0, 1.0), R=(1e-2, 1e-5)):
        """half_support: ((back, front) along x, (right, left) along y) of the support about its centre (m).
        Q, R: the MPC weights on [x, θ, ẋ, θ̇] and [δ, τ]; the default penalizes the upper-body angle less than
        the thesis's 3.28 example (1e3 each), so the momentum budget up to θ_max is actually used."""
        self.plan_every = int(check_range("plan_every", plan_every, 1, 100))
        self.params = []
        self.mpc = []
        for lo, hi in half_support:
            p = SimpleModelParams(mass=mass, com_height=com_height, foot_front=hi, foot_back=lo,
                                  flywheel_inertia=inertia, tau_max=tau_max, theta_max=theta_max)
            self.params.append(p)
            self.mpc.append(FlywheelMPC(p, horizon=horizon, dt=dt, Q=Q, R=R))
        self._tick = 0
        self._u = np.zeros((2, 2))

    def reset(self) -> None:
        self._tick = 0
        self._u[:] = 0.0

    def plan(self, com_rel: np.ndarray, com_vel: np.ndarray, theta: np.ndarray, theta_dot: np.ndarray):
        """(δ (2,), τ (2,)) per axis from the COM relative to the support centre and the torso angles."""
        if self._tick % self.plan_every == 0:
            for ax in (0, 1):
                self._u[ax] = self.mpc[ax](np.array([com_rel[ax], theta[ax], com_vel[ax], theta_dot[ax]]))
        self._tick += 1
        return self._u[:, 0].copy(), self._u[:, 1].copy()

    @property
    def statuses(self) -> list[str]:
        return [m.last_status.value for m in self.mpc]

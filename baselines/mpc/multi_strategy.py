"""Multi-Strategy PR-MPC (thesis 4.4): solve NS, LS1, RS1, LS2, RS2 and keep the cheapest.

All strategies share the objective (COM to rest over the midpoint of the final feet, Eq. 4.17); only the
constraint structure differs (no step; one or two steps, left or right foot first). Costs are compared with
their constant terms (:meth:`PhaseQP.cost`), since the goal differs between strategies. A strategy whose QP
did not solve is never chosen while another one did.
"""

from __future__ import annotations

import numpy as np

from hpe_baselines.mpc.config import PRMPCConfig
from hpe_baselines.mpc.controller import PRMPC, lipm_state
from hpe_baselines.mpc.plan import MPCPlan
from humanoid_push_envs.models.simple import SimpleModelParams

STRATEGIES = {"NS": (0, "right"), "LS1": (1, "left"), "RS1": (1, "right"), "LS2": (2, "left"), "RS2": (2, "right")}


class MultiStrategyPRMPC:
    """One :class:`PRMPC` per strategy; :meth:`plan` returns the best plan (``plan.strategy`` names it)."""

    def __init__(self, cfg: PRMPCConfig | None = None, params: SimpleModelParams | str = "thesis72",
                 strategies: tuple[str, ...] = tuple(STRATEGIES)):
        cfg = cfg or PRMPCConfig()
        self.controllers = {name: PRMPC(cfg.replace(n_steps=STRATEGIES[name][0], first_swing=STRATEGIES[name][1]),
                                        params=params) for name in strategies}
        self.last_plans: dict[str, MPCPlan] = {}

    def plan(self, X, left, right, disturbance=None) -> MPCPlan:
        """Best strategy at the start of a manoeuvre (elapsed = 0)."""
        plans = {}
        for name, mpc in self.controllers.items():
            p = mpc.plan(X, left, right, 0.0, disturbance)
            p.strategy = name
            plans[name] = p
        self.last_plans = plans
        ok = [p for p in plans.values() if p.ok] or list(plans.values())
        return min(ok, key=lambda p: p.cost)

    def strategy_map(self, xs, xds, left, right) -> np.ndarray:
        """Chosen strategy for each sagittal initial state (x, ẋ) (COM y = ẏ = 0, COP under the COM) —
        the grid of Figs. 4.9 and 4.11. Returns an array of names, shape (len(xds), len(xs))."""
        out = np.empty((len(xds), len(xs)), dtype=object)
        for i, xd in enumerate(xds):
            for j, x in enumerate(xs):
                out[i, j] = self.plan(lipm_state([x, 0.0], [xd, 0.0], [x, 0.0]), left, right).strategy
        return out

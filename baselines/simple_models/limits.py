"""The per-strategy push-limit table for a parameter set, next to Table 4.1's model column."""

from __future__ import annotations

from hpe_baselines.simple_models.controllers import FlywheelMPC
from hpe_baselines.simple_models.regions import cmp_margin
from hpe_baselines.simple_models.simulate import flywheel_mpc_falls
from hpe_baselines.simple_models.stepping import hofmann_step, max_velocity_one_step
from humanoid_push_envs.models.simple import SimpleModelParams

#: Table 4.1, "Model" column (N·s), thesis72. The step rows there come from PR-MPC (thesis ch. 4).
TABLE_4_1_MODEL = {"ankle": 22.0, "hip": 31.0, "1-step": 39.0, "2-step": 42.0}


def bisect_velocity(falls, lo: float, hi: float, resolution: float = 1e-3) -> float:
    """Largest v in [lo, hi] with ``falls(v)`` False, assuming a single threshold."""
    if falls(lo):
        return lo
    while hi - lo > resolution:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if falls(mid) else (mid, hi)
    return lo


def hofmann_max_velocity(p: SimpleModelParams, max_step: float) -> float:
    """Largest initial speed whose optimal Hofmann step (3.39) is no longer than ``max_step``."""
    return bisect_velocity(lambda v: hofmann_step(p, v).distance > max_step, 1e-3, 3.0)


def strategy_table(p: SimpleModelParams, max_step: float = 0.5, simulate: bool = True) -> list[dict]:
    """Rows {strategy, source, delta_v (m/s), impulse (N·s), table_4_1 (N·s or None)} for forward pushes."""
    w, m = p.omega, p.mass
    rows = []

    def add(strategy, source, dv, ref=None):
        rows.append({"strategy": strategy, "source": source, "delta_v": dv, "impulse": dv * m, "table_4_1": ref})

    add("ankle", "Eq. 3.15, capture point at the toe", p.foot_front * w, TABLE_4_1_MODEL["ankle"])
    add("hip", "Eq. 3.26 corrected (from 3.24)", (p.foot_front + cmp_margin(p)) * w, TABLE_4_1_MODEL["hip"])
    add("hip", "Eq. 3.26 as printed", (p.foot_front + cmp_margin(p, "thesis")) * w, TABLE_4_1_MODEL["hip"])
    if simulate:
        mpc = FlywheelMPC(p)
        dv = bisect_velocity(lambda v: flywheel_mpc_falls(p, 0.0, v, mpc=mpc), 0.0, 1.5)
        add("hip", "receding-horizon QP (3.27-3.28), simulated", dv, TABLE_4_1_MODEL["hip"])
    add("1-step", f"LIPM capture step (3.31-3.32), step <= {max_step:g} m", max_velocity_one_step(p, max_step),
        TABLE_4_1_MODEL["1-step"])
    add("1-step", f"Hofmann optimal step (3.39), step <= {max_step:g} m", hofmann_max_velocity(p, max_step),
        TABLE_4_1_MODEL["1-step"])
    return rows

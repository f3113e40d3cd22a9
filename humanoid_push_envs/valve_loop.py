"""The hydraulic valve loop of :class:`humanoid_push_envs.hydraulics.ValveModel`, compiled with numba (the
``fast`` extra), for the env's inner loop: one call per physics step runs every valve substep of every joint.

The numpy loop in ``ValveModel.integrate`` is the reference: this kernel performs the same floating-point
operations in the same order (only ``cos`` may differ in the last bit between libm and numpy), and
``tests/test_hydraulics.py`` holds the two equal to 1e-12 over thousands of steps. Without numba the actuator
falls back to the numpy loop (``valve_loop="auto"``) or refuses (``valve_loop="numba"``).
"""

from __future__ import annotations

import numpy as np

from humanoid_push_envs.core.errors import ConfigError

#: ``valve_loop`` choices of the hydraulic action mode.
VALVE_LOOPS = ("auto", "numpy", "numba")

#: Rows of the packed per-joint constant array the kernel reads (one column per joint).
ROWS = ("r0", "kappa", "mid", "kp", "kd", "K_u", "bias", "G", "K_h", "u_max", "tau_max")


def pack(valve, torque_limits: np.ndarray) -> np.ndarray:
    """The valve model's per-joint constants as one C-contiguous (len(ROWS), n) array."""
    rows = [torque_limits if name == "tau_max" else getattr(valve, name) for name in ROWS]
    return np.ascontiguousarray(np.stack([np.asarray(r, dtype=np.float64) for r in rows]))


def _step(c, u, v_ff, theta_des, qpos, qvel, ctrl, h, n_sub):  # pragma: no cover - compiled
    """One physics step of the valve loop (Eq. 7.18 and the load ODE), θ, θ̇ held; torques into ``ctrl``.
    ``qpos``/``qvel`` are MuJoCo's full vectors (the free joint first: 7 and 6 entries)."""
    for i in range(u.shape[0]):
        theta = qpos[7 + i]
        theta_dot = qvel[6 + i]
        r = c[0, i] * (1.0 + c[1, i] * np.cos(theta - c[2, i]))
        psi = r * theta_dot
        local = c[3, i] * (theta_des[i] - theta) - c[4, i] * theta_dot
        ui = u[i]
        for _ in range(n_sub):
            v = min(max(v_ff[i] + local - c[5, i] * ui + c[6, i], -1.0), 1.0)
            ui = ui + h * (c[7, i] * v - c[8, i] * psi)
            ui = min(max(ui, -c[9, i]), c[9, i])
        u[i] = ui
        ctrl[i] = min(max(r * ui, -c[10, i]), c[10, i])


_KERNEL = None


def kernel():
    """The compiled :func:`_step` (compiled once per process, cached on disk), or None without numba."""
    global _KERNEL
    if _KERNEL is None:
        try:
            import numba
        except ImportError:
            return None
        _KERNEL = numba.njit(cache=True, fastmath=False, error_model="numpy")(_step)
    return _KERNEL


def choose(valve_loop: str):
    """The kernel for ``valve_loop`` (see :data:`VALVE_LOOPS`), or None for the numpy loop."""
    if valve_loop not in VALVE_LOOPS:
        raise ConfigError(f"actuator_options.valve_loop={valve_loop!r}; choose one of {list(VALVE_LOOPS)}")
    if valve_loop == "numpy":
        return None
    k = kernel()
    if k is None and valve_loop == "numba":
        raise ConfigError("actuator_options.valve_loop='numba' needs numba: pip install 'humanoid-push-envs[fast]'")
    return k

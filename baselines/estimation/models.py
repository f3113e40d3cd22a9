"""Process and sensor models of the COM state estimators (thesis 6.2), one horizontal axis.

Process models (state vectors):

* A0 (Eq. 6.3):   [x, ẋ, x_c]                       — the LIPM, ẍ = ω²(x − x_c)
* A1 (Eq. 6.10):  [x, ẋ, x_c, Δx]                   — plus a constant COM offset (D1)
* A2 (Eq. 6.12):  [x, ẋ, x_c, u_x]                  — plus a constant external acceleration (D2)
* A12 (Eq. 6.13): [x, ẋ, x_c, u_x, Δx]              — both

The input is the COP rate u = ẋ_c (Eq. 6.4). Sensors (the rows of C_{i|j}):

* S1, COM position from the (wrong) mass model: y1 = x − Δx (Eqs. 6.6, 6.18);
* S2, COP: y2 = x_c (Eq. 6.7);
* S3, total horizontal force on the COM: y3 = m ẍ = m ω² (x − x_c) + m u_x (Eq. 6.8, with the external
  force included: the only reading under which the ranks of Fig. 6.2 come out as printed).

Naming: Table 6.1 labels A1 "External Force" and A2 "COM Error", while Eqs. (6.10)-(6.12) and the text
define A1 with the COM offset and A2 with the force. We follow the equations (A1 = offset, A2 = force).

Discretization: ``"euler"`` is the thesis's Eqs. (6.3)-(6.13) (T = 0.0025 s); ``"exact"`` is the ZOH
matrix exponential of the same continuous model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from humanoid_push_envs.core.capture import lipm_omega
from humanoid_push_envs.core.errors import ConfigError, check_choice, check_range

#: The default LIPM frequency of the estimation experiments, ω = √(g / 1 m) (1/s).
OMEGA_1M = lipm_omega(1.0)

PROCESS_MODELS = ("A0", "A1", "A2", "A12")
SENSORS = ("S1", "S2", "S3")
STATE_NAMES = {"A0": ("x", "xd", "xc"), "A1": ("x", "xd", "xc", "dx"), "A2": ("x", "xd", "xc", "ux"),
               "A12": ("x", "xd", "xc", "ux", "dx")}

#: Fig. 6.1: process noise variances per state, output noise variances per sensor.
PROCESS_NOISE = {"x": 1e-8, "xd": 1e-4, "xc": 1e-4, "dx": 1e-4, "ux": 1e-4}
PROCESS_NOISE_DX_SLOW = 1e-8  # the "lower covariance for the COM offset" of the dual estimator (6.5.2)
OUTPUT_NOISE = {"S1": 1e-5, "S2": 1e-5, "S3": 1.0}


@dataclass(frozen=True)
class EstimatorModel:
    """x⁺ = A x + B u + ν_x, y = C x + ν_y, with ν_x ~ N(0, Q), ν_y ~ N(0, R) (Eqs. 6.14-6.17)."""

    process: str
    sensors: tuple[str, ...]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    state_names: tuple[str, ...]
    dt: float

    @property
    def name(self) -> str:
        return f"F{''.join(s[1] for s in self.sensors)}|{self.process[1:]}"

    def index(self, state: str) -> int:
        return self.state_names.index(state)


def parse_sensors(sensors: str | tuple[str, ...]) -> tuple[str, ...]:
    """``"S12"`` -> ("S1", "S2"); ``("S1", "S3")`` kept."""
    if isinstance(sensors, str):
        if not sensors.startswith("S") or not sensors[1:].isdigit():
            raise ConfigError(f"sensors={sensors!r} must look like 'S1', 'S12' or 'S123'")
        sensors = tuple(f"S{c}" for c in sensors[1:])
    for s in sensors:
        check_choice("sensor", s, SENSORS)
    if len(set(sensors)) != len(sensors) or not sensors:
        raise ConfigError(f"sensors={sensors!r} must be a non-empty set of distinct sensors")
    return tuple(sorted(sensors))


def continuous(process: str, omega: float) -> tuple[np.ndarray, np.ndarray]:
    check_choice("process", process, PROCESS_MODELS)
    names = STATE_NAMES[process]
    n = len(names)
    A = np.zeros((n, n))
    A[0, 1] = 1.0
    A[1, 0], A[1, 2] = omega ** 2, -omega ** 2
    if "ux" in names:
        A[1, names.index("ux")] = 1.0
    B = np.zeros((n, 1))
    B[2, 0] = 1.0
    return A, B


def sensor_matrix(process: str, sensors: tuple[str, ...], omega: float, mass: float) -> np.ndarray:
    names = STATE_NAMES[process]
    rows = []
    for s in sensors:
        r = np.zeros(len(names))
        if s == "S1":
            r[0] = 1.0
            if "dx" in names:
                r[names.index("dx")] = -1.0
        elif s == "S2":
            r[2] = 1.0
        else:
            r[0], r[2] = mass * omega ** 2, -mass * omega ** 2
            if "ux" in names:
                r[names.index("ux")] = mass
        rows.append(r)
    return np.array(rows)


def build_model(process: str = "A2", sensors="S12", dt: float = 0.0025, omega: float = OMEGA_1M,
                mass: float = 72.0, discretization: str = "euler", process_noise: dict | None = None,
                output_noise: dict | None = None) -> EstimatorModel:
    """The filter F_{i|j} of Table 6.1 for process model ``process`` and ``sensors``."""
    sensors = parse_sensors(sensors)
    dt = check_range("dt", dt, 1e-5, 1.0)
    check_choice("discretization", discretization, ("euler", "exact"))
    Ac, Bc = continuous(process, omega)
    n = Ac.shape[0]
    if discretization == "euler":
        A, B = np.eye(n) + Ac * dt, Bc * dt
    else:
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n:] = Ac, Bc
        E = expm(M * dt)
        A, B = E[:n, :n], E[:n, n:]
    names = STATE_NAMES[process]
    qn = {**PROCESS_NOISE, **(process_noise or {})}
    rn = {**OUTPUT_NOISE, **(output_noise or {})}
    unknown = (set(process_noise or {}) - set(PROCESS_NOISE)) | (set(output_noise or {}) - set(OUTPUT_NOISE))
    if unknown:
        raise ConfigError(f"unknown noise keys {sorted(unknown)}")
    Q = np.diag([qn[s] for s in names])
    R = np.diag([rn[s] for s in sensors])
    C = sensor_matrix(process, sensors, omega, mass)
    return EstimatorModel(process, sensors, A, B, C, Q, R, names, dt)


def observability_rank(model: EstimatorModel) -> int:
    """Rank of [C; CA; …; CA^{n−1}] (Eq. 6.21)."""
    n = model.A.shape[0]
    blocks, M = [], model.C
    for _ in range(n):
        blocks.append(M)
        M = M @ model.A
    O = np.vstack(blocks)
    s = np.linalg.svd(O, compute_uv=False)
    return int(np.sum(s > s[0] * 1e-9))

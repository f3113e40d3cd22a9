"""Linear state-space forms of the lumped-mass models (thesis 3.2), continuous and exactly discretized.

These are the simple-model *dynamics* (environment layer): the LIPM envs integrate them, and the controllers
(``hpe_baselines.simple_models``, ``hpe_baselines.mpc``) predict with them.

Every model keeps the COP as a state and takes its rate as the input (Eqs. 3.6, 3.9, 3.12), except the
optimal-control form of the flywheel model (Eq. 3.27), whose input is the COP itself. Per axis:

* LIPM (3.5-3.7):                 X = [x, ẋ, x_c],          U = [u]
* LIPM + constant force (3.8-3.9): X = [x, ẋ, x_c, f/m],    U = [u]       (the force is a constant state)
* LIPM + flywheel (3.10-3.12):     X = [x, ẋ, x_c, θ, θ̇],   U = [u, τ]
* flywheel, COP input (3.27):      X = [x, θ, ẋ, θ̇],        U = [δ, τ]

``dims=2`` stacks the sagittal (x) and lateral (y) copies block-diagonally: they are decoupled. The exact
discretization is the zero-order-hold matrix exponential of the augmented matrix [[A, B], [0, 0]].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import block_diag, expm

from humanoid_push_envs.core.errors import ConfigError, check_range
from humanoid_push_envs.models.simple import SimpleModelParams


@dataclass(frozen=True)
class StateSpace:
    """ẋ = A x + B u (continuous, ``dt is None``) or x⁺ = A x + B u (discrete with period ``dt``)."""

    A: np.ndarray
    B: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    dt: float | None = None

    def discretize(self, dt: float, method: str = "exact") -> StateSpace:
        """Zero-order hold: ``"exact"`` (matrix exponential) or ``"euler"`` (A_d = I + A dt, B_d = B dt)."""
        if self.dt is not None:
            raise ConfigError("discretize() needs a continuous model (dt is None)")
        dt = check_range("dt", dt, 0.0, 10.0, lo_open=True)
        n, m = self.B.shape
        if method == "exact":
            M = np.zeros((n + m, n + m))
            M[:n, :n], M[:n, n:] = self.A, self.B
            E = expm(M * dt)
            Ad, Bd = E[:n, :n], E[:n, n:]
        elif method == "euler":
            Ad, Bd = np.eye(n) + self.A * dt, self.B * dt
        else:
            raise ConfigError(f"method={method!r}; choose 'exact' or 'euler'")
        return StateSpace(Ad, Bd, self.state_names, self.input_names, dt)

    def step(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        if self.dt is None:
            raise ConfigError("step() needs a discrete model; call discretize(dt) first")
        return self.A @ x + self.B @ u

    def index(self, name: str) -> int:
        return self.state_names.index(name)


def _stack(models: list[StateSpace], suffixes: tuple[str, ...]) -> StateSpace:
    names = tuple(f"{n}_{s}" for s, m in zip(suffixes, models) for n in m.state_names)
    inputs = tuple(f"{n}_{s}" for s, m in zip(suffixes, models) for n in m.input_names)
    return StateSpace(block_diag(*[m.A for m in models]), block_diag(*[m.B for m in models]), names, inputs)


def _axes(model: StateSpace, dims: int) -> StateSpace:
    if dims == 1:
        return model
    if dims == 2:
        return _stack([model, model], ("x", "y"))
    raise ConfigError(f"dims={dims!r}; choose 1 (one axis) or 2 (sagittal and lateral)")


def lipm(p: SimpleModelParams, dims: int = 1) -> StateSpace:
    """LIPM with the COP as a state, Eqs. (3.5)-(3.7): ẍ = ω²(x − x_c), ẋ_c = u."""
    w2 = p.omega ** 2
    A = np.array([[0, 1, 0], [w2, 0, -w2], [0, 0, 0]], dtype=float)
    B = np.array([[0], [0], [1]], dtype=float)
    return _axes(StateSpace(A, B, ("x", "xd", "xc"), ("u",)), dims)


def lipm_force(p: SimpleModelParams, dims: int = 1) -> StateSpace:
    """LIPM with a constant external force, Eqs. (3.8)-(3.9): ẍ = ω²(x − x_c) + f/m; f/m is a constant state."""
    w2 = p.omega ** 2
    A = np.array([[0, 1, 0, 0], [w2, 0, -w2, 1], [0, 0, 0, 0], [0, 0, 0, 0]], dtype=float)
    B = np.array([[0], [0], [1], [0]], dtype=float)
    return _axes(StateSpace(A, B, ("x", "xd", "xc", "a_ext"), ("u",)), dims)


def lipm_flywheel(p: SimpleModelParams, dims: int = 1, cop_input: bool = False) -> StateSpace:
    """LIPM + flywheel, Eqs. (3.10)-(3.12): ẍ = ω²(x − x_c) − τ/(m z0), I θ̈ = τ, ẋ_c = u.

    ``cop_input=True`` gives the form of Eq. (3.27): state [x, θ, ẋ, θ̇], input [δ, τ] (COP as the input).
    """
    w2 = p.omega ** 2
    mz, inv_i = 1.0 / (p.mass * p.com_height), 1.0 / p.flywheel_inertia
    if cop_input:
        A = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [w2, 0, 0, 0], [0, 0, 0, 0]], dtype=float)
        B = np.array([[0, 0], [0, 0], [-w2, -mz], [0, inv_i]], dtype=float)
        return _axes(StateSpace(A, B, ("x", "theta", "xd", "thetad"), ("cop", "tau")), dims)
    A = np.array([[0, 1, 0, 0, 0], [w2, 0, -w2, 0, 0], [0, 0, 0, 0, 0], [0, 0, 0, 0, 1], [0, 0, 0, 0, 0]],
                 dtype=float)
    B = np.array([[0, 0], [0, -mz], [1, 0], [0, 0], [0, inv_i]], dtype=float)
    return _axes(StateSpace(A, B, ("x", "xd", "xc", "theta", "thetad"), ("u", "tau")), dims)


def with_external_acceleration(model: StateSpace) -> StateSpace:
    """Append an input column for an external acceleration on ẋ (Eq. 3.8 with a = f/m)."""
    col = np.zeros((model.A.shape[0], 1))
    col[model.state_names.index("xd"), 0] = 1.0
    return StateSpace(model.A, np.hstack([model.B, col]), model.state_names, model.input_names + ("a_ext",))


def flywheel_limit_clip(p: SimpleModelParams, theta: float, thetad: float) -> tuple[float, float]:
    """Joint limit of the flywheel (rad, rad/s): an inelastic stop at ±θ_max."""
    if abs(theta) >= p.theta_max and theta * thetad > 0:
        return math.copysign(p.theta_max, theta), 0.0
    return theta, thetad

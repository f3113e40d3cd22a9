"""Feet state estimation extension (thesis 6.6): an EKF over the COM, both feet, their COPs, the load share α
and an external force, in world coordinates, with α-dependent foot process noise (Fig. 6.14).

State (Eq. 6.39): X = [x, y, ẋ, ẏ, x_L, y_L, x_cL, y_cL, x_R, y_R, x_cR, y_cR, α, f_x, f_y]; f is an
acceleration (N/kg). Dynamics (6.37-6.38), Euler over T: ẍ = ω²(x − α(x_L + x_cL) − (1 − α)(x_R + x_cR)) + f_x.
Measurements (6.40): feet relative to the COM from kinematics, the COP under each foot, α.

Foot process noise (Fig. 6.14): q(w) = q_ground + (q_air − q_ground) · s(w) for the foot's own load share
w (α for the left foot, 1 − α for the right), with s = 1 at w = 0 falling smoothly to 0 at w ≥ ``w_ground``:
a loaded foot is nailed to the ground, an unloaded one may move freely.
"""

from __future__ import annotations

import numpy as np

from hpe_baselines.estimation.kalman import ExtendedKalmanFilter
from humanoid_push_envs.core.capture import capture_point
from humanoid_push_envs.core.errors import ConfigError, check_range

N = 15
IX, IY, IVX, IVY, IXL, IYL, IXCL, IYCL, IXR, IYR, IXCR, IYCR, IA, IFX, IFY = range(N)


def foot_noise_weight(w: float, w_ground: float = 0.3) -> float:
    """s(w): 1 for an unloaded foot (w = 0), 0 once it carries ``w_ground`` of the weight (smoothstep)."""
    z = min(1.0, max(0.0, w / w_ground))
    return 1.0 - z * z * (3 - 2 * z)


def check_feet_ekf_options(options: dict) -> None:
    """Reject a :func:`make_feet_ekf` option that does not exist or is out of range (a :class:`ConfigError`)."""
    positive = ("q_ground", "q_air", "q_const", "meas_std", "q_vel", "q_force", "accel_std")
    for key, value in options.items():
        if key in ("alpha_noise", "force_input"):
            if not isinstance(value, bool):
                raise ConfigError(f"feet EKF option {key}={value!r}: must be True or False")
        elif key not in positive:
            raise ConfigError(f"unknown feet EKF option {key!r}; allowed: alpha_noise, force_input, "
                              f"{', '.join(positive)}")
        elif not (key == "accel_std" and value is None):
            check_range(f"feet EKF option {key}", value, 0.0, 1e6, lo_open=True)


def make_feet_ekf(omega: float, dt: float, x0: np.ndarray, alpha_noise: bool = True, q_ground: float = 1e-10,
                  q_air: float = 1e-3, q_const: float = 1e-6, meas_std: float = 1e-3, q_vel: float = 1e-6,
                  q_force: float = 1e-6, accel_std: float | None = None, force_input: bool = False
                  ) -> ExtendedKalmanFilter:
    """The EKF of Eqs. (6.39)-(6.42); ``alpha_noise=False`` gives the constant-noise filter of Fig. 6.15.

    Process noise variances per sample: ``q_vel`` on the COM velocity ((m/s)²), ``q_force`` on the external
    force (acceleration, (m/s²)²); the feet's follow the load share (``q_ground``, ``q_air``, m²).

    Two extensions beyond the thesis (README, estimation while walking), both off by default:

    * ``force_input``: the COM's contact acceleration in Eqs. (6.37)-(6.38) is the feet's measured horizontal
      ground force over the mass, an input u (m/s², world axes) given to ``step(y, u)``, instead of the LIPM's
      ω²(x − p): ẍ = u + f. (While walking the LIPM's prediction is off by ~0.8 m/s² RMS, the F/T sensors' by
      ~0.3.) The feet and COPs are still estimated, for the plan and α.
    * ``accel_std``: two rows after 6.40's nine, the COM's horizontal acceleration as the pelvis IMU measures it
      (x, y; std in m/s²): h = ω²(x − p) + f, or with ``force_input`` the measurement less u, h = f. A push is
      in it at once; the positions of (6.40) show it only after a delay.

    :func:`measure` gives the rows for a true state.
    """
    check_feet_ekf_options({"alpha_noise": alpha_noise, "q_ground": q_ground, "q_air": q_air, "q_const": q_const,
                            "meas_std": meas_std, "q_vel": q_vel, "q_force": q_force, "accel_std": accel_std,
                            "force_input": force_input})
    w2 = omega ** 2

    def f(X, u=None):
        x, y, vx, vy = X[IX], X[IY], X[IVX], X[IVY]
        ax, ay = _contact_acceleration(X, w2) if u is None else u
        out = X.copy()
        out[IX], out[IY] = x + dt * vx, y + dt * vy
        out[IVX] = vx + dt * (ax + X[IFX])
        out[IVY] = vy + dt * (ay + X[IFY])
        return out

    pairs = ((IVX, (IXL, IXCL, IXR, IXCR)), (IVY, (IYL, IYCL, IYR, IYCR)))
    F0 = np.eye(N)  # the entries of ∂f/∂X that do not depend on X
    F0[IX, IVX] = F0[IY, IVY] = dt
    for (iv, _), ip, fi in zip(pairs, (IX, IY), (IFX, IFY)):
        F0[iv, fi] = dt
        if not force_input:
            F0[iv, ip] = dt * w2

    J = F0.copy()  # ∂f/∂X, rewritten in place each call (the filter only reads it)

    def F(X, u=None):
        if force_input:
            return F0
        a = X[IA]
        for iv, (l, cl, r, cr) in pairs:
            J[iv, l] = J[iv, cl] = -dt * w2 * a
            J[iv, r] = J[iv, cr] = -dt * w2 * (1 - a)
            J[iv, IA] = -dt * w2 * ((X[l] + X[cl]) - (X[r] + X[cr]))
        return J

    base = np.full(N, 1e-8)
    base[[IVX, IVY]] = q_vel
    base[[IXCL, IYCL, IXCR, IYCR]] = 1e-4
    base[IA] = 1e-3
    base[[IFX, IFY]] = q_force

    Qm = np.diag(base)  # the process noise, its feet entries rewritten in place each call

    def Q(X):
        a = min(1.0, max(0.0, X[IA]))
        if alpha_noise:
            ql = q_ground + (q_air - q_ground) * foot_noise_weight(a)
            qr = q_ground + (q_air - q_ground) * foot_noise_weight(1 - a)
        else:
            ql = qr = q_const
        Qm[IXL, IXL] = Qm[IYL, IYL] = ql
        Qm[IXR, IXR] = Qm[IYR, IYR] = qr
        return Qm

    rows = 9 if accel_std is None else 11
    C = np.zeros((rows, N))
    for row, (i, j) in enumerate(((IXL, IX), (IXCL, None), (IYL, IY), (IYCL, None), (IXR, IX), (IXCR, None),
                                  (IYR, IY), (IYCR, None))):
        C[row, i] = 1.0
        if j is not None:
            C[row, j] = -1.0
    C[8, IA] = 1.0
    R = np.diag([meas_std ** 2] * 8 + [1e-4] + [(accel_std or 0.0) ** 2] * (rows - 9))
    P0 = np.eye(N) * 1e-6
    if accel_std is None or force_input:
        if accel_std is not None:
            C[9, IFX] = C[10, IFY] = 1.0  # the IMU's acceleration less the contact part: f
        return ExtendedKalmanFilter(f, F, Q, C, R, x0, P0)
    Hm = C.copy()

    def h(X):
        acc = _contact_acceleration(X, w2)
        return np.r_[C[:9] @ X, acc[0] + X[IFX], acc[1] + X[IFY]]

    def H(X):
        Jx = F(X)  # its velocity rows are e_v + dt ∂ẍ/∂X
        for r, iv in ((9, IVX), (10, IVY)):
            Hm[r] = Jx[iv] / dt
            Hm[r, iv] -= 1.0 / dt
        return Hm

    return ExtendedKalmanFilter(f, F, Q, C, R, x0, P0, h=h, H=H)


def _cop(X: np.ndarray) -> tuple[float, float]:
    """The total COP of Eqs. (6.34)-(6.35)."""
    a = X[IA]
    return (a * (X[IXL] + X[IXCL]) + (1 - a) * (X[IXR] + X[IXCR]),
            a * (X[IYL] + X[IYCL]) + (1 - a) * (X[IYR] + X[IYCR]))


def _contact_acceleration(X: np.ndarray, w2: float) -> tuple[float, float]:
    """ω²(x − p): the contact force's part of the COM acceleration in Eqs. (6.37)-(6.38) (m/s²)."""
    px, py = _cop(X)
    return w2 * (X[IX] - px), w2 * (X[IY] - py)


def measure(X: np.ndarray, omega: float | None = None, accel: bool = False, force_input: bool = False
            ) -> np.ndarray:
    """The measurement vector of Eq. (6.40) for a true state, and with ``accel`` the two rows of
    :func:`make_feet_ekf`'s ``accel_std`` (``omega`` needed unless ``force_input``)."""
    y = [X[IXL] - X[IX], X[IXCL], X[IYL] - X[IY], X[IYCL], X[IXR] - X[IX], X[IXCR], X[IYR] - X[IY], X[IYCR], X[IA]]
    if accel and force_input:
        y += [X[IFX], X[IFY]]
    elif accel:
        if omega is None:
            raise ConfigError("measure: the acceleration rows need omega (1/s)")
        acc = _contact_acceleration(X, omega ** 2)
        y += [acc[0] + X[IFX], acc[1] + X[IFY]]
    return np.array(y)


def lipm_walk(omega: float, dt: float, n_steps: int = 12, step_length: float = 0.3, step_width: float = 0.2,
              step_time: float = 0.5) -> np.ndarray:
    """Ground truth of LIPM walking forward (states of :data:`N` layout, one row per dt).

    Single support on one foot with the COP at its centre; at touchdown the load moves to the new foot
    within one sample (α jumps between 1 and 0). Footholds follow the divergent-component (capture point)
    law p⁺ = ξ_end − d, which is deadbeat for the steady gait; the swing foot moves on a straight line
    to its next position during single support.
    """
    X = np.zeros(N)
    X[IYL], X[IYR] = step_width / 2, -step_width / 2
    X[IA] = 1.0  # start on the left foot
    z = np.exp(omega * step_time)
    X[IVX] = omega * step_length / (z - 1)  # the steady capture-point offset from the first stance foot
    X[IY] = step_width / 2 * 0.2
    rows = []
    stance = 0  # 0 left, 1 right
    for _ in range(n_steps):
        sx, sy = (IXL, IYL) if stance == 0 else (IXR, IYR)
        wx, wy = (IXR, IYR) if stance == 0 else (IXL, IYL)
        # Next foothold from the end-of-step divergent component (DCM): p = ξ_end − b.
        xi_x, xi_y = capture_point(X[[IX, IY]], X[[IVX, IVY]], omega)
        end_x = X[sx] + (xi_x - X[sx]) * z
        end_y = X[sy] + (xi_y - X[sy]) * z
        # The swing foot lands at p' = ξ_end − d with the steady offsets d_x = L/(z − 1) and
        # d_y = ±W/(z + 1), pointing from the new foot towards the one after it.
        toward_next = 1.0 if stance == 0 else -1.0  # the right foot lands now; the left one comes next
        target = (end_x - step_length / (z - 1), end_y - toward_next * step_width / (z + 1))
        start = (X[wx], X[wy])
        n_ss = int(round(step_time / dt))
        for k in range(n_ss):
            s = (k + 1) / n_ss
            X[wx] = start[0] + (target[0] - start[0]) * s
            X[wy] = start[1] + (target[1] - start[1]) * s
            X = _lipm_step(X, omega, dt)
            rows.append(X.copy())
        X[IA] = 0.0 if stance == 0 else 1.0
        stance = 1 - stance
    return np.array(rows)


def _lipm_step(X, omega, dt):
    ax, ay = _contact_acceleration(X, omega ** 2)
    X = X.copy()
    X[IX] += dt * X[IVX]
    X[IY] += dt * X[IVY]
    X[IVX] += dt * ax
    X[IVY] += dt * ay
    return X

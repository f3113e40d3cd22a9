"""The estimator and controller comparisons of thesis 6.3-6.4, on sinusoidal ground truth.

Truth (Eqs. 6.22-6.26): x = a sin βt, ẋ = aβ cos βt, x_c = x + (aβ² sin βt + u_x)/ω²; measurements
y1 = x − Δx, y2 = x_c, y3 = m ẍ. (Eq. 6.23 prints cos ωt; the derivative of 6.22 is aβ cos βt.)
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_discrete_are

from hpe_baselines.estimation.kalman import KalmanFilter
from hpe_baselines.estimation.models import OMEGA_1M, build_model


def sinusoid_truth(t: np.ndarray, a: float = 0.01, beta: float = 2 * np.pi, omega: float = OMEGA_1M,
                   ux: float = 0.0) -> dict:
    x = a * np.sin(beta * t)
    xd = a * beta * np.cos(beta * t)
    xc = x + (a * beta ** 2 * np.sin(beta * t) + ux) / omega ** 2
    xc_rate = xd + a * beta ** 3 * np.cos(beta * t) / omega ** 2
    xdd = -a * beta ** 2 * np.sin(beta * t)
    return {"t": t, "x": x, "xd": xd, "xc": xc, "u": xc_rate, "xdd": xdd}


def measurements(truth: dict, sensors: tuple[str, ...], dx: float = 0.0, mass: float = 72.0) -> np.ndarray:
    cols = {"S1": truth["x"] - dx, "S2": truth["xc"], "S3": mass * truth["xdd"]}
    return np.stack([cols[s] for s in sensors], axis=1)


def run_estimator(process: str, sensors: str, duration: float = 4.0, dx: float = 0.0, ux: float = 0.0,
                  dt: float = 0.0025, **model_kwargs) -> dict:
    """Filter the sinusoid with F_{sensors|process}; returns the truth and the estimate histories."""
    model = build_model(process, sensors, dt=dt, **model_kwargs)
    t = np.arange(0.0, duration, dt)
    truth = sinusoid_truth(t, ux=ux)
    y = measurements(truth, model.sensors, dx)
    kf = KalmanFilter(model)
    est = np.array([kf.step(truth["u"][k], y[k]) for k in range(t.size)])
    return {"t": t, "truth": truth, "estimate": est, "names": model.state_names, "model": model}


def lqr_gain(dt: float = 0.0025, omega: float = OMEGA_1M, Q=(1e2, 1.0, 1.0), R: float = 1.0) -> np.ndarray:
    """Fixed LQR gain K (1 x 3) on the A0/B0 model (Eqs. 6.3-6.4), Q_x = diag(1e2, 1, 1), R_u = 1 (6.4)."""
    m = build_model("A0", "S1", dt=dt, omega=omega)
    P = solve_discrete_are(m.A, m.B, np.diag(Q), np.array([[R]]))
    return np.linalg.solve(R + m.B.T @ P @ m.B, m.B.T @ P @ m.A)


def run_tracking(process: str, sensors: str = "S12", duration: float = 6.0, dx: float = 0.0, ux: float = 0.0,
                 compensate_force: bool = False, dt: float = 0.0025, omega: float = OMEGA_1M) -> dict:
    """Closed loop of Eq. (6.27): u = ẋ_c^d + K (x^d − x̂) on a true LIPM with a COM offset Δx (output error)
    and an external acceleration u_x; with ``compensate_force`` the desired COP is shifted by û_x/ω² (6.28).
    The desired trajectory is the sinusoid with Δx = u_x = 0 (the modeling error is not known in advance).
    """
    model = build_model(process, sensors, dt=dt, omega=omega)
    K = lqr_gain(dt, omega).ravel()
    t = np.arange(0.0, duration, dt)
    des = sinusoid_truth(t, omega=omega)
    kf = KalmanFilter(model)
    s = np.array([0.0, des["xd"][0], des["xc"][0]])  # true x, ẋ, x_c
    w2 = omega ** 2
    hist = []
    i_ux = model.state_names.index("ux") if "ux" in model.state_names else None
    for k in range(t.size):
        xd_vec = np.array([des["x"][k], des["xd"][k], des["xc"][k]])
        if compensate_force and i_ux is not None:
            xd_vec[2] += kf.x[i_ux] / w2
        u = des["u"][k] + K @ (xd_vec - kf.x[:3])
        y = {"S1": s[0] - dx, "S2": s[2], "S3": 72.0 * (w2 * (s[0] - s[2]) + ux)}
        # True LIPM with the external acceleration, exact over one step for the position/velocity.
        x, v, c = s
        s = np.array([x + dt * v, v + dt * (w2 * (x - c) + ux), c + dt * u])
        kf.step(u, [y[n] for n in model.sensors])
        hist.append([t[k], s[0], des["x"][k], kf.x[0]])
    h = np.array(hist)
    return {"t": h[:, 0], "x": h[:, 1], "x_des": h[:, 2], "x_hat": h[:, 3], "estimate": kf.x.copy()}

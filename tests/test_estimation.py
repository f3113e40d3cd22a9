"""COM state estimators of thesis ch. 6 against the thesis's table and stated tolerances."""

from __future__ import annotations

import numpy as np
import pytest

from hpe_baselines.estimation import KalmanFilter, build_model, observability_rank
from hpe_baselines.estimation.experiments import run_estimator, run_tracking
from hpe_baselines.estimation.feet import IA, IX, IXL, IY, IYL, lipm_walk, make_feet_ekf, measure
from hpe_baselines.estimation.kalman import correct
from humanoid_push_envs.core.errors import ConfigError

FIG_6_2 = {"A0": (3, 3, 3), "A1": (3, 4, 4), "A2": (3, 4, 4), "A12": (3, 4, 4)}


@pytest.mark.parametrize("discretization", ["euler", "exact"])
def test_observability_ranks_reproduce_fig_6_2(discretization):
    for process, ranks in FIG_6_2.items():
        got = tuple(observability_rank(build_model(process, s, discretization=discretization))
                    for s in ("S1", "S12", "S123"))
        assert got == ranks, process


def test_every_table_6_1_pairing_builds():
    for process in FIG_6_2:
        for sensors in ("S1", "S2", "S12", "S3", "S123"):
            m = build_model(process, sensors)
            assert m.C.shape == (len(sensors) - 1, len(m.state_names))
            assert m.Q.shape == (m.A.shape[0],) * 2 and np.all(np.diag(m.R) > 0)
    m = build_model("A0", "S1", dt=0.0025)
    w2 = 9.81
    np.testing.assert_allclose(m.A, [[1, 0.0025, 0], [w2 * 0.0025, 1, -w2 * 0.0025], [0, 0, 1]])  # Eq. (6.3)
    np.testing.assert_allclose(m.B.ravel(), [0, 0, 0.0025])  # Eq. (6.4)
    assert build_model("A12", "S12").C.tolist() == [[1, 0, 0, 0, -1], [0, 0, 1, 0, 0]]  # Eq. (6.20)
    assert build_model("A1", "S1").C.tolist() == [[1, 0, 0, -1]]  # Eq. (6.18)
    with pytest.raises(ConfigError, match="process"):
        build_model("A3", "S1")
    with pytest.raises(ConfigError, match="sensor"):
        build_model("A0", "S4")


def test_naive_estimators_are_biased_by_a_com_offset():
    """Fig. 6.3: with Δx = 2 cm neither S1 nor S12 recovers the COM position."""
    for sensors in ("S1", "S12"):
        r = run_estimator("A0", sensors, dx=0.02)
        late = r["t"] > 2
        err = r["estimate"][late, 0] - r["truth"]["x"][late]
        assert abs(np.mean(err) + 0.02) < 2e-3


def test_offset_estimator_converges_within_2_s():
    """Fig. 6.5: F_{12|1} estimates Δx = 2 cm to 1 mm within 2 s; F_{1|1} cannot (unobservable)."""
    r = run_estimator("A1", "S12", dx=0.02)
    dx_hat = r["estimate"][:, 3]
    t = r["t"]
    assert np.all(np.abs(dx_hat[t >= 2.0] - 0.02) < 1e-3)
    late = t > 2
    assert np.sqrt(np.mean((r["estimate"][late, 0] - r["truth"]["x"][late]) ** 2)) < 1e-3
    r1 = run_estimator("A1", "S1", dx=0.02)
    assert abs(r1["estimate"][-1, 3] - 0.02) > 0.01


def test_force_estimator_finds_the_external_force():
    """Fig. 6.6: F_{12|2} estimates u_x = 0.5 m/s², and then the COM velocity; the naive F_{12|0} cannot."""
    r = run_estimator("A2", "S12", ux=0.5, duration=8.0)
    assert r["estimate"][-1, 3] == pytest.approx(0.5, abs=0.01)
    late = r["t"] > 6
    v_err = np.sqrt(np.mean((r["estimate"][late, 1] - r["truth"]["xd"][late]) ** 2))
    naive = run_estimator("A0", "S12", ux=0.5, duration=8.0)
    v_naive = np.sqrt(np.mean((naive["estimate"][late, 1] - naive["truth"]["xd"][late]) ** 2))
    assert v_err < 0.2 * v_naive


def test_lqr_tracking_with_offset_estimation():
    """Figs. 6.7-6.8: the naive controller settles 2 cm off; with F_{12|1} the steady COM error is < 1 mm."""
    naive = run_tracking("A0", dx=0.02)
    late = naive["t"] > 4
    assert np.mean(np.abs(naive["x"][late] - naive["x_des"][late])) > 0.01
    good = run_tracking("A1", dx=0.02)
    assert np.sqrt(np.mean((good["x"][late] - good["x_des"][late]) ** 2)) < 1e-3


def test_lqr_tracking_with_force_compensation():
    """Fig. 6.9: with F_{12|2} and the COP shift of Eq. (6.28) the steady COM error is < 1 mm."""
    comp = run_tracking("A2", ux=0.5, compensate_force=True, duration=10.0)
    late = comp["t"] > 8
    assert np.sqrt(np.mean((comp["x"][late] - comp["x_des"][late]) ** 2)) < 1e-3
    plain = run_tracking("A2", ux=0.5, compensate_force=False, duration=10.0)
    assert np.mean(np.abs(plain["x"][late] - plain["x_des"][late])) > 0.02


def test_kalman_filter_rejects_bad_measurements():
    kf = KalmanFilter(build_model("A0", "S12"))
    with pytest.raises(ConfigError, match="finite"):
        kf.step(0.0, [np.nan, 0.0])
    with pytest.raises(ConfigError, match="2 finite values"):
        kf.step(0.0, [0.0])


def test_the_measurement_update_is_the_textbook_one_in_joseph_form():
    """Eqs. (6.16)-(6.17) against K = P Cᵀ (C P Cᵀ + R)⁻¹ by LU, and the posterior covariance symmetric positive
    definite; a scalar measurement with P = R gives the halfway estimate and halves the variance (closed form)."""
    rng = np.random.default_rng(0)
    n, k = 8, 3
    L = rng.normal(size=(n, n))
    P, C, R = L @ L.T + 1e-3 * np.eye(n), rng.normal(size=(k, n)), np.diag(rng.uniform(1e-4, 1e-2, k))
    x, y = rng.normal(size=n), rng.normal(size=k)
    K = P @ C.T @ np.linalg.inv(C @ P @ C.T + R)
    x1, P1 = correct(x, P, C, R, y)
    np.testing.assert_allclose(x1, x + K @ (y - C @ x), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(P1, (np.eye(n) - K @ C) @ P, rtol=1e-8, atol=1e-12)  # = Joseph form at optimal K
    assert np.allclose(P1, P1.T, rtol=0, atol=1e-12) and np.linalg.eigvalsh(P1).min() > 0
    x1, P1 = correct(np.zeros(1), np.eye(1) * 0.04, np.eye(1), np.eye(1) * 0.04, np.array([1.0]))
    np.testing.assert_allclose([x1[0], P1[0, 0]], [0.5, 0.02], rtol=1e-14)


@pytest.mark.parametrize("alpha", [0.0, 0.3, 1.0])
def test_feet_ekf_jacobian_is_the_derivative_of_its_process_model(alpha):
    """F(X) of the EKF (Eqs. 6.37-6.39, Euler) against central differences of f at a random state."""
    ekf = make_feet_ekf(omega=3.3, dt=0.0025, x0=np.zeros(15))
    X = np.random.default_rng(1).normal(size=15)
    X[IA] = alpha
    E = 1e-6 * np.eye(15)
    numeric = np.column_stack([(ekf.f(X + e) - ekf.f(X - e)) / 2e-6 for e in E])
    np.testing.assert_allclose(ekf.F(X), numeric, atol=1e-8)


def test_feet_ekf_alpha_dependent_noise_bounds_the_drift():
    """Figs. 6.15-6.16: over 12 LIPM walking steps the α-dependent EKF tracks COM and feet in world coordinates
    to a centimetre; with a constant foot noise the estimate is left behind by metres."""
    w, dt = np.sqrt(9.81), 0.005
    truth = lipm_walk(w, dt, n_steps=12)
    assert truth[-1, IX] > 2.5  # it walked
    rng = np.random.default_rng(0)
    errs = {}
    for alpha_noise in (True, False):
        ekf = make_feet_ekf(w, dt, truth[0], alpha_noise=alpha_noise)
        est = np.array([ekf.step(measure(X) + np.r_[rng.normal(0, 1e-3, 8), 0.0]) for X in truth])
        errs[alpha_noise] = (np.hypot(est[:, IX] - truth[:, IX], est[:, IY] - truth[:, IY]).max(),
                             np.hypot(est[:, IXL] - truth[:, IXL], est[:, IYL] - truth[:, IYL]).max())
    assert errs[True][0] < 0.02 and errs[True][1] < 0.02
    assert errs[False][0] > 1.0

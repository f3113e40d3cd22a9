"""Simple models of thesis ch. 3 against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hpe_baselines.simple_models import capture_step, cop_stable, hofmann_step, push_limits
from hpe_baselines.simple_models.regions import bang_bang_half_period
from hpe_baselines.simple_models.stepping import lipm_trajectory, max_velocity_one_step
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.dynamics import cmp_margin, lipm, lipm_flywheel, lipm_force, t_max
from humanoid_push_envs.models import simple_params

p = simple_params("thesis72")


def test_thesis72_ankle_limit_closed_form():
    lim = push_limits(p)["ankle_forward"]
    assert lim["delta_v"] == pytest.approx(0.1 * math.sqrt(9.81 / 1.0), rel=1e-12)  # 0.3132 m/s
    assert lim["delta_v"] == pytest.approx(0.3132, abs=1e-4)
    assert lim["impulse"] == pytest.approx(22.55, abs=0.01)


def test_hip_margin_corrected_and_as_printed():
    a = 40.0 / (72 * 9.81)
    T = math.sqrt(4.0 * 0.5 / 40.0)
    assert t_max(p) == pytest.approx(T)
    z = math.exp(p.omega * T)
    assert cmp_margin(p) == pytest.approx(a * (1 - 1 / z) ** 2, rel=1e-12)
    assert cmp_margin(p, "thesis") == pytest.approx(a * (z - 1) ** 2, rel=1e-12)
    with pytest.raises(ConfigError, match="form"):
        cmp_margin(p, "other")


@pytest.mark.parametrize("xi0,target", [(0.105, 0.05), (0.11, 0.1), (-0.105, -0.08)])
def test_bang_bang_half_period_solves_eq_3_24(xi0, target):
    """ξ(2T) from the closed form equals the target for the T returned (when T < T_max)."""
    T = bang_bang_half_period(p, xi0, target)
    assert 0 < T <= t_max(p)
    sign = 1 if xi0 > 0 else -1
    delta = p.foot_front if sign > 0 else p.foot_back
    a = p.tau_max / (p.mass * p.gravity)
    z = math.exp(p.omega * T)
    e2t = (sign * (xi0 - delta) - a) * z * z + 2 * a * z - a
    if T < t_max(p):
        assert delta + sign * e2t == pytest.approx(target, abs=1e-9)


def _simulate_continuous(model, x0, u, T):
    sol = solve_ivp(lambda t, x: model.A @ x + model.B @ u, (0, T), x0, rtol=1e-11, atol=1e-12)
    return sol.y[:, -1]


@pytest.mark.parametrize("factory", [lipm, lipm_force, lipm_flywheel])
def test_exact_discretization_matches_integration(factory):
    cont = factory(p)
    disc = cont.discretize(0.05)
    rng = np.random.default_rng(0)
    x0 = rng.normal(size=cont.A.shape[0]) * 0.1
    u = rng.normal(size=cont.B.shape[1]) * 0.1
    np.testing.assert_allclose(disc.step(x0, u), _simulate_continuous(cont, x0, u, 0.05), atol=1e-9)
    euler = cont.discretize(0.05, "euler")
    np.testing.assert_allclose(euler.A, np.eye(cont.A.shape[0]) + 0.05 * cont.A)


def test_two_dimensional_models_are_decoupled_copies():
    m2 = lipm_flywheel(p, dims=2)
    m1 = lipm_flywheel(p)
    n = m1.A.shape[0]
    np.testing.assert_array_equal(m2.A[:n, :n], m1.A)
    np.testing.assert_array_equal(m2.A[n:, n:], m1.A)
    assert not m2.A[:n, n:].any() and not m2.A[n:, :n].any()
    assert m2.state_names[0] == "x_x" and m2.state_names[n] == "x_y"
    with pytest.raises(ConfigError, match="dims"):
        lipm(p, dims=3)


def test_lipm_force_and_flywheel_equations():
    A = lipm_force(p).A
    assert A[1, 3] == 1.0 and A[1, 0] == pytest.approx(9.81) and A[1, 2] == pytest.approx(-9.81)
    f = lipm_flywheel(p, cop_input=True)
    assert f.B[2, 1] == pytest.approx(-1 / (72 * 1.0)) and f.B[3, 1] == pytest.approx(1 / 4.0)


def test_cop_region_is_the_capture_point_inside_the_foot():
    assert cop_stable(p, 0.0, 0.313)
    assert not cop_stable(p, 0.0, 0.314)
    assert cop_stable(p, 0.09, 0.0) and not cop_stable(p, 0.0, -0.32)


def test_lipm_capture_step_closed_form():
    """x_C = 2 x₂ (3.32) with x₂ from orbital energy (3.31); at T_C the legs are symmetric (ẋ = ω x₂)."""
    s = capture_step(p, 0.0, 0.6, 0.0, 0.0, y_p=0.125)
    w = p.omega
    x2 = 0.6 ** 2 / (2 * w ** 2 * 0.1)
    assert s.x_step == pytest.approx(2 * x2, rel=1e-9)
    assert s.x2 == pytest.approx(x2, abs=1e-9)
    assert s.xd2 == pytest.approx(w * x2, rel=1e-7)
    # Orbital energy about the COP is conserved (3.29).
    e1 = 0.5 * 0.6 ** 2 - 0.5 * w ** 2 * (0 - 0.1) ** 2
    e2 = 0.5 * s.xd2 ** 2 - 0.5 * w ** 2 * (s.x2 - 0.1) ** 2
    assert e1 == pytest.approx(e2, abs=1e-9)
    # Lateral step: after it the return phase stops W/2 from the new foot (3.34).
    e_lat = 0.5 * s.yd2 ** 2 - 0.5 * w ** 2 * (s.y2 - s.y_step) ** 2
    assert e_lat == pytest.approx(-0.5 * w ** 2 * (p.stance_width / 2) ** 2, abs=1e-9)
    assert s.y_step < s.y2 < 0  # the swing (right) foot lands outside
    assert max_velocity_one_step(p, 2 * x2) == pytest.approx(0.6)
    with pytest.raises(ConfigError):
        capture_step(p, 0.0, -0.2)


def test_lipm_trajectory_is_eq_3_14():
    x, xd = lipm_trajectory(p.omega, 0.02, 0.3, 0.1, 0.4)
    w = p.omega
    f = -9.81 * 0.1 / 1.0
    expected = (f / w ** 2 + 0.02) * math.cosh(w * 0.4) + 0.3 / w * math.sinh(w * 0.4) - f / w ** 2
    assert x == pytest.approx(expected, rel=1e-12)


def test_hofmann_optimal_step_satisfies_3_38_and_3_39():
    s = hofmann_step(p, 0.8)
    L, th = p.com_height, s.theta
    w0 = p.omega
    td = math.sqrt((0.8 / L) ** 2 + 2 * 9.81 / L * (1 - math.cos(th)))
    assert td == pytest.approx(w0 * math.sin(th) * math.sqrt(math.cos(th)) / math.cos(2 * th), rel=1e-9)
    omega_after = math.sqrt(9.81 / (L * math.cos(th)))
    assert s.v_after + (-L * math.sin(th)) * omega_after == pytest.approx(0.0, abs=1e-9)  # (3.38)
    assert s.v_before - s.v_after == pytest.approx(L * td * math.sin(th) * math.tan(th), rel=1e-9)  # (3.37)
    lo, hi = s.stable_range
    assert lo < s.distance < hi
    # Faster pushes need longer steps (Fig. 3.17).
    assert hofmann_step(p, 1.2).distance > s.distance > hofmann_step(p, 0.4).distance


def test_parameter_validation_names_field():
    with pytest.raises(ConfigError, match=r"foot_back=0.1 is out of range"):
        p.replace(foot_back=0.1)
    with pytest.raises(ConfigError, match="com_height"):
        p.replace(com_height=0)

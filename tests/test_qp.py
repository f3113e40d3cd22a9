"""The QP layer: statuses, exactness (KKT residual), and agreement of the backends on the project's QPs."""

from __future__ import annotations

import numpy as np
import pytest

from hpe_baselines.qp import QPProblem, QPSolveError, QPStatus, make_solver, solve_qp
from hpe_baselines.simple_models.controllers import FlywheelMPC
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models import simple_params

THESIS72 = simple_params("thesis72")

BACKENDS = ["daqp", "osqp"]


def _random_qp(seed: int, n=12, m=8):
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(n, n))
    H = M @ M.T + 0.1 * np.eye(n)
    A = rng.normal(size=(m, n))
    lo, hi = -rng.uniform(0.1, 1, m), rng.uniform(0.1, 1, m)
    lo[0] = hi[0] = 0.2  # one equality
    return QPProblem(H, rng.normal(size=n), A, lo, hi)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("seed", range(5))
def test_kkt_residual_below_1e_6(backend, seed):
    p = _random_qp(seed)
    r = make_solver(backend).solve(p)
    assert r.status is QPStatus.SOLVED and r.ok
    assert p.kkt_residual(r.x, r.y) <= 1e-6


@pytest.mark.parametrize("x0", [[0.0, 0.0, 0.34, 0.0], [0.03, 0.2, 0.3, 1.5], [0.02, 0.1, 0.25, 1.0]])
def test_backends_agree_on_the_flywheel_mpc_qp(x0):
    """The receding-horizon QP of Eqs. (3.27)-(3.28) after a push and mid-recovery (θ limits active)."""
    mpc = FlywheelMPC(THESIS72)
    prob = mpc.problem(np.array(x0))
    res = {b: make_solver(b).solve(prob) for b in BACKENDS}
    for b, r in res.items():
        assert r.ok, b
        assert prob.kkt_residual(r.x, r.y) <= 1e-6, b
    np.testing.assert_allclose(res["osqp"].x, res["daqp"].x, atol=1e-6)
    assert res["osqp"].objective == pytest.approx(res["daqp"].objective, rel=1e-9)


def test_osqp_never_calls_an_inexact_answer_solved():
    """A degenerate MPC QP (weakly active bounds, cond(H) ~ 4e10) where OSQP's iterate cannot be refined: DAQP is
    exact; OSQP reports SOLVED_INACCURATE instead of SOLVED."""
    prob = FlywheelMPC(THESIS72).problem(np.array([0.05, 0.3, 0.3, 2.0]))
    d = make_solver("daqp").solve(prob)
    assert d.ok and prob.kkt_residual(d.x, d.y) <= 1e-9
    o = make_solver("osqp").solve(prob)
    assert o.ok == (prob.kkt_residual(o.x, o.y) <= 1e-6)
    assert o.status in (QPStatus.SOLVED, QPStatus.SOLVED_INACCURATE)


@pytest.mark.parametrize("backend", BACKENDS)
def test_infeasible_is_reported_not_hidden(backend):
    A = np.array([[1.0, 0.0], [1.0, 0.0]])
    r = solve_qp(np.eye(2), np.zeros(2), A, [1.0, -np.inf], [np.inf, 0.0], backend=backend)
    assert r.status is QPStatus.PRIMAL_INFEASIBLE and not r.ok
    assert np.all(np.isfinite(r.x))
    with pytest.raises(QPSolveError, match="primal_infeasible"):
        r.raise_for_status()
    assert r.raise_for_status.__self__.problem is not None


def test_iteration_limit_is_a_failure():
    p = _random_qp(1, n=30, m=40)
    r = make_solver("osqp", max_iter=3, polishing=False, refine=False).solve(p)
    assert r.status in (QPStatus.MAX_ITER, QPStatus.SOLVED_INACCURATE) and not r.ok
    r = make_solver("daqp", iter_limit=1).solve(p)
    assert not r.ok


def test_unconstrained_and_bad_input():
    r = solve_qp(2 * np.eye(3), np.array([2.0, -4.0, 0.0]))
    np.testing.assert_allclose(r.x, [-1.0, 2.0, 0.0], atol=1e-12)
    with pytest.raises(ConfigError, match="NaN"):
        QPProblem(np.eye(2), [np.nan, 0], np.zeros((0, 2)), [], [])
    with pytest.raises(ConfigError, match="l > u"):
        QPProblem(np.eye(2), [0, 0], np.eye(2), [1, 1], [0, 0])
    with pytest.raises(ConfigError, match="shape"):
        QPProblem(np.eye(3), [0, 0], np.eye(2), [0, 0], [1, 1])
    with pytest.raises(ConfigError, match="backend"):
        make_solver("gurobi")


def test_osqp_reuses_its_pattern_and_warm_starts():
    solver = make_solver("osqp")
    p1, p2 = _random_qp(3), _random_qp(3)
    p2.f = p2.f + 0.01
    r1 = solver.solve(p1)
    r2 = solver.solve(p2)
    assert r1.ok and r2.ok and solver._shape == (p1.n, p1.m)
    assert p2.kkt_residual(r2.x, r2.y) <= 1e-6


@pytest.mark.parametrize("seed", range(6))
def test_unconstrained_first_returns_daqps_answer_whether_or_not_a_row_binds(seed):
    """``unconstrained_first``: the Cholesky minimizer when it satisfies every row (no DAQP call,
    ``iterations=0``), else DAQP; either way the QP's unique solution (H positive definite)."""
    rng = np.random.default_rng(seed)
    n = 10
    M = rng.normal(size=(n, n))
    H, f = M @ M.T + 0.1 * np.eye(n), rng.normal(size=n)
    x_free = np.linalg.solve(H, -f)
    A = np.eye(n)
    width = 0.5 * np.abs(x_free).max() if seed % 2 else 2.0 * np.abs(x_free).max()  # odd seeds: limits bind
    p = QPProblem(H, f, A, np.full(n, -width), np.full(n, width))
    fast, ref = make_solver("daqp", unconstrained_first=True).solve(p), make_solver("daqp").solve(p)
    assert fast.ok and ref.ok
    np.testing.assert_allclose(fast.x, ref.x, atol=1e-10)
    assert p.kkt_residual(fast.x, fast.y) <= 1e-9
    assert (fast.iterations == 0) == (seed % 2 == 0)
    # not positive definite: the shortcut steps aside and DAQP reports what it finds
    Hs = np.diag([1.0] * (n - 1) + [-1.0])
    r = make_solver("daqp", unconstrained_first=True).solve(QPProblem(Hs, f, A, np.full(n, -1.0), np.full(n, 1.0)))
    assert r.iterations > 0 or not r.ok

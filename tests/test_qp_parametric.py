"""ParametricQP: a fixed H/A re-solved with new f and bounds equals a one-shot solve, for both backends."""

import numpy as np
import pytest

from hpe_baselines.qp import QPStatus, solve_qp
from hpe_baselines.qp.parametric import ParametricQP
from humanoid_push_envs.core.errors import ConfigError


def _data(seed):
    rng = np.random.default_rng(seed)
    L = rng.normal(size=(12, 12))
    H = L @ L.T + 0.1 * np.eye(12)
    A = rng.normal(size=(10, 12))
    return rng, H, A


@pytest.mark.parametrize("backend", ["daqp", "osqp"])
def test_resolves_match_one_shot(backend):
    rng, H, A = _data(0)
    qp = ParametricQP(H, A, backend=backend)
    for _ in range(5):
        f = rng.normal(size=12)
        lo, hi = -rng.uniform(0.1, 1, 10), rng.uniform(0.1, 1, 10)
        r = qp.solve(f, lo, hi)
        ref = solve_qp(H, f, A, lo, hi, backend="daqp")
        assert r.status is QPStatus.SOLVED
        np.testing.assert_allclose(r.x, ref.x, atol=1e-7)
        assert r.problem.kkt_residual(r.x, r.y) <= 1e-6  # multipliers of the original rows
        assert r.objective == pytest.approx(r.problem.objective(r.x), rel=1e-10, abs=1e-12)
    A2 = A + 0.1
    qp.update_A(A2)
    f = rng.normal(size=12)
    np.testing.assert_allclose(qp.solve(f, -np.ones(10), np.ones(10)).x,
                               solve_qp(H, f, A2, -np.ones(10), np.ones(10)).x, atol=1e-7)


@pytest.mark.parametrize("backend", ["daqp", "osqp"])
def test_update_rows_changes_only_those_rows(backend):
    """New values of rows 7-9 (the PR-MPC strip rows' pattern): the next solve equals a one-shot solve with
    them, the other rows are untouched, and a result solved before keeps the rows it was solved with."""
    rng, H, A = _data(3)
    qp = ParametricQP(H, A, backend=backend)
    lo, hi = -np.ones(10), np.ones(10)
    before = qp.solve(rng.normal(size=12), lo, hi)
    rows = rng.normal(size=(3, 12))
    qp.update_rows(7, rows)
    A2 = A.copy()
    A2[7:] = rows
    np.testing.assert_array_equal(qp.A, A2)
    np.testing.assert_array_equal(before.problem.A, A)
    for _ in range(3):
        f = rng.normal(size=12)
        r = qp.solve(f, lo, hi)
        assert r.status is QPStatus.SOLVED
        np.testing.assert_allclose(r.x, solve_qp(H, f, A2, lo, hi, backend="daqp").x, atol=1e-7)
        assert r.problem.kkt_residual(r.x, r.y) <= 1e-6


def test_a_hessian_that_is_not_positive_definite_is_rejected():
    _, H, A = _data(4)
    v = np.linalg.eigh(H)[1][:, 0]
    with pytest.raises(ConfigError, match="positive definite H"):
        ParametricQP(H - 2.0 * (v @ H @ v) * np.outer(v, v), A)  # its smallest eigenvalue negated: indefinite


def test_infeasible_is_reported_and_the_next_solve_recovers():
    _, H, A = _data(1)
    qp = ParametricQP(H, np.vstack([A[:1], A[:1]]))
    bad = qp.solve(np.zeros(12), np.array([1.0, -np.inf]), np.array([np.inf, -1.0]))  # a·x ≥ 1 and a·x ≤ −1
    assert bad.status is QPStatus.PRIMAL_INFEASIBLE and np.all(np.isfinite(bad.x))
    good = qp.solve(np.ones(12), np.array([-1.0, -1.0]), np.array([1.0, 1.0]))
    assert good.status is QPStatus.SOLVED


def test_bad_data_is_rejected():
    _, H, A = _data(2)
    qp = ParametricQP(H, A)
    with pytest.raises(ConfigError, match="f"):
        qp.solve(np.full(12, np.nan), -np.ones(10), np.ones(10))
    with pytest.raises(ConfigError, match="shape"):
        qp.update_A(np.zeros((3, 12)))
    for first, rows in ((8, np.zeros((3, 12))), (-1, np.zeros((1, 12))), (0, np.zeros((2, 11))),
                        (0, np.full((1, 12), np.nan)), (0, np.zeros(12))):
        with pytest.raises(ConfigError, match=r"update_rows needs finite rows of 12 values within rows \[0, 10\)"):
            qp.update_rows(first, rows)
    with pytest.raises(ConfigError, match="backend"):
        ParametricQP(H, A, backend="cvx")

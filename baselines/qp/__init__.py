"""One small QP interface (H, f, A, l, u -> x, status, objective) with several solver backends."""

from hpe_baselines.qp.backends import BACKENDS, DEFAULT_BACKEND, DaqpSolver, OsqpSolver, make_solver, solve_qp
from hpe_baselines.qp.problem import QPProblem, QPResult, QPSolveError, QPStatus

__all__ = ["BACKENDS", "DEFAULT_BACKEND", "DaqpSolver", "OsqpSolver", "QPProblem", "QPResult", "QPSolveError",
           "QPStatus", "make_solver", "solve_qp"]
